// The [agent] table: every field of coord::AgentParams (timeouts in steps, cost weights), and
// [agent.robust] for coord::RobustOptions. Omitted fields keep coord's defaults.
#include "scene_fields.hpp"

namespace cobuild::sim::scene_detail {

namespace {

using AgentField = Field<coord::AgentParams>;
using RobustField = Field<coord::RobustOptions>;
using coord::AgentParams;
using coord::RobustOptions;

// A timeout of 0 steps would fire at once, so timeouts are at least 1 step; counts of repeats,
// extensions and jitter may be 0.
const Bounds kSteps = Bounds::closed(1, kMaxSteps);
const Bounds kStepsOrNone = Bounds::closed(0, kMaxSteps);
const Bounds kProbability = Bounds::open(0.0, 1.0);
const Bounds kCost = Bounds::closed(0.0, kMaxCost);

const AgentField kAgentFields[] = {
    {"auction_duration", &AgentParams::auction_duration, kSteps},
    {"execution_timeout", &AgentParams::execution_timeout, kSteps},
    {"auction_timeout", &AgentParams::auction_timeout, kSteps},
    {"coalition_countdown", &AgentParams::coalition_countdown, kSteps},
    {"leader_countdown", &AgentParams::leader_countdown, kSteps},
    {"leader_query_after", &AgentParams::leader_query_after, kSteps},
    {"understaffed_timeout", &AgentParams::understaffed_timeout, kSteps},
    {"recently_executing", &AgentParams::recently_executing, kStepsOrNone},
    {"exchange_cost", &AgentParams::exchange_cost, kCost},
    {"member_timeout", &AgentParams::member_timeout, kSteps},
    {"offer_validity", &AgentParams::offer_validity, kSteps},
    {"query_period", &AgentParams::query_period, kSteps},
    {"reach_weight", &AgentParams::reach_weight, kCost},
    {"work_weight", &AgentParams::work_weight, kCost},
    {"busy_cost", &AgentParams::busy_cost, kCost},
    {"soft_wait_cost", &AgentParams::soft_wait_cost, kCost},
    {"auction_retry_jitter", &AgentParams::auction_retry_jitter, kStepsOrNone},
    {"sync_hold", &AgentParams::sync_hold, kSteps},
};

// Switches merged after the ablation keep their old names as aliases, so files that set them keep
// loading; of several aliases of one switch set in one file, the one listed last here counts.
const RobustField kRobustFields[] = {
    {"adaptive_timeouts", &RobustOptions::adaptive_timeouts},
    {"false_alarm", &RobustOptions::false_alarm, kProbability},
    {"auction_miss", &RobustOptions::auction_miss, kProbability},
    {"sync_miss", &RobustOptions::sync_miss, kProbability},
    {"repeat_auction", &RobustOptions::repeat_auction},
    {"auction_extensions", &RobustOptions::auction_extensions, kStepsOrNone},
    {"repeat_offers", &RobustOptions::repeat_offers},
    {"offer_timeout", &RobustOptions::offer_timeout, kSteps},
    {"sync_as_offer", &RobustOptions::sync_as_offer},
    {"completed_repeats", &RobustOptions::completed_repeats, kSteps},
    {"answer_queries_with_completions", &RobustOptions::answer_queries_with_completions},
    {"sync_window", &RobustOptions::sync_window, kStepsOrNone},
    {"leader_liveness", &RobustOptions::leader_liveness},
    {"leader_alive_resets_countdown", &RobustOptions::leader_liveness},
    {"broadcast_leave", &RobustOptions::leader_liveness},
    {"deny_stale_leader_queries", &RobustOptions::leader_liveness},
    {"resolve_contention", &RobustOptions::resolve_contention},
    {"yield_parallel", &RobustOptions::resolve_contention},
    {"yield_concurrent_auctions", &RobustOptions::resolve_contention},
    {"merge_understaffed", &RobustOptions::resolve_contention},
    {"retry_jitter", &RobustOptions::resolve_contention},
    {"open_slots", &RobustOptions::open_slots},
    {"stable_leader", &RobustOptions::open_slots},
    {"busy_no_bid", &RobustOptions::busy_no_bid},
    {"release_failed_always", &RobustOptions::release_failed_always},
    {"release_for_blocking_dependency", &RobustOptions::release_for_blocking_dependency},
    {"situation_costs", &RobustOptions::situation_costs},
    {"busy_cost_term", &RobustOptions::situation_costs},
    {"soft_wait_cost_term", &RobustOptions::situation_costs},
    {"rejoin_guard", &RobustOptions::rejoin_guard},
    {"stale_evidence_filter", &RobustOptions::stale_evidence_filter},
    {"ignore_stale_updates", &RobustOptions::stale_evidence_filter},
    {"distrust_stuck_estimate", &RobustOptions::stale_evidence_filter},
    {"focused_queries", &RobustOptions::focused_queries},
    {"relay_dependency_completions", &RobustOptions::relay_dependency_completions},
    {"observe_completions", &RobustOptions::relay_dependency_completions},
    {"batch_queries", &RobustOptions::batch_queries},
    {"max_adaptive_steps", &RobustOptions::max_adaptive_steps, kSteps},
};

}  // namespace

void read_agent(const Table& top, coord::AgentParams& params) {
  const toml::table* raw = sub_table(top, "agent");
  if (raw == nullptr) return;
  const Table agent(top.source(), *raw, "agent",
                    field_keys<AgentParams>(kAgentFields, {"variant", "robust"}));
  if (agent.has("variant")) {
    const std::string variant = agent.required_string("variant");
    if (variant == coord::protocol_variant_name(coord::ProtocolVariant::paper)) {
      params.variant = coord::ProtocolVariant::paper;
    } else if (variant == coord::protocol_variant_name(coord::ProtocolVariant::robust)) {
      params.variant = coord::ProtocolVariant::robust;
    } else {
      agent.fail("variant",
                 "unknown protocol variant '" + variant + "'; expected \"paper\" or \"robust\"");
    }
  }
  read_fields<AgentParams>(agent, kAgentFields, params);
  if (const toml::table* robust_raw = sub_table(agent, "robust")) {
    const Table robust(top.source(), *robust_raw, "agent.robust",
                       field_keys<RobustOptions>(kRobustFields, {}));
    read_fields<RobustOptions>(robust, kRobustFields, params.robust);
  }
}

}  // namespace cobuild::sim::scene_detail
