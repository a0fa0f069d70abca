// Robust mechanisms for high loss rates (80-90 %), where the first copy of a message rarely
// arrives: completions repeated with the loss estimate, queries about a soft dependency the robot
// waits on, rejoining a leader that was only silent, a leader query as a standing offer, and bids
// that outlive an extended auction's announced deadline.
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

Message leader_heartbeat(MessageType type, RobotId leader, TaskId task,
                         std::vector<RobotId> members, int sent_step) {
  Message m = msg(type, leader, task);
  m.leader = leader;
  m.members = std::move(members);
  m.cost = 1e9;
  m.step = sent_step;
  return m;
}

// Robot 0 finds task 0 after hearing robot 1's broadcasts with sequence gaps of `gap` (all but one
// in `gap` lost); returns how many steps it broadcasts the completion.
int completion_broadcasts(AgentParams p, int gap) {
  Driver d(0, single_task(TaskKind::find, 1), uniform_team(2), p);
  d.set_reach({-1.0});
  int seq = 0;
  for (int i = 0; i < 40; ++i) {
    std::vector<Message> inbox;
    if (i % gap == 0) {
      Message q = msg(MessageType::query, 1, 0);
      q.seq = seq;
      seq += gap;
      inbox.push_back(q);
    }
    d.step(inbox);
  }
  d.set_reach({1.0});
  d.step({offer(1, 0, {0})});
  BodyReport body = testing::idle_body({1.0});
  body.task = 0;
  body.task_state = BodyTaskState::done;
  d.set_body(body);
  int broadcasts = 0;
  for (int i = 0; i < 60; ++i)
    broadcasts += static_cast<int>(of_type(d.step().outbox, MessageType::completed).size());
  return broadcasts;
}

TEST(AdaptiveTimeouts, ACompletionIsRepeatedUntilAReceiverMissesEveryCopyWithTheFalseAlarmChance) {
  // 7 of 8 broadcasts lost; with the estimate's prior it reads 0.79 (29.2 of 37): a receiver
  // misses k copies with chance 0.79^k, below false_alarm 0.01 from k = 20 on.
  const AgentParams robust;
  EXPECT_EQ(completion_broadcasts(robust, 8), 20);
  // Without loss the configured completed_repeats stand; the paper's single try stays single.
  EXPECT_EQ(completion_broadcasts(robust, 1), robust.robust.completed_repeats);
  AgentParams single = robust;
  single.robust.completed_repeats = 1;
  EXPECT_EQ(completion_broadcasts(single, 8), 1);
  EXPECT_EQ(completion_broadcasts(fixed_robust(), 8), fixed_robust().robust.completed_repeats);
  EXPECT_EQ(completion_broadcasts(paper_params(), 8), 1);
}

TEST(FocusedQueries, ARobotAsksAboutASoftDependencyItWaitsOnThatItBelievesUnderExecution) {
  // Task 0 (this robot's) cannot complete before task 1, which robot 1 executes.
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::push, 1, {}, {1}));
  m.tasks.push_back(make_task(1, TaskKind::push, 1));
  for (const AgentParams& p : {paper_params(), fixed_robust()}) {
    Driver d(0, m, uniform_team(3), p);
    d.set_reach({1.0, -1.0});
    Message executing = msg(MessageType::execution, 1, 1);
    executing.leader = 1;
    d.step({offer(2, 0, {0}), executing});
    ASSERT_EQ(d.state().role, Role::leader);
    ASSERT_EQ(d.state().tasks[1].status, TaskStatus::under_execution);
    int queries = 0;
    for (int i = 0; i < 2 * p.query_period; ++i) {
      for (const Message& q : of_type(d.step().outbox, MessageType::query))
        queries += q.task == 1 ? 1 : 0;
    }
    if (p.variant == ProtocolVariant::paper) {
      EXPECT_EQ(queries, 0);  // the paper queries free tasks only
    } else {
      EXPECT_EQ(queries, 2);  // once per query period until it knows task 1 completed
    }
  }
}

// Robot 1 is made a member of leader 0's coalition, hears nothing until its countdown runs out
// and leaves; returns the step it left.
int leave_silent_leader(Driver& d) {
  d.step({offer(2, 0, {0, 1})});
  EXPECT_EQ(d.state().role, Role::member);
  for (int i = 0; i < 60; ++i) {
    if (!of_type(d.step().outbox, MessageType::leave).empty()) return d.now() - 1;
  }
  ADD_FAILURE() << "never left";
  return -1;
}

TEST(RejoinGuard, AMemberThatLeftASilentLeaderTakesItsStandingOfferSentAfterItLeft) {
  Driver d(1, single_task(TaskKind::push, 2), uniform_team(3), fixed_robust());
  const int left = leave_silent_leader(d);
  ASSERT_NE(d.state().role, Role::member);
  // A sync sent before it left (delayed; its leader may have crashed since) does not count.
  d.step({leader_heartbeat(MessageType::sync, 0, 0, {0, 1}, left - 1)});
  EXPECT_NE(d.state().role, Role::member);
  // One sent after it left comes from a live leader that still counts on it.
  d.step({leader_heartbeat(MessageType::sync, 0, 0, {0, 1}, left + 1)});
  EXPECT_EQ(d.state().role, Role::member);
  EXPECT_EQ(d.state().leader, 0);
}

TEST(RejoinGuard, AMemberThatLeftASilentLeaderMayAskToJoinAtOnceButAReleasedOneMayNot) {
  const Message open_slot = leader_heartbeat(MessageType::max_cost, 0, 0, {0}, 0);
  Driver silent(1, single_task(TaskKind::push, 2), uniform_team(3), fixed_robust());
  leave_silent_leader(silent);
  EXPECT_EQ(of_type(silent.step({open_slot}).outbox, MessageType::join_request).size(), 1u);
  // Released by its leader: the leader decided, so no join request within the guard.
  Driver released(1, single_task(TaskKind::push, 2), uniform_team(3), fixed_robust());
  released.step({offer(2, 0, {0, 1})});
  released.step({msg(MessageType::release, 0, 0, 1)});
  ASSERT_NE(released.state().role, Role::member);
  EXPECT_TRUE(of_type(released.step({open_slot}).outbox, MessageType::join_request).empty());
}

TEST(SyncAsOffer, ALeaderQueryNamingTheRobotLeaderIsTheOfferItMissed) {
  for (const AgentParams& p : {paper_params(), fixed_robust()}) {
    Driver d(0, single_task(TaskKind::push, 2), uniform_team(3), p);
    d.set_reach({-1.0});
    d.step();
    d.set_reach({2.0});
    Message query = msg(MessageType::leader_query, 1, 0, 0);
    query.leader = 0;
    const StepOutput out = d.step({query});
    if (p.variant == ProtocolVariant::paper) {
      EXPECT_NE(d.state().role, Role::leader);  // the paper's leader only follows an offer
      continue;
    }
    EXPECT_EQ(d.state().role, Role::leader);
    EXPECT_EQ(d.state().coalition, (std::vector<RobotId>{0, 1}));
    const auto replies = of_type(out.outbox, MessageType::leader_reply);
    ASSERT_EQ(replies.size(), 1u);
    EXPECT_EQ(replies[0].receiver, 1);
  }
}

TEST(SyncAsOffer, ALeaderQueryAboutACoalitionTheRobotJustCancelledIsDenied) {
  Driver d(0, single_task(TaskKind::push, 2), uniform_team(3), fixed_robust());
  d.step({offer(2, 0, {0, 1})});
  ASSERT_EQ(d.state().role, Role::leader);
  Message leave = msg(MessageType::leave, 1, 0, 0);
  leave.leader = 0;
  d.step({leave});  // its only member leaves ...
  for (int i = 0; i < 40 && d.state().role == Role::leader; ++i)
    d.step();  // ... and the understaffed coalition is cancelled
  ASSERT_NE(d.state().role, Role::leader);
  Message query = msg(MessageType::leader_query, 1, 0, 0);
  query.leader = 0;
  const StepOutput out = d.step({query});
  EXPECT_NE(d.state().role, Role::leader);
  EXPECT_EQ(of_type(out.outbox, MessageType::coalition_cancel).size(), 1u);
}

TEST(RepeatAuction, ABidderKeepsBiddingPastTheDeadlineWhileItBelievesTheAuctionOpen) {
  for (const AgentParams& p : {paper_params(), fixed_robust()}) {
    Driver d(1, single_task(TaskKind::push, 2), uniform_team(3), p);
    Message auction = msg(MessageType::auction, 0, 0);
    auction.auction_id = 1;
    auction.deadline_step = d.now() + 2;
    auction.robot_models = 3;
    d.step({auction});
    int bids_after_deadline = 0;
    for (int i = 0; i < 2 * p.auction_timeout; ++i) {
      const int step = d.now();
      const auto bids = of_type(d.step().outbox, MessageType::bid);
      if (step >= auction.deadline_step) bids_after_deadline += static_cast<int>(bids.size());
    }
    if (p.variant == ProtocolVariant::paper) {
      EXPECT_EQ(bids_after_deadline, 0);  // the paper's bidder bids once
      continue;
    }
    // Every announcement of the extension was lost: it bids on until its belief of the auction
    // expires, auction_timeout steps after the announcement it heard.
    EXPECT_GE(bids_after_deadline, p.auction_timeout - 2);
    EXPECT_LE(bids_after_deadline, p.auction_timeout);
  }
}

}  // namespace
}  // namespace cobuild::coord
