// The safety checker fed hand-made histories of agent states: a legal history passes, and for
// each invariant a history that breaks it is caught, with its step, robots and invariant name.
#include <gtest/gtest.h>

#include <algorithm>

#include "cobuild/coord/testing/harness.hpp"
#include "cobuild/sim/invariants.hpp"
#include "paper_scene.hpp"

namespace cobuild::sim {
namespace {

using coord::RobotId;
using coord::Role;
using coord::TaskId;

// The paper's variant: fixed timeouts, so the bounds are small and known.
coord::AgentParams paper_params() {
  coord::AgentParams params;
  params.variant = coord::ProtocolVariant::paper;
  return params;
}

// Four robots: 0 can push A and C, 1 and 2 can push B, 3 can only find.
std::vector<coord::RobotSpec> small_team() {
  return {{0, testing::caps({0, 1, 2})},
          {1, testing::caps({0, 1, 3})},
          {2, testing::caps({0, 1, 3})},
          {3, testing::caps({0, 1})}};
}

struct History {
  static constexpr int kRobots = 4;
  static constexpr int kTasks = 10;
  coord::Mission mission = testing::paper_mission();
  std::vector<coord::RobotSpec> team = small_team();
  std::vector<coord::AgentState> agents = std::vector<coord::AgentState>(kRobots);
  bool alive[kRobots] = {true, true, true, true};
  std::vector<coord::Command> commands = std::vector<coord::Command>(kRobots);
  bool before[kTasks] = {};
  bool after[kTasks] = {};
  std::vector<physics::PushProgress> pushes;
  std::vector<coord::Message> messages;
  std::vector<Reception> receptions;
  InvariantChecker checker{mission, team, paper_params()};

  History() {
    for (coord::AgentState& a : agents)
      a.tasks.resize(kTasks);
  }

  StepFacts facts(int step) const {
    StepFacts f;
    f.step = step;
    f.agents = agents;
    f.alive = alive;
    f.commands = commands;
    f.done_before = before;
    f.done_after = after;
    f.pushes = pushes;
    f.messages = messages;
    f.receptions = receptions;
    return f;
  }
  std::vector<InvariantViolation> check(int step) { return checker.check(facts(step)); }
  // Checks steps first..last and returns every violation; the world's truth carries over.
  std::vector<InvariantViolation> run(int first, int last) {
    std::vector<InvariantViolation> all;
    for (int step = first; step <= last; ++step) {
      for (InvariantViolation& v : check(step))
        all.push_back(std::move(v));
      for (int t = 0; t < kTasks; ++t)
        before[t] = after[t];
    }
    return all;
  }

  void lead(RobotId robot, TaskId task, std::vector<RobotId> coalition, bool push = false) {
    coord::AgentState& a = agents[robot];
    a.role = Role::leader;
    a.role_task = task;
    a.executing = task;
    a.leader = robot;
    a.coalition = std::move(coalition);
    commands[robot].task = task;
    commands[robot].push_enabled = push;
  }
  void join(RobotId robot, TaskId task, RobotId leader, bool push = false) {
    coord::AgentState& a = agents[robot];
    a.role = Role::member;
    a.role_task = task;
    a.executing = task;
    a.leader = leader;
    a.coalition = {leader, robot};
    std::sort(a.coalition.begin(), a.coalition.end());
    commands[robot].task = task;
    commands[robot].push_enabled = push;
  }
  void idle(RobotId robot) {
    const std::vector<coord::TaskBelief> beliefs = agents[robot].tasks;
    agents[robot] = coord::AgentState();
    agents[robot].tasks = beliefs;
    commands[robot] = coord::Command{};
  }
  // `receiver` got `sender`'s sync for `task` (leader = sender) in this step's medium phase.
  void hears_leader(RobotId receiver, RobotId sender, TaskId task) {
    coord::Message m = coord::testing::msg(coord::MessageType::sync, sender, task);
    m.leader = sender;
    messages.push_back(m);
    receptions.push_back({static_cast<int>(messages.size()) - 1, receiver, true});
  }
  void silence() {
    messages.clear();
    receptions.clear();
  }
  // The finds and push A are done: every push may start.
  void finds_done() {
    for (int t = 0; t <= 5; ++t)
      before[t] = after[t] = true;
  }
  void believe_completed(RobotId robot, TaskId task) {
    agents[robot].tasks[task].status = coord::TaskStatus::completed;
  }
};

std::vector<std::string> names(const std::vector<InvariantViolation>& violations) {
  std::vector<std::string> out;
  for (const InvariantViolation& v : violations)
    out.push_back(v.invariant + " @" + std::to_string(v.step) + ": " + v.what);
  return out;
}

::testing::AssertionResult no_violations(const std::vector<InvariantViolation>& violations) {
  if (violations.empty()) return ::testing::AssertionSuccess();
  auto failure = ::testing::AssertionFailure();
  for (const std::string& line : names(violations))
    failure << line << '\n';
  return failure;
}

TEST(Invariants, BoundsComeFromTheAgentParameters) {
  const InvariantBounds paper = invariant_bounds(paper_params());
  EXPECT_EQ(paper.two_leaders, 10 + 2);        // execution timeout + auction duration
  EXPECT_EQ(paper.two_coalitions, 3 + 6 + 2);  // offer validity + member timeout + 2
  EXPECT_EQ(paper.crashed_leader, 6 + 3);      // coalition countdown + delay + leader query
  coord::AgentParams robust;                   // adaptive timeouts, capped at 30 steps
  const InvariantBounds adapted = invariant_bounds(robust);
  EXPECT_EQ(adapted.two_leaders, 31 + 31);
  EXPECT_EQ(adapted.two_coalitions, 3 + 31 + 2);
  EXPECT_EQ(adapted.crashed_leader, 31 + 3);
  robust.robust.adaptive_timeouts = false;
  EXPECT_EQ(invariant_bounds(robust).two_leaders, 12);
}

// A legal run of 40 steps: finds, a two-robot push with its soft dependency done, two leaders of
// one find that resolve when one hears the other, a leader crash its member notices in time.
TEST(Invariants, ALegalHistoryHasNoViolations) {
  History h;
  // Steps 1-5: robot 0 and robot 3 both lead find A without hearing of each other, then 3 hears
  // 0 and cancels (the paper's parallel-execution precaution).
  h.lead(0, 0, {0});
  h.lead(3, 0, {3});
  EXPECT_TRUE(no_violations(h.run(1, 4)));
  h.hears_leader(3, 0, 0);
  h.idle(3);
  EXPECT_TRUE(no_violations(h.run(5, 5)));
  h.silence();
  // Step 6: find A done; robot 0 believes it completed.
  h.after[0] = true;
  h.believe_completed(0, 0);
  h.idle(0);
  h.believe_completed(0, 0);
  EXPECT_TRUE(no_violations(h.run(6, 6)));
  // Steps 7-12: robot 0 pushes A (its hard dependency, find A, is done), alone, synchronised.
  h.lead(0, 5, {0}, true);
  for (int step = 7; step <= 12; ++step) {
    h.pushes = {{5, {0}}};
    if (step == 12) h.after[5] = true;
    EXPECT_TRUE(no_violations(h.run(step, step)));
  }
  h.pushes.clear();
  h.idle(0);
  h.believe_completed(0, 5);
  // Steps 13-20: find B1 done by 3, then 1 leads push B1 with 2 as member (soft dep: push A).
  h.lead(3, 1, {3});
  EXPECT_TRUE(no_violations(h.run(13, 14)));
  h.after[1] = true;
  h.idle(3);
  h.believe_completed(3, 1);
  EXPECT_TRUE(no_violations(h.run(15, 15)));
  h.lead(1, 6, {1, 2}, true);
  h.join(2, 6, 1, true);
  for (int step = 16; step <= 20; ++step) {
    h.pushes = {{6, {1, 2}}};
    EXPECT_TRUE(no_violations(h.run(step, step)));
  }
  h.pushes.clear();
  // Step 21: leader 1 crashes; member 2 follows it for its countdown (9 steps) and leaves.
  h.alive[1] = false;
  h.commands[1] = coord::Command{};
  h.commands[2].push_enabled = false;
  EXPECT_TRUE(no_violations(h.run(21, 21 + h.checker.bounds().crashed_leader - 1)));
  h.idle(2);
  EXPECT_TRUE(no_violations(h.run(30, 40)));
}

// Parallel execution (III.C): two leaders of one task that hear each other must resolve it.
TEST(Invariants, TwoLeadersOfOneTaskThatHearEachOtherAreCaught) {
  History h;
  h.lead(0, 0, {0});
  h.lead(3, 0, {3});
  h.hears_leader(3, 0, 0);
  h.hears_leader(0, 3, 0);
  const int bound = h.checker.bounds().two_leaders;
  EXPECT_TRUE(no_violations(h.run(1, bound)));
  const auto violations = h.run(bound + 1, bound + 10);
  ASSERT_EQ(violations.size(), 1u) << ::testing::PrintToString(names(violations));
  EXPECT_EQ(violations[0].invariant, "two_leaders");
  EXPECT_EQ(violations[0].step, bound + 1);
  EXPECT_EQ(violations[0].robots, (std::vector<RobotId>{0, 3}));
}

TEST(Invariants, TwoLeadersThatCannotHearEachOtherAreNotAViolation) {
  History h;  // at 100 % loss every robot leads alone
  h.lead(0, 0, {0});
  h.lead(3, 0, {3});
  EXPECT_TRUE(no_violations(h.run(1, 100)));
  // A leader message of another task, or a lost one, tells nothing about this task.
  h.hears_leader(3, 0, 1);
  h.receptions.push_back({0, 0, false});
  EXPECT_TRUE(no_violations(h.run(101, 200)));
}

// Roles (III.B): a robot is in at most one coalition.
TEST(Invariants, RobotInTwoLiveCoalitionsIsCaught) {
  History h;
  h.finds_done();
  h.lead(1, 6, {1, 2});
  h.join(2, 6, 1);
  h.lead(0, 9, {0, 2});  // leader of push C lists robot 2 too
  const int bound = h.checker.bounds().two_coalitions;
  EXPECT_TRUE(no_violations(h.run(1, bound)));
  const auto violations = h.run(bound + 1, bound + 5);
  ASSERT_EQ(violations.size(), 1u) << ::testing::PrintToString(names(violations));
  EXPECT_EQ(violations[0].invariant, "two_coalitions");
  EXPECT_EQ(violations[0].step, bound + 1);
  EXPECT_EQ(violations[0].robots, (std::vector<RobotId>{0, 1, 2}));
  // A crashed leader's list does not count: no new episode.
  h.alive[0] = false;
  EXPECT_TRUE(no_violations(h.run(bound + 6, 3 * bound)));
}

TEST(Invariants, ALeaderListedByAnotherLeaderIsInTwoCoalitions) {
  History h;
  h.finds_done();
  h.lead(1, 6, {1, 2});
  h.lead(2, 7, {2});
  const auto violations = h.run(1, h.checker.bounds().two_coalitions + 1);
  ASSERT_EQ(violations.size(), 1u);
  EXPECT_EQ(violations[0].invariant, "two_coalitions");
  EXPECT_EQ(violations[0].robots, (std::vector<RobotId>{1, 2}));
}

// Failure detection of leaders (III.C): a member leaves a crashed leader within its countdown.
TEST(Invariants, MemberFollowingACrashedLeaderBeyondItsCountdownIsCaught) {
  History h;
  h.finds_done();
  h.lead(1, 6, {1, 2}, true);
  h.join(2, 6, 1, true);
  EXPECT_TRUE(no_violations(h.run(1, 24)));
  h.alive[1] = false;  // crashes at step 25
  h.commands[1] = coord::Command{};
  const int bound = h.checker.bounds().crashed_leader;
  EXPECT_TRUE(no_violations(h.run(25, 25 + bound - 1)));
  const auto violations = h.run(25 + bound, 25 + bound + 10);
  ASSERT_EQ(violations.size(), 1u) << ::testing::PrintToString(names(violations));
  EXPECT_EQ(violations[0].invariant, "member_follows_crashed_leader");
  EXPECT_EQ(violations[0].step, 25 + bound);
  EXPECT_EQ(violations[0].robots, (std::vector<RobotId>{2}));
}

// The task FSM (Fig. 2): completed is final, so nobody may believe a task completed early.
TEST(Invariants, BeliefInACompletionTheWorldDoesNotHoldIsCaught) {
  History h;
  h.believe_completed(3, 2);
  auto violations = h.run(1, 5);
  ASSERT_EQ(violations.size(), 1u) << ::testing::PrintToString(names(violations));
  EXPECT_EQ(violations[0].invariant, "false_completion");
  EXPECT_EQ(violations[0].step, 1);
  EXPECT_EQ(violations[0].robots, (std::vector<RobotId>{3}));
  h.after[2] = true;  // the world catches up: no more violation
  EXPECT_TRUE(no_violations(h.run(6, 8)));
  // A crashed robot's beliefs do not count.
  History crashed;
  crashed.believe_completed(3, 2);
  crashed.alive[3] = false;
  EXPECT_TRUE(no_violations(crashed.run(1, 3)));
}

// Roles (III.B): a robot executes a task only as that task's leader or member.
TEST(Invariants, ExecutionOutsideItsRoleIsCaught) {
  History h;
  h.agents[1].role = Role::auctioneer;
  h.agents[1].role_task = 2;
  h.commands[1].task = 1;  // executing one task while auctioneer of another
  auto violations = h.check(7);
  ASSERT_EQ(violations.size(), 1u);
  EXPECT_EQ(violations[0].invariant, "execution_role");
  EXPECT_EQ(violations[0].step, 7);
  EXPECT_EQ(violations[0].robots, (std::vector<RobotId>{1}));

  History other;
  other.lead(3, 3, {3});
  other.commands[3].task = 1;  // leader of find B3, executing find B1
  EXPECT_EQ(names(other.check(2)).size(), 1u);
  History none;
  none.agents[0].role = Role::member;  // a member of no task
  violations = none.check(1);
  ASSERT_EQ(violations.size(), 1u);
  EXPECT_EQ(violations[0].invariant, "execution_role");
}

// Task model (III.A): only robots whose capabilities cover the task's execute it.
TEST(Invariants, ExecutionWithoutTheRequiredCapabilitiesIsCaught) {
  History h;
  h.before[0] = h.after[0] = true;
  h.lead(3, 5, {3});  // robot 3 (blob finder, sonar) pushes A, which needs prod_ac
  auto violations = h.run(1, 4);
  ASSERT_EQ(violations.size(), 1u) << ::testing::PrintToString(names(violations));
  EXPECT_EQ(violations[0].invariant, "capability");
  EXPECT_EQ(violations[0].robots, (std::vector<RobotId>{3}));
  h.lead(0, 5, {0});  // robot 0 can
  h.idle(3);
  EXPECT_TRUE(no_violations(h.run(5, 6)));
}

// Task model (III.A): hard dependencies: cannot start before they are completed.
TEST(Invariants, TaskStartedBeforeItsHardDependencyIsCaught) {
  History h;
  h.lead(0, 5, {0});  // push A, find A (task 0) not done
  const auto violations = h.check(3);
  ASSERT_EQ(violations.size(), 1u);
  EXPECT_EQ(violations[0].invariant, "hard_dependency");
  EXPECT_EQ(violations[0].robots, (std::vector<RobotId>{0}));
  EXPECT_NE(violations[0].what.find("hard dependency"), std::string::npos);
}

TEST(Invariants, CrashedRobotsDoNotCountAsStartingATask) {
  History h;
  h.lead(0, 5, {0});
  h.alive[0] = false;
  EXPECT_TRUE(no_violations(h.check(3)));
}

// Task model (III.A): soft dependencies: may start, cannot complete before them.
TEST(Invariants, PushCompletedBeforeItsSoftDependencyIsCaught) {
  History h;
  h.before[1] = h.after[1] = true;
  h.after[6] = true;  // push B1 placed while push A (soft dependency 5) is not
  const auto violations = h.check(4);
  ASSERT_EQ(violations.size(), 1u);
  EXPECT_EQ(violations[0].invariant, "soft_dependency");
  EXPECT_NE(violations[0].what.find("soft dependency"), std::string::npos);
}

TEST(Invariants, FindCompletedBeforeItsSoftDependencyIsCaught) {
  History h;
  h.mission.tasks[2].soft_deps = {1};  // find B2 may not complete before find B1
  InvariantChecker checker(h.mission, h.team, paper_params());
  h.after[2] = true;
  const auto violations = checker.check(h.facts(4));
  ASSERT_EQ(violations.size(), 1u);
  EXPECT_EQ(violations[0].invariant, "soft_dependency");
  h.before[2] = true;
  h.after[1] = true;  // B1 after B2: nothing new completes out of order
  EXPECT_TRUE(no_violations(checker.check(h.facts(5))));
}

TEST(Invariants, TaskCompletedTwiceIsCaught) {
  History h;
  h.after[0] = true;
  EXPECT_TRUE(no_violations(h.check(1)));
  h.before[0] = true;
  h.after[0] = false;  // undone (a block pushed out of its slot) ...
  EXPECT_TRUE(no_violations(h.check(2)));
  h.before[0] = false;
  h.after[0] = true;  // ... and completed again
  const auto violations = h.check(3);
  ASSERT_EQ(violations.size(), 1u);
  EXPECT_EQ(violations[0].invariant, "completed_twice");
  EXPECT_EQ(violations[0].step, 3);
  EXPECT_NE(violations[0].what.find("2 times"), std::string::npos);
}

// Coalition synchronisation (III.C): a push progresses only with enough synchronised members.
TEST(Invariants, PushProgressWithTooFewSynchronisedMembersIsCaught) {
  History h;
  h.before[1] = h.after[1] = true;
  h.before[5] = h.after[5] = true;
  h.lead(1, 6, {1, 2}, true);
  h.join(2, 6, 1, false);  // not synchronised
  h.pushes.push_back({6, {1, 2}});
  auto violations = h.check(9);
  ASSERT_EQ(violations.size(), 2u);
  EXPECT_EQ(violations[0].invariant, "push_without_sync");
  EXPECT_EQ(violations[0].robots, (std::vector<RobotId>{2}));     // unsynchronised pusher
  EXPECT_EQ(violations[1].robots, (std::vector<RobotId>{1, 2}));  // 1 of 2 required
  h.commands[2].push_enabled = true;
  EXPECT_TRUE(no_violations(h.check(10)));
  h.alive[2] = false;  // a crashed robot does not push
  violations = h.check(11);
  EXPECT_EQ(
      std::count_if(violations.begin(), violations.end(),
                    [](const InvariantViolation& v) { return v.invariant == "push_without_sync"; }),
      2);
}

// Experiments (IV): without loss and crashes a feasible mission completes within its budget.
TEST(Invariants, AMissionThatDoesNotCompleteWithoutLossOrCrashBreaksLiveness) {
  const coord::Mission mission = testing::paper_mission();
  const bool done[10] = {true, true, true, true, true, true, false, true, true, false};
  LivenessFacts end;
  end.completed = false;
  end.steps = end.max_steps = end.budget = 200;
  end.done = done;
  const auto violations = check_liveness(mission, end);
  ASSERT_EQ(violations.size(), 1u);
  EXPECT_EQ(violations[0].invariant, "liveness");
  EXPECT_EQ(violations[0].step, 200);
  EXPECT_NE(violations[0].what.find("task 6"), std::string::npos) << violations[0].what;
  EXPECT_NE(violations[0].what.find("task 9"), std::string::npos) << violations[0].what;

  LivenessFacts lossy = end;
  lossy.loss = 0.1;
  EXPECT_TRUE(check_liveness(mission, lossy).empty());
  LivenessFacts crashed = end;
  crashed.crashed = 1;
  EXPECT_TRUE(check_liveness(mission, crashed).empty());
  LivenessFacts short_run = end;  // --max-steps below the scene's budget
  short_run.steps = short_run.max_steps = 50;
  EXPECT_TRUE(check_liveness(mission, short_run).empty());
  LivenessFacts infeasible = end;
  infeasible.feasible = false;
  EXPECT_TRUE(check_liveness(mission, infeasible).empty());
  LivenessFacts completed = end;
  completed.completed = true;
  completed.steps = 150;
  EXPECT_TRUE(check_liveness(mission, completed).empty());
}

}  // namespace
}  // namespace cobuild::sim
