// Mechanisms cobuild adds where the paper is silent or loses missions: blocking dependencies of
// a waiting coalition, stale messages, lost blocks, concurrent auctions of different tasks,
// understaffed coalitions, re-offers, second-hand beliefs and object estimates.
#include <gtest/gtest.h>

#include "cobuild/coord/testing/harness.hpp"

namespace cobuild::coord {
namespace {

using testing::Driver;
using testing::fixed_robust;
using testing::make_task;
using testing::msg;
using testing::of_type;
using testing::offer;
using testing::paper_params;
using testing::single_task;
using testing::uniform_team;

Message execution(RobotId sender, TaskId task, RobotId leader, double cost, int step) {
  Message m = msg(MessageType::execution, sender, task);
  m.leader = leader;
  m.cost = cost;
  m.step = step;
  return m;
}

TEST(SoftDependencies, LeaderReleasesAMemberForAFreeTaskItsCoalitionWaitsOn) {
  // Task 0 (two robots) cannot complete before task 1, which nobody executes.
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::push, 2, {}, {1}));
  m.tasks.push_back(make_task(1, TaskKind::push, 1));
  for (const AgentParams& p : {paper_params(), fixed_robust()}) {
    Driver d(0, m, uniform_team(3), p);
    d.set_reach({1.0, -1.0});  // the leader itself cannot do task 1, member 1 can
    d.step({offer(2, 0, {0, 1})});
    ASSERT_EQ(d.state().role, Role::leader);
    const auto releases = of_type(d.step().outbox, MessageType::release);
    EXPECT_EQ(d.state().role, Role::leader);
    if (p.variant == ProtocolVariant::paper) {
      EXPECT_TRUE(releases.empty());  // the paper's coalition waits
      continue;
    }
    ASSERT_EQ(releases.size(), 1u);
    EXPECT_EQ(releases[0].receiver, 1);
  }
}

TEST(CoalitionMaintenance, MessagesSentBeforeAReleaseDoNotReAddTheReleasedMember) {
  Driver d(0, single_task(TaskKind::push, 2), uniform_team(4), fixed_robust());
  d.step({offer(3, 0, {0, 1})});
  d.step({execution(1, 0, 0, 50.0, 0)});
  Message join = msg(MessageType::join_request, 2, 0, 0);
  join.cost = 8.0;
  const int release_step = d.now();
  ASSERT_EQ(of_type(d.step({join}).outbox, MessageType::release).size(), 1u);
  // Robot 1's update of the release step crosses the release: it is stale.
  d.step({execution(1, 0, 0, 50.0, release_step)});
  EXPECT_EQ(d.state().coalition, (std::vector<RobotId>{0, 2}));
}

TEST(LostBlock, StuckPushDistrustsItsObjectEstimateAndAsksTheFinders) {
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::find, 1));
  m.tasks.push_back(make_task(1, TaskKind::push, 1, {0}));
  m.tasks[1].object = 0;
  Driver d(0, m, uniform_team(2), fixed_robust());
  Message done = msg(MessageType::completed, 1, 0);
  done.has_object = true;
  done.object = {4.0, 2.0};
  done.object_step = 0;
  d.set_reach({-1.0, 3.0});
  d.step({done, offer(1, 1, {0})});
  ASSERT_EQ(d.state().role, Role::leader);
  BodyReport body = testing::idle_body({-1.0, 3.0});
  body.task = 1;
  body.task_state = BodyTaskState::stuck;
  d.set_body(body);
  const StepOutput out = d.step();
  EXPECT_EQ(of_type(out.outbox, MessageType::coalition_cancel).size(), 1u);
  EXPECT_EQ(of_type(out.outbox, MessageType::query, 0).size(), 1u);
  EXPECT_EQ(d.state().objects[0].step, -1);
  // Any other robot's estimate now replaces the distrusted one.
  Message reply = msg(MessageType::status_reply, 1, 0, 0);
  reply.status = TaskStatus::completed;
  reply.has_object = true;
  reply.object = {3.0, 2.5};
  reply.object_step = 0;
  d.step({reply});
  EXPECT_DOUBLE_EQ(d.state().objects[0].position.x, 3.0);
}

TEST(ObjectEstimates, TheMostRecentlySensedEstimateWins) {
  Driver d(1, single_task(TaskKind::push, 1), uniform_team(3), paper_params());
  d.set_reach({-1.0});
  Message newer = execution(0, 0, 0, 1.0, 0);
  newer.has_object = true;
  newer.object = {5.0, 5.0};
  newer.object_step = 8;
  Message older = execution(2, 0, 2, 1.0, 0);
  older.has_object = true;
  older.object = {9.0, 9.0};
  older.object_step = 3;
  d.step({newer, older});
  EXPECT_DOUBLE_EQ(d.state().objects[0].position.x, 5.0);
  EXPECT_EQ(d.state().objects[0].step, 8);
}

TEST(Robust, AuctioneerOfAMultiRobotTaskYieldsToAWinningAuctionOfAnotherTask) {
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::push, 2));
  m.tasks.push_back(make_task(1, TaskKind::push, 2));
  auto run = [&](AgentParams p) {
    Driver d(2, m, uniform_team(3), p);
    d.set_reach({1.0, 5.0});
    d.step({msg(MessageType::query, 0, 0), msg(MessageType::query, 1, 0)});  // 3 robot models
    EXPECT_EQ(d.state().role_task, 0);
    Message other = msg(MessageType::auction, 1, 1);
    other.robot_models = 3;
    other.deadline_step = 5;
    return d.step({other});
  };
  const StepOutput robust = run(fixed_robust());
  EXPECT_EQ(of_type(robust.outbox, MessageType::auction_cancel, 0).size(), 1u);
  EXPECT_EQ(of_type(robust.outbox, MessageType::bid, 1).size(), 1u);
  const StepOutput paper = run(paper_params());
  EXPECT_TRUE(of_type(paper.outbox, MessageType::auction_cancel).empty());
}

TEST(Robust, UnderstaffedCoalitionMergesIntoOneLedByASmallerId) {
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::push, 2));
  m.tasks.push_back(make_task(1, TaskKind::push, 2));
  Driver d(3, m, uniform_team(4), fixed_robust());
  d.set_reach({1.0, 2.0});
  d.step({offer(2, 0, {3})});
  ASSERT_EQ(d.state().role, Role::leader);
  Message open = msg(MessageType::max_cost, 1, 1);
  open.leader = 1;
  open.cost = 1e9;  // open slots
  open.members = {1};
  const StepOutput out = d.step({open});
  EXPECT_EQ(of_type(out.outbox, MessageType::coalition_cancel, 0).size(), 1u);
  const auto joins = of_type(out.outbox, MessageType::join_request, 1);
  ASSERT_EQ(joins.size(), 1u);
  EXPECT_EQ(joins[0].receiver, 1);
}

TEST(Robust, AnOfferNeverAnsweredGoesToTheNextBidders) {
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::find, 1));
  AgentParams p = fixed_robust();
  Driver d(0, m, uniform_team(3), p);
  d.set_reach({20.0});
  d.step();
  Message bid1 = msg(MessageType::bid, 1, 0, 0);
  bid1.auction_id = d.state().auction.auction_id;
  bid1.cost = 2.0;
  Message bid2 = bid1;
  bid2.sender = 2;
  bid2.cost = 3.0;
  d.step({bid1, bid2});
  const auto first = of_type(d.step().outbox, MessageType::offer);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].leader, 1);
  RobotId next_leader = kNone;
  for (int i = 0; i < 3 * p.robust.offer_timeout && next_leader == kNone; ++i) {
    for (const Message& o : of_type(d.step().outbox, MessageType::offer)) {
      if (o.leader != 1) next_leader = o.leader;
    }
  }
  EXPECT_EQ(next_leader, 2);
}

TEST(WorldKnowledge, RobustSecondHandExecutionBeliefsAgeFromTheirEvidence) {
  const AgentParams p = fixed_robust();
  Driver d(0, single_task(TaskKind::find, 1), uniform_team(3), p);
  d.set_reach({-1.0});  // only listens
  for (int i = 0; i < 6; ++i)
    d.step();
  Message warning = msg(MessageType::warning, 1, 0, 0);
  warning.status = TaskStatus::under_execution;
  warning.leader = 2;
  warning.evidence_step = 1;  // robot 1 last heard robot 2 execute it at step 1
  d.step({warning});
  EXPECT_EQ(d.state().tasks[0].status, TaskStatus::under_execution);
  EXPECT_EQ(d.state().tasks[0].since_step, 1);
  while (d.now() <= 2 + p.execution_timeout)
    d.step();
  EXPECT_EQ(d.state().tasks[0].status, TaskStatus::free);  // gossip did not keep it alive
}

// Found by cobuild torture (mission 27179 of seed 1): a member heard its auctioneer's repeated
// offer while in the coalition; when its silent (crashed) leader's countdown ran out it left and,
// in the same step, took that offer and followed the crashed leader again.
TEST(RejoinGuard, AnOfferHeardBeforeLeavingDoesNotPutTheMemberBackUnderItsSilentLeader) {
  Driver d(1, single_task(TaskKind::push, 2), uniform_team(3), fixed_robust());
  d.step({offer(2, 0, {0, 1})});
  ASSERT_EQ(d.state().role, Role::member);
  ASSERT_EQ(d.state().leader, 0);
  // Leader 0 is never heard; auctioneer 2 re-sends its offer every step (repeat_offers).
  StepOutput out;
  for (int i = 0; i < 40; ++i) {
    out = d.step({offer(2, 0, {0, 1})});
    if (!of_type(out.outbox, MessageType::leave).empty()) break;
  }
  ASSERT_EQ(of_type(out.outbox, MessageType::leave).size(), 1u);
  EXPECT_TRUE(of_type(out.outbox, MessageType::accept).empty());
  EXPECT_NE(d.state().role, Role::member);  // free to auction the task anew
  EXPECT_EQ(d.state().leader, kNone);
}

// Found by Table 3 under bursty loss (construction.toml, gilbert_elliott, 90 % loss, 2 failures,
// seed 40): robot 5 left leader 7 (its leave lost, leader 7 still listed it), asked leader 6 to
// join (leader 6 listed it at once) and, its request still out, re-adopted leader 7's standing
// offer: listed by both leaders for 37 steps (bound 36).
TEST(RejoinGuard, ARobotWhoseJoinRequestIsOutDoesNotReadoptTheCoalitionItJustLeft) {
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::push, 2));
  m.tasks.push_back(make_task(1, TaskKind::push, 2));
  const AgentParams p = fixed_robust();
  Driver d(2, m, uniform_team(4), p);
  d.step({offer(3, 0, {0, 2})});
  ASSERT_EQ(d.state().role, Role::member);
  int left = -1;  // leader 0 falls silent: robot 2 leaves when its countdown runs out
  for (int i = 0; i < 40 && left < 0; ++i) {
    if (!of_type(d.step().outbox, MessageType::leave).empty()) left = d.now() - 1;
  }
  ASSERT_GE(left, 0);
  Message open_slot = msg(MessageType::max_cost, 1, 1);
  open_slot.leader = 1;
  open_slot.members = {1};
  open_slot.cost = 1e9;  // an understaffed coalition: any capable robot may join
  std::vector<Message> joins;
  while (d.now() <= left + p.coalition_countdown)
    joins = of_type(d.step({open_slot}).outbox, MessageType::join_request);
  ASSERT_EQ(joins.size(), 1u);  // its request to leader 1 is out
  ASSERT_EQ(joins[0].receiver, 1);
  // Past the plain rejoin guard, leader 0's sync still names robot 2 (sync_as_offer).
  Message sync = msg(MessageType::sync, 0, 0);
  sync.leader = 0;
  sync.members = {0, 2};
  const StepOutput out = d.step({sync});
  EXPECT_TRUE(of_type(out.outbox, MessageType::accept).empty());
  EXPECT_NE(d.state().role, Role::member);
  // Leader 1's answer makes it a member there.
  Message accept = msg(MessageType::join_accept, 1, 1, 2);
  accept.leader = 1;
  accept.members = {1, 2};
  d.step({accept});
  EXPECT_EQ(d.state().role, Role::member);
  EXPECT_EQ(d.state().leader, 1);
}

// Found by cobuild torture (two robots, finds that wait softly on a two-robot push): each robot
// auctioned its cheaper find, led it, cancelled it for the push it waits on
// (release_for_blocking_dependency) and auctioned the find again, forever.
TEST(SoftDependencies, AnIdleRobotAuctionsTheFreeDependencyBeforeTheTaskWaitingOnIt) {
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::push, 2));
  m.tasks.push_back(make_task(1, TaskKind::find, 1, {}, {0}));
  Driver d(0, m, uniform_team(2), fixed_robust());
  d.set_reach({5.0, 1.0});  // the waiting find is the cheaper
  d.step();
  ASSERT_EQ(d.state().role, Role::auctioneer);
  EXPECT_EQ(d.state().role_task, 0);
}

// Found by cobuild torture (mission 3503: a two-robot push waits softly on a three-robot push,
// and the only three robots able to push are the waiting coalition): released one at a time, each
// auctioned the dependency alone, found no bidder and went back to the waiting coalition.
TEST(SoftDependencies, LeaderCancelsWhenTheDependencyItWaitsOnNeedsTheWholeCoalition) {
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::push, 2, {}, {1}));
  m.tasks.push_back(make_task(1, TaskKind::push, 3));
  Driver d(0, m, uniform_team(3), fixed_robust());
  // Robot 2 leads task 1 while robot 0 takes the lead of task 0 with member 1.
  d.step({offer(1, 0, {0, 1}), execution(2, 1, 2, 1.0, 0)});
  ASSERT_EQ(d.state().role, Role::leader);
  ASSERT_EQ(d.state().role_task, 0);
  for (int s = 1; s < 10; ++s) {
    d.step({execution(1, 0, 0, 1.0, s - 1), execution(2, 1, 2, 1.0, s - 1)});
    ASSERT_EQ(d.state().role, Role::leader);
  }
  // Robot 2 gives task 1 up: it is free, and one robot outside cannot take it alone.
  const auto out =
      d.step({execution(1, 0, 0, 1.0, 9), msg(MessageType::coalition_cancel, 2, 1)}).outbox;
  EXPECT_NE(d.state().role, Role::leader);
  EXPECT_EQ(of_type(out, MessageType::coalition_cancel).size(), 1u);
  EXPECT_TRUE(of_type(out, MessageType::release).empty());
}

TEST(SoftDependencies, LeaderReleasesAsManyMembersAsTheDependencyNeedsAtOnce) {
  // Task 1 needs two robots; nobody outside the coalition of three is heard free: the leader
  // releases both members in one step and keeps its own task's role.
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::push, 3, {}, {1}));
  m.tasks.push_back(make_task(1, TaskKind::push, 2));
  Driver d(0, m, uniform_team(3), fixed_robust());
  d.set_reach({1.0, -1.0});  // the leader itself cannot do task 1
  d.step({offer(2, 0, {0, 1, 2})});
  ASSERT_EQ(d.state().role, Role::leader);
  const auto releases = of_type(d.step().outbox, MessageType::release);
  EXPECT_EQ(d.state().role, Role::leader);
  ASSERT_EQ(releases.size(), 2u);
  EXPECT_EQ(releases[0].receiver, 1);
  EXPECT_EQ(releases[1].receiver, 2);
}

TEST(SoftDependencies, AnIdleRobotAuctionsAFreeDependencyBeforeTheCoalitionTaskWaitingOnIt) {
  // After the waiting coalition is cancelled, its robots must not take the waiting task again.
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::push, 2, {}, {1}));
  m.tasks.push_back(make_task(1, TaskKind::push, 3));
  Driver d(0, m, uniform_team(3), fixed_robust());
  d.set_reach({1.0, 20.0});  // the waiting task is by far the cheaper
  d.step();
  ASSERT_EQ(d.state().role, Role::auctioneer);
  EXPECT_EQ(d.state().role_task, 1);
}

// Found by cobuild torture (mission 73221): the last robot able to push led the push, left it for
// a cheaper find that waits softly on that push, gave the find up for the push it waits on (now
// free), and so on every few steps, for 800 steps.
TEST(SoftDependencies, AnExecutorDoesNotLeaveItsTaskForATaskWaitingOnIt) {
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::push, 1));
  m.tasks.push_back(make_task(1, TaskKind::find, 1, {}, {0}));
  Driver d(0, m, uniform_team(2), fixed_robust());
  d.set_reach({80.0, 1.0});  // the waiting find is by far the cheaper
  for (int s = 0; s < 12 && d.state().role != Role::leader; ++s)
    d.step();
  ASSERT_EQ(d.state().role, Role::leader);
  ASSERT_EQ(d.state().role_task, 0);
  for (int s = 0; s < 10; ++s) {
    d.step();
    EXPECT_EQ(d.state().role_task, 0) << "step " << s;
  }
}

}  // namespace
}  // namespace cobuild::coord
