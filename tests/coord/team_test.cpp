// End to end without physics: several agents on an in-memory radio over the toy body model.
#include <gtest/gtest.h>

#include "cobuild/coord/testing/harness.hpp"

namespace cobuild::coord {
namespace {

using testing::caps;
using testing::make_task;
using testing::Team;

constexpr Capability kBlob = Capability::blob_finder;
constexpr Capability kProdB = Capability::prod_b;

// Two finds, a single-robot push, a two-robot push with a soft dependency on it.
Mission toy_mission() {
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::find, 1));
  m.tasks.push_back(make_task(1, TaskKind::find, 1));
  m.tasks.push_back(make_task(2, TaskKind::push, 1, {0}));
  m.tasks.push_back(make_task(3, TaskKind::push, 2, {1}, {2}, caps({kBlob, kProdB})));
  return m;
}

std::vector<RobotSpec> toy_team() {
  return {{0, caps({kBlob})},
          {1, caps({kBlob})},
          {2, caps({kBlob, kProdB})},
          {3, caps({kBlob, kProdB})},
          {4, caps({kBlob, kProdB})}};
}

Team toy(AgentParams params, double loss = 0.0, std::uint64_t seed = 1) {
  return Team(toy_mission(), toy_team(), {0.0, 2.0, 4.0, 6.0, 8.0}, {1.0, 7.0, 3.0, 5.0}, params,
              loss, seed);
}

// Role exclusivity (III.B) and the summary fields every other module reads, checked every step.
void check_roles(const Team& team) {
  for (std::size_t r = 0; r < team.states.size(); ++r) {
    if (!team.alive[r]) continue;
    const AgentState& s = team.states[r];
    switch (s.role) {
      case Role::idle:
        EXPECT_EQ(s.role_task, kNone);
        EXPECT_EQ(s.executing, kNone);
        break;
      case Role::auctioneer:
        EXPECT_EQ(s.auction.task, s.role_task);
        EXPECT_EQ(s.executing, kNone);  // never auctioneer and executor at once
        break;
      case Role::leader:
        EXPECT_EQ(s.leader, static_cast<RobotId>(r));
        EXPECT_EQ(s.executing, s.role_task);
        break;
      case Role::member:
        EXPECT_NE(s.leader, static_cast<RobotId>(r));
        EXPECT_EQ(s.executing, s.role_task);
        break;
    }
    EXPECT_TRUE(std::is_sorted(s.bidding.begin(), s.bidding.end()));
  }
}

// Every executor's hard dependencies hold in the world when it is commanded to execute.
void check_hard_deps(const Team& team) {
  for (const Command& c : team.last_commands) {
    if (c.task == kNone) continue;
    for (TaskId dep : team.mission().tasks[static_cast<std::size_t>(c.task)].hard_deps) {
      EXPECT_TRUE(team.world.done[static_cast<std::size_t>(dep)]) << "task " << c.task;
    }
  }
}

void check_all(const Team& team) {
  check_roles(team);
  check_hard_deps(team);
}

TEST(EndToEnd, ToyMissionCompletesWithNoLossRobust) {
  Team team = toy(AgentParams{});
  const int steps = team.run_until_done(120, check_all);
  EXPECT_GT(steps, 0);
  EXPECT_LT(steps, 60);
  for (int i = 0; i < 3; ++i)
    team.run_step();  // the last completion reaches everybody
  for (const AgentState& s : team.states) {
    EXPECT_EQ(s.tasks[3].status, TaskStatus::completed);
  }
}

TEST(EndToEnd, ToyMissionCompletesWithNoLossPaper) {
  Team team = toy(testing::paper_params());
  EXPECT_GT(team.run_until_done(120, check_all), 0);
}

TEST(EndToEnd, RobustVariantCompletesTheToyMissionAtHalfMessageLoss) {
  int completed = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Team team = toy(AgentParams{}, 0.5, seed);
    completed += team.run_until_done(200, check_all) > 0 ? 1 : 0;
  }
  EXPECT_EQ(completed, 10);
}

TEST(FailureDetection, CrashedExecutorsTaskTurnsFreeAndAnotherRobotCompletesIt) {
  // One find far away; whoever takes it crashes on the way.
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::find, 1));
  Team team(m, testing::uniform_team(3), {0.0, 1.0, 2.0}, {12.0}, testing::paper_params());
  RobotId crashed = kNone;
  for (int i = 0; i < 5; ++i)
    team.run_step();
  for (std::size_t r = 0; r < team.states.size(); ++r) {
    if (team.states[r].executing == 0) crashed = static_cast<RobotId>(r);
  }
  ASSERT_NE(crashed, kNone);
  team.crash(crashed);
  EXPECT_GT(team.run_until_done(100), 0);
}

TEST(FailureDetection, CrashedLeaderOfATwoRobotPushIsReplaced) {
  Team team = toy(AgentParams{});
  RobotId crashed = kNone;
  for (int i = 0; i < 80 && crashed == kNone; ++i) {
    team.run_step();
    for (std::size_t r = 0; r < team.states.size(); ++r) {
      if (team.states[r].role == Role::leader && team.states[r].role_task == 3) {
        crashed = static_cast<RobotId>(r);
      }
    }
  }
  ASSERT_NE(crashed, kNone);
  ASSERT_FALSE(team.world.done[3]);
  team.crash(crashed);
  EXPECT_GT(team.run_until_done(200, check_all), 0);
}

TEST(Determinism, SameSeedSameRun) {
  auto trace = [](std::uint64_t seed) {
    Team team = toy(AgentParams{}, 0.3, seed);
    std::vector<int> roles;
    for (int i = 0; i < 60; ++i) {
      team.run_step();
      for (const AgentState& s : team.states)
        roles.push_back(static_cast<int>(s.role) * 100 + s.role_task);
    }
    return roles;
  };
  EXPECT_EQ(trace(4), trace(4));
  EXPECT_NE(trace(4), trace(5));  // the seed reaches the run (loss draws), so the check has teeth
}

}  // namespace
}  // namespace cobuild::coord
