// The framework's rules one message at a time, continued: action selection (III.D, Fig. 4), role
// exclusivity (III.B), queries and completions (Fig. 3), and the robust variant's additions to
// them.
#include <gtest/gtest.h>

#include "cobuild/coord/testing/harness.hpp"
#include "protocol_fixtures.hpp"

namespace cobuild::coord {
namespace {

using testing::chain;
using testing::Driver;
using testing::fixed_robust;
using testing::heartbeat;
using testing::leader_of;
using testing::make_task;
using testing::msg;
using testing::of_type;
using testing::offer;
using testing::paper_params;
using testing::single_task;
using testing::uniform_team;

// --- Action selection (III.D, Fig. 4) ---

Mission selection_mission() {
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::push, 2));  // joinable coalition
  m.tasks.push_back(make_task(1, TaskKind::push, 2));  // confirmed by an auctioneer
  m.tasks.push_back(make_task(2, TaskKind::find, 1));  // free, cheapest
  return m;
}

TEST(ActionSelection, JoinableCoalitionWithHigherMaxCostComesFirst) {
  Driver d(0, selection_mission(), uniform_team(6), paper_params());
  d.set_reach({9.0, 5.0, 0.0});
  const StepOutput out =
      d.step({heartbeat(MessageType::max_cost, 5, 0, 5, 100.0), offer(4, 1, {0, 3})});
  EXPECT_EQ(of_type(out.outbox, MessageType::join_request, 0).size(), 1u);
  EXPECT_TRUE(of_type(out.outbox, MessageType::auction).empty());
  EXPECT_EQ(d.state().role, Role::idle);
}

TEST(ActionSelection, TaskConfirmedByAnAuctioneerComesBeforeFreeTasks) {
  Driver d(0, selection_mission(), uniform_team(6), paper_params());
  d.set_reach({9.0, 5.0, 0.0});
  d.step({offer(4, 1, {0, 3})});
  EXPECT_EQ(d.state().role, Role::leader);
  EXPECT_EQ(d.state().role_task, 1);
}

TEST(ActionSelection, AmongFreeTasksTheCheapestIsAuctioned) {
  Driver d(0, selection_mission(), uniform_team(6), paper_params());
  d.set_reach({9.0, 5.0, 7.0});
  d.step();
  EXPECT_EQ(d.state().role, Role::auctioneer);
  EXPECT_EQ(d.state().role_task, 1);
}

TEST(ActionSelection, EqualCostsPreferFewerSoftDependenciesThenFewerRequiredRobots) {
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::push, 1, {}, {3}));  // one soft dependency
  m.tasks.push_back(make_task(1, TaskKind::push, 2));           // two robots
  m.tasks.push_back(make_task(2, TaskKind::push, 1));           // one robot, no soft deps
  m.tasks.push_back(make_task(3, TaskKind::find, 1));           // not for this robot
  auto auctioned = [&](std::vector<double> reach, double soft_wait_cost,
                       AgentParams p = paper_params()) {
    p.soft_wait_cost = soft_wait_cost;
    Driver d(0, m, uniform_team(3), p);
    d.set_reach(std::move(reach));
    d.step();
    return d.state().role_task;
  };
  // The paper's rule alone (no expected-wait term in the cost).
  EXPECT_EQ(auctioned({1.0, 1.0, 1.0, -1.0}, 0.0), 2);
  EXPECT_EQ(auctioned({1.0, 1.0, -1.0, -1.0}, 0.0), 1);  // fewer soft dependencies wins
  EXPECT_EQ(auctioned({1.0, 3.0, 2.0, -1.0}, 0.0), 0);   // cost comes first
  // The paper's cost has no expected-wait term, whatever its weight.
  EXPECT_EQ(auctioned({1.0, 3.0, 2.0, -1.0}, 5.0), 0);
  // The robust situation_costs add the expected wait for open soft dependencies, which
  // outweighs 1 m here.
  EXPECT_EQ(auctioned({1.0, 3.0, 2.0, -1.0}, 5.0, testing::fixed_robust()), 2);
}

TEST(ActionSelection, TasksWithOpenHardDependenciesOrMissingCapabilitiesAreNotConsidered) {
  Mission m = chain();
  m.tasks[0].required_caps = testing::caps({Capability::prod_b});
  Driver d(0, m, uniform_team(3), paper_params());  // blob finders only
  d.step();
  EXPECT_EQ(d.state().role, Role::idle);  // task 0 needs prod_b, 1 and 2 wait for it
}

// --- Roles (III.B) ---

TEST(Roles, AuctioneerThatGetsAnOfferGivesUpItsAuctionToBecomeAMember) {
  Driver d(0, selection_mission(), uniform_team(6), paper_params());
  d.set_reach({-1.0, 5.0, 0.0});
  d.step();
  ASSERT_EQ(d.state().role, Role::auctioneer);
  ASSERT_EQ(d.state().role_task, 2);
  const StepOutput out = d.step({offer(4, 1, {3, 0})});
  EXPECT_EQ(of_type(out.outbox, MessageType::auction_cancel, 2).size(), 1u);
  EXPECT_EQ(d.state().role, Role::member);
  EXPECT_EQ(d.state().role_task, 1);
  EXPECT_EQ(d.state().auction.task, kNone);
}

TEST(Roles, LockedCoalitionMemberIgnoresOffersButStillBidsInThePaperVariant) {
  Driver d(1, selection_mission(), uniform_team(6), paper_params());
  d.set_reach({2.0, 5.0, 0.0});
  d.step({offer(4, 0, {0, 1})});
  ASSERT_EQ(d.state().role, Role::member);
  Message auction = msg(MessageType::auction, 3, 2);
  const StepOutput out = d.step({auction, offer(5, 1, {1, 2})});
  EXPECT_EQ(of_type(out.outbox, MessageType::bid, 2).size(), 1u);  // bidder for many
  // The paper's cost: energy (reach 0 + work 1) + exchange cost; no busy term.
  EXPECT_DOUBLE_EQ(of_type(out.outbox, MessageType::bid, 2)[0].cost, 0.0 + 1.0 + 5.0);
  EXPECT_EQ(d.state().role, Role::member);
  EXPECT_EQ(d.state().role_task, 0);
}

// Robust busy_no_bid: a member locked in its coalition does not bid, so no auctioneer drafts it
// into a second coalition whose leader would count it beside its own leader.
TEST(Roles, RobustBusyNoBidKeepsALockedMemberFromBidding) {
  for (const bool busy_no_bid : {true, false}) {
    AgentParams p = fixed_robust();
    p.robust.busy_no_bid = busy_no_bid;
    Driver d(1, selection_mission(), uniform_team(6), p);
    d.set_reach({2.0, 5.0, 0.0});
    d.step({offer(4, 0, {0, 1})});
    ASSERT_EQ(d.state().role, Role::member);
    const StepOutput out = d.step({msg(MessageType::auction, 3, 2)});
    EXPECT_EQ(of_type(out.outbox, MessageType::bid, 2).size(), busy_no_bid ? 0u : 1u)
        << "busy_no_bid " << busy_no_bid;
    EXPECT_EQ(d.state().role_task, 0);
  }
}

// --- Queries and completions (Fig. 3 duties) ---

TEST(Queries, RobotsQueryFreeTasksAndExecutorsAnswer) {
  AgentParams p = paper_params();
  Driver d(0, single_task(TaskKind::find, 1), uniform_team(3), p);
  d.set_reach({-1.0});  // cannot do it, but still asks about it
  EXPECT_EQ(of_type(d.step().outbox, MessageType::query).size(), 1u);

  Driver executor(1, single_task(TaskKind::find, 1), uniform_team(3), p);
  executor.step({offer(2, 0, {1})});
  const auto replies =
      of_type(executor.step({msg(MessageType::query, 0, 0)}).outbox, MessageType::status_reply);
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0].status, TaskStatus::under_execution);
  d.step({replies[0]});
  EXPECT_EQ(d.state().tasks[0].status, TaskStatus::under_execution);
}

TEST(Queries, RobustVariantAnswersQueriesWithKnownCompletions) {
  Driver robust_robot(1, single_task(TaskKind::find, 1), uniform_team(3), AgentParams{});
  robust_robot.step({msg(MessageType::completed, 2, 0)});
  EXPECT_EQ(
      of_type(robust_robot.step({msg(MessageType::query, 0, 0)}).outbox, MessageType::status_reply)
          .size(),
      1u);
  Driver paper_robot(1, single_task(TaskKind::find, 1), uniform_team(3), paper_params());
  paper_robot.step({msg(MessageType::completed, 2, 0)});
  EXPECT_TRUE(
      of_type(paper_robot.step({msg(MessageType::query, 0, 0)}).outbox, MessageType::status_reply)
          .empty());
}

TEST(Completion, BodyReportingDoneCompletesTheTaskAndBroadcastsItWithTheObject) {
  Driver d(0, single_task(TaskKind::find, 1), uniform_team(2), paper_params());
  d.step({offer(1, 0, {0})});
  ASSERT_EQ(d.state().executing, 0);
  BodyReport body = testing::idle_body({1.0});
  body.task = 0;
  body.task_state = BodyTaskState::done;
  body.has_object_estimate = true;
  body.object_estimate = {3.0, 4.0};
  d.set_body(body);
  const StepOutput out = d.step();
  const auto done = of_type(out.outbox, MessageType::completed);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_TRUE(done[0].has_object);
  EXPECT_DOUBLE_EQ(done[0].object.y, 4.0);
  EXPECT_EQ(d.state().tasks[0].status, TaskStatus::completed);
  EXPECT_EQ(d.state().role, Role::idle);
  EXPECT_EQ(out.command.task, kNone);
  ASSERT_EQ(out.command.known_objects.size(), 1u);
  EXPECT_DOUBLE_EQ(out.command.known_objects[0].position.x, 3.0);
}

// The body takes a slot for built when its agent knows the push completed: the command lists the
// tasks completed in the agent's model, and only those.
TEST(Completion, TheCommandListsTheTasksCompletedInTheAgentsModel) {
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::push, 1));
  m.tasks.push_back(make_task(1, TaskKind::push, 1));
  m.tasks.push_back(make_task(2, TaskKind::push, 1));
  Driver d(0, m, uniform_team(3), paper_params());
  EXPECT_TRUE(d.step().command.completed.empty());
  d.step({msg(MessageType::completed, 2, 2)});
  const StepOutput out = d.step({msg(MessageType::completed, 1, 0)});
  EXPECT_EQ(out.command.completed, (std::vector<TaskId>{0, 2}));
}

TEST(Completion, RobustVariantRepeatsTheCompletionBroadcast) {
  AgentParams p = fixed_robust();  // the loss-adapted count: high_loss_test.cpp
  p.robust.completed_repeats = 3;
  Driver d(0, single_task(TaskKind::find, 1), uniform_team(2), p);
  d.step({offer(1, 0, {0})});
  BodyReport body = testing::idle_body({1.0});
  body.task = 0;
  body.task_state = BodyTaskState::done;
  d.set_body(body);
  int broadcasts = 0;
  for (int i = 0; i < 6; ++i)
    broadcasts += of_type(d.step().outbox, MessageType::completed).size();
  EXPECT_EQ(broadcasts, 3);
}

// --- Robust variant: standing offers and adaptive timeouts ---

TEST(Robust, MemberThatMissedItsOfferJoinsFromTheLeadersSync) {
  AgentParams p = fixed_robust();
  Driver d(1, single_task(TaskKind::push, 2), uniform_team(3), p);
  d.set_reach({-1.0});
  d.step();
  d.set_reach({3.0});
  Message sync = heartbeat(MessageType::sync, 0, 0, 0);
  sync.members = {0, 1};
  d.step({sync});
  EXPECT_EQ(d.state().role, Role::member);
  EXPECT_EQ(d.state().leader, 0);

  Driver paper(1, single_task(TaskKind::push, 2), uniform_team(3), paper_params());
  paper.set_reach({-1.0});
  paper.step();
  paper.set_reach({3.0});
  paper.step({sync});
  EXPECT_NE(paper.state().role, Role::member);
}

// Robot 1 first hears robot 2 (one broadcast in eight arrives), then joins robot 0's coalition,
// whose syncs also arrive every 8th step only; returns the step it left the coalition (or -1).
int adaptive_countdown_run(AgentParams p) {
  Driver d(1, single_task(TaskKind::push, 2), uniform_team(3), p);
  d.set_reach({-1.0});
  int seq = 0;
  for (int i = 0; i < 40; ++i) {
    std::vector<Message> inbox;
    if (i % 8 == 0) {
      Message q = msg(MessageType::query, 2, 0);
      q.seq = seq;
      seq += 8;
      inbox.push_back(q);
    }
    d.step(inbox);
  }
  d.set_reach({3.0});
  d.step({offer(2, 0, {0, 1})});
  EXPECT_EQ(d.state().role, Role::member);
  int leader_seq = 0;
  for (int i = 1; i < 100; ++i) {
    std::vector<Message> inbox;
    if (i < 40 && i % 8 == 0) {
      Message s = heartbeat(MessageType::sync, 0, 0, 0);
      s.members = {0, 1};
      s.seq = leader_seq;
      leader_seq += 8;
      inbox.push_back(s);
    }
    d.step(inbox);
    if (d.state().role != Role::member) return i;
  }
  return -1;
}

TEST(Robust, AdaptiveCountdownGrowsWithTheObservedLossRate) {
  const AgentParams robust;
  const int robust_left = adaptive_countdown_run(robust);
  EXPECT_GE(robust_left, 40);  // stayed while the leader was alive, despite 7-step silences
  EXPECT_LE(robust_left, 40 + robust.robust.max_adaptive_steps + 1);
  // The paper's fixed countdown gives a live leader up at its first long silence.
  const AgentParams paper = paper_params();
  const int paper_left = adaptive_countdown_run(paper);
  EXPECT_EQ(paper_left, paper.coalition_countdown + 1);
}

// The member's updates reach the leader every other step (seq gaps of 2: half its broadcasts lost)
// for 31 steps, the last with an update, then stop for `silence` steps; returns the steps of that
// silence in which the leader was still synchronised (pushing, and sending syncs).
int synchronised_through_silence(AgentParams p, int silence) {
  Driver d = leader_of(2, {1}, p);
  int seq = 0;
  for (int i = 0; i <= 30; ++i) {
    std::vector<Message> inbox;
    if (i % 2 == 0) {
      Message update = heartbeat(MessageType::execution, 1, 0, 0);
      update.seq = seq;
      seq += 2;
      inbox.push_back(update);
    }
    const StepOutput out = d.step(inbox);
    if (i >= 2) {
      EXPECT_TRUE(out.command.push_enabled) << "a one-step gap at step " << i;
    }
  }
  int synchronised = 0;
  for (int i = 0; i < silence; ++i) {
    const StepOutput out = d.step();
    if (!out.command.push_enabled) break;
    EXPECT_EQ(of_type(out.outbox, MessageType::sync).size(), 1u);
    ++synchronised;
  }
  return synchronised;
}

TEST(Robust, SyncWindowWidensWithTheObservedLossSoALiveMemberKeepsThePushGoing) {
  // The observed loss is 0.46 (15 of 29 updates heard, with the estimate's prior). A live member
  // is silent that long with chance 0.46^k: sync_miss 0.02 gives a window of 6 steps, which rides
  // out 5 silent steps, and 0.1 one of 3 steps.
  AgentParams robust;
  robust.robust.sync_miss = 0.02;
  EXPECT_EQ(synchronised_through_silence(robust, 5), 5);
  robust.robust.sync_miss = 0.1;
  EXPECT_EQ(synchronised_through_silence(robust, 5), 2);
  // A member gone for good stops the push once the window has run out.
  robust.robust.sync_miss = 0.02;
  EXPECT_EQ(synchronised_through_silence(robust, 20), 5);
}

}  // namespace
}  // namespace cobuild::coord
