// The [agent] table sets every coord::AgentParams field (the paper's unspecified timeouts,
// deadlines and cost weights are scene parameters) and [agent.robust] every RobustOptions switch.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scene_test_util.hpp"

namespace cobuild::sim {
namespace {

using namespace scene_test;

TEST(SceneAgent, EveryTimeoutAndCostParameterIsSettable) {
  const std::string text = kValidScene + R"(
[agent]
variant = "paper"
auction_duration = 3
execution_timeout = 11
auction_timeout = 7
coalition_countdown = 8
leader_countdown = 9
leader_query_after = 4
understaffed_timeout = 12
recently_executing = 0
exchange_cost = 1.5
member_timeout = 13
offer_validity = 5
query_period = 6
reach_weight = 0.5
work_weight = 2.5
busy_cost = 7.5
soft_wait_cost = 2.5
auction_retry_jitter = 0
)";
  const coord::AgentParams params = parse_scene(text, "agent.toml").agent;
  EXPECT_EQ(params.variant, coord::ProtocolVariant::paper);
  EXPECT_EQ(params.auction_duration, 3);
  EXPECT_EQ(params.execution_timeout, 11);
  EXPECT_EQ(params.auction_timeout, 7);
  EXPECT_EQ(params.coalition_countdown, 8);
  EXPECT_EQ(params.leader_countdown, 9);
  EXPECT_EQ(params.leader_query_after, 4);
  EXPECT_EQ(params.understaffed_timeout, 12);
  EXPECT_EQ(params.recently_executing, 0);
  EXPECT_EQ(params.exchange_cost, 1.5);
  EXPECT_EQ(params.member_timeout, 13);
  EXPECT_EQ(params.offer_validity, 5);
  EXPECT_EQ(params.query_period, 6);
  EXPECT_EQ(params.reach_weight, 0.5);
  EXPECT_EQ(params.work_weight, 2.5);
  EXPECT_EQ(params.busy_cost, 7.5);
  EXPECT_EQ(params.soft_wait_cost, 2.5);
  EXPECT_EQ(params.auction_retry_jitter, 0);
}

TEST(SceneAgent, EveryRobustOptionIsSettable) {
  const std::string text = kValidScene + R"(
[agent.robust]
adaptive_timeouts = false
false_alarm = 0.05
auction_miss = 0.5
sync_miss = 0.2
repeat_auction = false
auction_extensions = 0
repeat_offers = false
offer_timeout = 2
sync_as_offer = false
completed_repeats = 1
answer_queries_with_completions = false
sync_window = 3
leader_liveness = false
resolve_contention = false
open_slots = false
busy_no_bid = false
release_failed_always = false
release_for_blocking_dependency = false
situation_costs = false
rejoin_guard = false
stale_evidence_filter = false
focused_queries = false
relay_dependency_completions = false
batch_queries = true
max_adaptive_steps = 40
)";
  const coord::RobustOptions robust = parse_scene(text, "robust.toml").agent.robust;
  EXPECT_FALSE(robust.adaptive_timeouts);
  EXPECT_EQ(robust.false_alarm, 0.05);
  EXPECT_EQ(robust.auction_miss, 0.5);
  EXPECT_EQ(robust.sync_miss, 0.2);
  EXPECT_FALSE(robust.repeat_auction);
  EXPECT_EQ(robust.auction_extensions, 0);
  EXPECT_FALSE(robust.repeat_offers);
  EXPECT_EQ(robust.offer_timeout, 2);
  EXPECT_FALSE(robust.sync_as_offer);
  EXPECT_EQ(robust.completed_repeats, 1);
  EXPECT_FALSE(robust.answer_queries_with_completions);
  EXPECT_EQ(robust.sync_window, 3);
  EXPECT_FALSE(robust.leader_liveness);
  EXPECT_FALSE(robust.resolve_contention);
  EXPECT_FALSE(robust.open_slots);
  EXPECT_FALSE(robust.busy_no_bid);
  EXPECT_FALSE(robust.release_failed_always);
  EXPECT_FALSE(robust.release_for_blocking_dependency);
  EXPECT_FALSE(robust.situation_costs);
  EXPECT_FALSE(robust.rejoin_guard);
  EXPECT_FALSE(robust.stale_evidence_filter);
  EXPECT_FALSE(robust.focused_queries);
  EXPECT_FALSE(robust.relay_dependency_completions);
  EXPECT_TRUE(robust.batch_queries);  // off by default
  EXPECT_EQ(robust.max_adaptive_steps, 40);
}

// Switches merged after the ablation still load under their old names, as aliases.
TEST(SceneAgent, MergedSwitchesLoadUnderTheirOldNames) {
  const std::pair<const char*, bool coord::RobustOptions::*> aliases[] = {
      {"yield_parallel", &coord::RobustOptions::resolve_contention},
      {"yield_concurrent_auctions", &coord::RobustOptions::resolve_contention},
      {"merge_understaffed", &coord::RobustOptions::resolve_contention},
      {"retry_jitter", &coord::RobustOptions::resolve_contention},
      {"stable_leader", &coord::RobustOptions::open_slots},
      {"busy_cost_term", &coord::RobustOptions::situation_costs},
      {"soft_wait_cost_term", &coord::RobustOptions::situation_costs},
      {"ignore_stale_updates", &coord::RobustOptions::stale_evidence_filter},
      {"distrust_stuck_estimate", &coord::RobustOptions::stale_evidence_filter},
      {"observe_completions", &coord::RobustOptions::relay_dependency_completions},
      {"leader_alive_resets_countdown", &coord::RobustOptions::leader_liveness},
      {"broadcast_leave", &coord::RobustOptions::leader_liveness},
      {"deny_stale_leader_queries", &coord::RobustOptions::leader_liveness},
  };
  for (const auto& [key, member] : aliases) {
    const std::string text = kValidScene + "\n[agent.robust]\n" + key + " = false\n";
    const coord::RobustOptions robust = parse_scene(text, "alias.toml").agent.robust;
    EXPECT_FALSE(robust.*member) << key;
  }
}

TEST(SceneAgent, ZeroStepTimeoutIsRejected) {
  const std::string text = kValidScene + "\n[agent]\nexecution_timeout = 0\n";
  expect_scene_error(text, line_containing(text, "execution_timeout"), "agent.execution_timeout",
                     {"expected an integer in 1..100000", "got 0"});
}

TEST(SceneAgent, RobustSwitchMustBeABoolean) {
  const std::string text = kValidScene + "\n[agent.robust]\nopen_slots = 1\n";
  expect_scene_error(text, line_containing(text, "open_slots"), "agent.robust.open_slots",
                     {"expected a boolean", "got an integer"});
}

TEST(SceneAgent, UnknownAgentKeyIsRejected) {
  const std::string text = kValidScene + "\n[agent]\nauction_durration = 3\n";
  expect_scene_error(text, line_containing(text, "auction_durration"), "agent.auction_durration",
                     {"unknown key 'auction_durration'", "auction_duration"});
}

TEST(SceneAgent, ProbabilityOutsideTheOpenUnitInterval) {
  const std::string text = kValidScene + "\n[agent.robust]\nfalse_alarm = 1.0\n";
  expect_scene_error(text, line_containing(text, "false_alarm"), "agent.robust.false_alarm",
                     {"expected a number in (0, 1)", "got 1"});
}

}  // namespace
}  // namespace cobuild::sim

namespace cobuild::sim {
namespace {

using namespace scene_test;

TEST(SceneWorld, EveryKinematicWorldParameterIsSettable) {
  const std::string text = kValidScene + R"(
[world]
robot_speed = 0.7
push_speed = 0.3
sensor_range = 2.0
block_search_time = 12.5
)";
  const physics::WorldParams params = parse_scene(text, "world.toml").world.params;
  EXPECT_EQ(params.robot_speed, 0.7);
  EXPECT_EQ(params.push_speed, 0.3);
  EXPECT_EQ(params.sensor_range, 2.0);
  EXPECT_EQ(params.block_search_time, 12.5);
}

TEST(SceneWorld, NegativeBlockSearchTimeIsRejected) {
  const std::string text = kValidScene + "\n[world]\nblock_search_time = -1.0\n";
  expect_scene_error(text, line_containing(text, "block_search_time"), "world.block_search_time",
                     {"got -1"});
}

}  // namespace
}  // namespace cobuild::sim
