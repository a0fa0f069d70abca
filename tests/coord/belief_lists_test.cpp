// The lists an agent keeps with its task beliefs (AgentState::completed_flags to claimed) say
// what the beliefs say, step after step, whatever the variant and the loss.
#include <gtest/gtest.h>

#include <algorithm>

#include "cobuild/coord/testing/harness.hpp"

namespace cobuild::coord {
namespace {

using testing::caps;
using testing::make_task;
using testing::Team;

Mission chained_mission() {
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::find, 1));
  m.tasks.push_back(make_task(1, TaskKind::find, 1));
  m.tasks.push_back(make_task(2, TaskKind::push, 1, {0}));
  m.tasks.push_back(make_task(3, TaskKind::push, 2, {1}, {2},
                              caps({Capability::blob_finder, Capability::prod_b})));
  return m;
}

std::vector<RobotSpec> mixed_team() {
  const CapabilitySet finder = caps({Capability::blob_finder});
  const CapabilitySet pusher = caps({Capability::blob_finder, Capability::prod_b});
  return {{0, finder}, {1, finder}, {2, pusher}, {3, pusher}, {4, pusher}};
}

void expect_lists_match_beliefs(const Team& team, const std::vector<RobotSpec>& robots) {
  for (std::size_t r = 0; r < team.states.size(); ++r) {
    const AgentState& s = team.states[r];
    const std::size_t n = s.tasks.size();
    ASSERT_EQ(s.completed_flags.size(), n);
    ASSERT_EQ(s.held_flags.size(), n);
    ASSERT_EQ(s.completed_words.size(), (n + 63) / 64);
    std::vector<TaskId> announcing;
    std::vector<TaskId> claimed;
    for (std::size_t i = 0; i < n; ++i) {
      const TaskBelief& b = s.tasks[i];
      const auto id = static_cast<TaskId>(i);
      EXPECT_EQ(s.completed_flags[i] != 0, b.status == TaskStatus::completed) << "robot " << r;
      EXPECT_EQ(((s.completed_words[i / 64] >> (i % 64)) & 1) != 0,
                b.status == TaskStatus::completed)
          << "robot " << r;
      const bool listed = std::count(s.held_tasks.begin(), s.held_tasks.end(), id) == 1;
      EXPECT_EQ(s.held_flags[i] != 0, listed) << "robot " << r << " task " << i;
      if (b.status == TaskStatus::under_auction || b.status == TaskStatus::under_execution) {
        EXPECT_TRUE(listed) << "robot " << r << " task " << i;
      }
      if (b.announce_left > 0) announcing.push_back(id);
      if (b.claimed_block >= 0) claimed.push_back(id);
      const bool capable = robots[r].caps.covers(team.mission().tasks[i].required_caps);
      const bool open =
          std::binary_search(s.open_capable_tasks.begin(), s.open_capable_tasks.end(), id);
      if (capable && b.status != TaskStatus::completed) {
        EXPECT_TRUE(open) << "task " << i;
      }
      if (!capable) {
        EXPECT_FALSE(open) << "task " << i;
      }
    }
    EXPECT_EQ(s.announcing, announcing) << "robot " << r;
    std::vector<RobotId> heard;
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      if (s.robots[i].last_heard_step >= 0) heard.push_back(static_cast<RobotId>(i));
    }
    EXPECT_EQ(s.heard_robots, heard) << "robot " << r;
    EXPECT_EQ(s.claimed, claimed) << "robot " << r;
  }
}

TEST(BeliefLists, AgreeWithTheBeliefsEveryStep) {
  for (const AgentParams& params : {AgentParams{}, testing::paper_params()}) {
    for (const double loss : {0.0, 0.4}) {
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        Team team(chained_mission(), mixed_team(), {0.0, 2.0, 4.0, 6.0, 8.0}, {1.0, 7.0, 3.0, 5.0},
                  params, loss, seed);
        team.run_until_done(150,
                            [](const Team& t) { expect_lists_match_beliefs(t, mixed_team()); });
      }
    }
  }
}

}  // namespace
}  // namespace cobuild::coord
