// The invariant checker fed hand-made steps: a clean step passes, each broken rule is caught
// with its step and robots.
#include <gtest/gtest.h>

#include "cobuild/sim/invariants.hpp"
#include "paper_scene.hpp"

namespace cobuild::sim {
namespace {

struct StepBuilder {
  coord::Mission mission = testing::paper_mission();
  std::vector<coord::AgentState> agents = std::vector<coord::AgentState>(3);
  bool alive[3] = {true, true, true};
  std::vector<coord::Command> commands = std::vector<coord::Command>(3);
  bool before[10] = {};
  bool after[10] = {};
  std::vector<physics::PushProgress> pushes;
  long receptions = 0, delivered = 0, lost = 0;

  StepFacts facts(int step) const {
    StepFacts f;
    f.step = step;
    f.agents = agents;
    f.alive = alive;
    f.commands = commands;
    f.done_before = before;
    f.done_after = after;
    f.pushes = pushes;
    f.receptions = receptions;
    f.delivered = delivered;
    f.lost = lost;
    return f;
  }
};

void execute(StepBuilder& s, coord::RobotId robot, coord::TaskId task, coord::Role role,
             bool push = false) {
  s.agents[robot].role = role;
  s.agents[robot].role_task = task;
  s.agents[robot].executing = task;
  s.commands[robot].task = task;
  s.commands[robot].push_enabled = push;
}

TEST(Invariants, ACleanStepHasNoViolations) {
  StepBuilder s;
  s.before[0] = s.after[0] = true;
  s.after[5] = true;  // push A completes, its hard dependency find A was done
  execute(s, 0, 5, coord::Role::leader, true);
  s.pushes.push_back({5, {0}});
  s.receptions = 4;
  s.delivered = 3;
  s.lost = 1;
  InvariantChecker checker(s.mission);
  EXPECT_TRUE(checker.check(s.facts(1)).empty());
}

TEST(Invariants, RobotInTwoRolesAtOnceIsCaught) {
  StepBuilder s;
  s.agents[1].role = coord::Role::auctioneer;
  s.agents[1].role_task = 2;
  s.agents[1].executing = 1;  // executing one task while auctioneer of another
  InvariantChecker checker(s.mission);
  const auto violations = checker.check(s.facts(7));
  ASSERT_EQ(violations.size(), 1u);
  EXPECT_EQ(violations[0].step, 7);
  EXPECT_EQ(violations[0].robots, (std::vector<coord::RobotId>{1}));
}

TEST(Invariants, LeaderOfOneTaskExecutingAnotherIsCaught) {
  StepBuilder s;
  execute(s, 2, 1, coord::Role::leader);
  s.agents[2].role_task = 3;
  InvariantChecker checker(s.mission);
  EXPECT_EQ(checker.check(s.facts(2)).size(), 1u);
}

TEST(Invariants, TaskStartedBeforeItsHardDependencyIsCaught) {
  StepBuilder s;
  execute(s, 0, 5, coord::Role::leader);  // push A, find A (task 0) not done
  InvariantChecker checker(s.mission);
  const auto violations = checker.check(s.facts(3));
  ASSERT_EQ(violations.size(), 1u);
  EXPECT_EQ(violations[0].robots, (std::vector<coord::RobotId>{0}));
  EXPECT_NE(violations[0].what.find("hard dependency"), std::string::npos);
}

TEST(Invariants, CrashedRobotsDoNotCountAsStartingATask) {
  StepBuilder s;
  execute(s, 0, 5, coord::Role::leader);
  s.alive[0] = false;
  InvariantChecker checker(s.mission);
  EXPECT_TRUE(checker.check(s.facts(3)).empty());
}

TEST(Invariants, PushCompletedBeforeItsSoftDependencyIsCaught) {
  StepBuilder s;
  s.before[1] = s.after[1] = true;
  s.after[6] = true;  // push B1 placed while push A (soft dependency 5) is not
  InvariantChecker checker(s.mission);
  const auto violations = checker.check(s.facts(4));
  ASSERT_EQ(violations.size(), 1u);
  EXPECT_NE(violations[0].what.find("soft dependency"), std::string::npos);
}

TEST(Invariants, TaskCompletedTwiceIsCaught) {
  StepBuilder s;
  InvariantChecker checker(s.mission);
  s.after[0] = true;
  EXPECT_TRUE(checker.check(s.facts(1)).empty());
  s.before[0] = true;
  s.after[0] = false;  // undone (a block pushed out of its slot) ...
  EXPECT_TRUE(checker.check(s.facts(2)).empty());
  s.before[0] = false;
  s.after[0] = true;  // ... and completed again
  const auto violations = checker.check(s.facts(3));
  ASSERT_EQ(violations.size(), 1u);
  EXPECT_EQ(violations[0].step, 3);
  EXPECT_NE(violations[0].what.find("2 times"), std::string::npos);
}

TEST(Invariants, PushProgressWithTooFewSynchronisedMembersIsCaught) {
  StepBuilder s;
  s.before[1] = s.after[1] = true;
  s.before[5] = s.after[5] = true;
  execute(s, 0, 6, coord::Role::leader, true);
  execute(s, 1, 6, coord::Role::member, false);  // not synchronised
  s.pushes.push_back({6, {0, 1}});
  InvariantChecker checker(s.mission);
  const auto violations = checker.check(s.facts(9));
  ASSERT_EQ(violations.size(), 2u);
  EXPECT_EQ(violations[0].robots, (std::vector<coord::RobotId>{1}));     // unsynchronised pusher
  EXPECT_EQ(violations[1].robots, (std::vector<coord::RobotId>{0, 1}));  // 1 of 2 required
  s.commands[1].push_enabled = true;
  EXPECT_TRUE(checker.check(s.facts(10)).empty());
  s.alive[1] = false;  // a crashed robot does not push
  EXPECT_EQ(checker.check(s.facts(11)).size(), 2u);
}

TEST(Invariants, ReceptionsMustBeDeliveredPlusLost) {
  StepBuilder s;
  s.receptions = 5;
  s.delivered = 3;
  s.lost = 1;
  InvariantChecker checker(s.mission);
  EXPECT_EQ(checker.check(s.facts(1)).size(), 1u);
}

}  // namespace
}  // namespace cobuild::sim
