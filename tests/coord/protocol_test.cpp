// The framework's rules one message at a time: auctions (III.E), world knowledge and precautions
// (III.C), synchronisation and failure detection and coalition maintenance (III.F); action
// selection, queries and completions are in selection_test.cpp.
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

Message bid_for(const Driver& d, RobotId sender, double cost) {
  Message m = msg(MessageType::bid, sender, 0, d.model().self.id);
  m.auction_id = const_cast<Driver&>(d).state().auction.auction_id;
  m.cost = cost;
  return m;
}

// --- Auction negotiation (III.E) ---

TEST(Auction, FewerBidsThanRequiredRobotsIsCancelledAtTheDeadline) {
  Driver d(0, single_task(TaskKind::push, 2), uniform_team(3), paper_params());
  const StepOutput first = d.step();
  ASSERT_EQ(of_type(first.outbox, MessageType::auction).size(), 1u);
  const int deadline = of_type(first.outbox, MessageType::auction)[0].deadline_step;
  EXPECT_EQ(d.state().role, Role::auctioneer);
  while (d.now() < deadline) {
    EXPECT_TRUE(of_type(d.step().outbox, MessageType::auction_cancel).empty());
  }
  const StepOutput at_deadline = d.step();  // only its own bid: 1 < 2 required
  EXPECT_EQ(of_type(at_deadline.outbox, MessageType::auction_cancel).size(), 1u);
  EXPECT_TRUE(of_type(at_deadline.outbox, MessageType::offer).empty());
  EXPECT_EQ(d.state().role, Role::idle);
  EXPECT_EQ(d.state().tasks[0].status, TaskStatus::free);
}

TEST(Auction, RobustVariantExtendsAnAuctionShortOfBidsBeforeCancelling) {
  AgentParams p = fixed_robust();
  p.robust.auction_extensions = 1;
  Driver d(0, single_task(TaskKind::push, 2), uniform_team(3), p);
  d.step();
  d.step();
  const StepOutput extended = d.step();  // first deadline
  EXPECT_EQ(of_type(extended.outbox, MessageType::auction).size(), 1u);
  EXPECT_EQ(d.state().role, Role::auctioneer);
  d.step();
  const StepOutput cancelled = d.step();  // second deadline, still one bid
  EXPECT_EQ(of_type(cancelled.outbox, MessageType::auction_cancel).size(), 1u);
}

TEST(Auction, EveryValidReceiverBidsAndTheAuctioneerBidsToo) {
  Driver bidder(1, single_task(TaskKind::find, 1), uniform_team(3), paper_params());
  bidder.set_reach({4.0});
  Message auction = msg(MessageType::auction, 0, 0);
  auction.auction_id = 9;
  auction.deadline_step = 2;
  const StepOutput out = bidder.step({auction});
  const auto bids = of_type(out.outbox, MessageType::bid);
  ASSERT_EQ(bids.size(), 1u);
  EXPECT_EQ(bids[0].receiver, 0);
  EXPECT_EQ(bids[0].auction_id, 9);
  EXPECT_DOUBLE_EQ(bids[0].cost, 4.0 + 1.0 + 5.0);  // reach + work + exchange cost
  EXPECT_EQ(bidder.state().tasks[0].status, TaskStatus::under_auction);
  EXPECT_EQ(bidder.state().bidding, std::vector<TaskId>{0});

  Driver auctioneer(0, single_task(TaskKind::find, 1), uniform_team(3), paper_params());
  auctioneer.step();
  ASSERT_EQ(auctioneer.state().auction.bids.size(), 1u);
  EXPECT_EQ(auctioneer.state().auction.bids[0].bidder, 0);
}

TEST(Roles, ABidderBidsForManyTasksAtOnce) {
  Mission m = single_task(TaskKind::find, 1);
  m.tasks.push_back(make_task(1, TaskKind::find, 1));
  Driver bidder(2, m, uniform_team(4), paper_params());
  bidder.set_reach({3.0, 6.0});
  Message first = msg(MessageType::auction, 0, 0);
  first.deadline_step = 3;
  Message second = msg(MessageType::auction, 1, 1);
  second.deadline_step = 3;
  const auto bids = of_type(bidder.step({first, second}).outbox, MessageType::bid);
  ASSERT_EQ(bids.size(), 2u);
  EXPECT_EQ(bids[0].receiver + bids[1].receiver, 0 + 1);
  EXPECT_EQ(bidder.state().bidding, (std::vector<TaskId>{0, 1}));
  EXPECT_EQ(bidder.state().role, Role::idle);  // bidding is not one of the exclusive roles
}

TEST(Auction, LeaderIsTheCheapestBidderAndMembersAreTheNextInTheRanking) {
  Driver d(0, single_task(TaskKind::push, 3), uniform_team(5), paper_params());
  d.set_reach({10.0});
  d.step();
  d.step({bid_for(d, 1, 4.0), bid_for(d, 2, 9.0), bid_for(d, 3, 2.0), bid_for(d, 4, 20.0)});
  const StepOutput out = d.step();
  const auto offers = of_type(out.outbox, MessageType::offer);
  ASSERT_EQ(offers.size(), 1u);
  EXPECT_EQ(offers[0].leader, 3);
  EXPECT_EQ(offers[0].members, (std::vector<RobotId>{3, 1, 2}));
  EXPECT_EQ(d.state().role, Role::idle);  // not selected: the auction is over
}

TEST(Auction, AuctioneerMaySelectItselfAsLeader) {
  Driver d(0, single_task(TaskKind::push, 2), uniform_team(3), paper_params());
  d.set_reach({0.0});
  d.step();
  d.step({bid_for(d, 1, 30.0), bid_for(d, 2, 40.0)});
  d.step();
  EXPECT_EQ(d.state().role, Role::leader);
  EXPECT_EQ(d.state().coalition, (std::vector<RobotId>{0, 1}));
}

TEST(Auction, BiddersRecentlySeenExecutingAnotherTaskAreSkipped) {
  Mission m = single_task(TaskKind::push, 3);
  m.tasks.push_back(make_task(1, TaskKind::find, 1));
  Driver d(0, m, uniform_team(5), paper_params());
  d.set_reach({10.0, -1.0});
  d.step();
  d.step({bid_for(d, 1, 4.0), bid_for(d, 2, 9.0), bid_for(d, 3, 2.0), bid_for(d, 4, 20.0),
          heartbeat(MessageType::execution, 3, 1, 3)});  // 3 began executing task 1
  const StepOutput out = d.step();
  const auto offers = of_type(out.outbox, MessageType::offer);
  ASSERT_EQ(offers.size(), 1u);
  EXPECT_EQ(offers[0].leader, 1);
  EXPECT_EQ(offers[0].members, (std::vector<RobotId>{1, 2, 0}));
  EXPECT_EQ(d.state().role, Role::member);
  EXPECT_EQ(d.state().leader, 1);
}

// Robot `self` auctions task 0 at step 0 having heard of every robot of a team of `team`.
Driver auctioneer_knowing_all(RobotId self, int team) {
  Driver d(self, single_task(TaskKind::find, 1), uniform_team(team), paper_params());
  std::vector<Message> hello;
  for (RobotId r = 0; r < team; ++r) {
    if (r != self) hello.push_back(msg(MessageType::query, r, 0));
  }
  d.step(hello);
  EXPECT_EQ(d.state().role, Role::auctioneer);
  return d;
}

TEST(Auction, ConcurrentAuctionsOfOneTaskAreWonByMoreRobotModels) {
  Driver d(0, single_task(TaskKind::find, 1), uniform_team(4), paper_params());
  d.step();  // knows only itself: 1 robot model
  Message other = msg(MessageType::auction, 3, 0);
  other.robot_models = 4;
  other.deadline_step = 3;
  const StepOutput out = d.step({other});
  EXPECT_EQ(of_type(out.outbox, MessageType::auction_cancel).size(), 1u);
  ASSERT_EQ(of_type(out.outbox, MessageType::bid).size(), 1u);
  EXPECT_EQ(of_type(out.outbox, MessageType::bid)[0].receiver, 3);
  EXPECT_EQ(d.state().role, Role::idle);
  EXPECT_EQ(d.state().tasks[0].holder, 3);
}

TEST(Auction, ConcurrentAuctionsWithEqualRobotModelsAreWonBySmallerId) {
  Driver winner = auctioneer_knowing_all(1, 3);
  Message from2 = msg(MessageType::auction, 2, 0);
  from2.robot_models = 3;
  from2.deadline_step = 3;
  const StepOutput kept = winner.step({from2});
  EXPECT_TRUE(of_type(kept.outbox, MessageType::auction_cancel).empty());
  EXPECT_EQ(winner.state().role, Role::auctioneer);

  Driver loser = auctioneer_knowing_all(2, 3);
  Message from1 = msg(MessageType::auction, 1, 0);
  from1.robot_models = 3;
  from1.deadline_step = 3;
  const StepOutput lost = loser.step({from1});
  EXPECT_EQ(of_type(lost.outbox, MessageType::auction_cancel).size(), 1u);
  EXPECT_EQ(loser.state().role, Role::idle);
}

// --- Precautions (III.C) ---

TEST(Precaution, MisinformedAuctioneerGetsAWarningAndCorrectsItsModel) {
  Driver informed(1, single_task(TaskKind::find, 1), uniform_team(3), paper_params());
  informed.step({msg(MessageType::completed, 2, 0)});
  Message auction = msg(MessageType::auction, 0, 0);
  auction.deadline_step = 3;
  const auto warnings = of_type(informed.step({auction}).outbox, MessageType::warning);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].receiver, 0);
  EXPECT_EQ(warnings[0].status, TaskStatus::completed);

  Driver misinformed(0, single_task(TaskKind::find, 1), uniform_team(3), paper_params());
  misinformed.step();
  ASSERT_EQ(misinformed.state().role, Role::auctioneer);
  misinformed.step({warnings[0]});
  EXPECT_EQ(misinformed.state().tasks[0].status, TaskStatus::completed);
  EXPECT_EQ(misinformed.state().role, Role::idle);
}

TEST(Precaution, AuctionForATaskUnderExecutionGetsAWarningAndTheAuctionIsCancelled) {
  Driver executor(1, single_task(TaskKind::find, 1), uniform_team(3), paper_params());
  executor.step({offer(2, 0, {1})});
  ASSERT_EQ(executor.state().role, Role::leader);
  Message auction = msg(MessageType::auction, 0, 0);
  const auto warnings = of_type(executor.step({auction}).outbox, MessageType::warning);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].status, TaskStatus::under_execution);
  EXPECT_EQ(warnings[0].leader, 1);

  Driver misinformed(0, single_task(TaskKind::find, 1), uniform_team(3), paper_params());
  misinformed.step();
  const StepOutput out = misinformed.step({warnings[0]});
  EXPECT_EQ(of_type(out.outbox, MessageType::auction_cancel).size(), 1u);
  EXPECT_EQ(misinformed.state().tasks[0].status, TaskStatus::under_execution);
  EXPECT_EQ(misinformed.state().tasks[0].holder, 1);
}

// Regression: gossip about an execution older than the execution timeout used to bounce between
// robots as warnings, cancelling every new auction of a task nobody executed (a livelock).
TEST(Precaution, RobustStaleExecutionGossipIsNoEvidenceAndRaisesNoWarning) {
  const AgentParams params = testing::fixed_robust();
  Driver bystander(1, single_task(TaskKind::find, 1), uniform_team(3), params);
  bystander.set_reach({-1.0});  // cannot do the task itself, so it never auctions it
  for (int i = 0; i < params.execution_timeout + 5; ++i)
    bystander.step();
  Message gossip = msg(MessageType::warning, 2, 0, 1);
  gossip.status = TaskStatus::under_execution;
  gossip.leader = 2;
  gossip.evidence_step = 0;  // older than the execution timeout
  Message auction = msg(MessageType::auction, 0, 0);
  auction.deadline_step = params.execution_timeout + 8;
  const StepOutput out = bystander.step({gossip, auction});
  EXPECT_TRUE(of_type(out.outbox, MessageType::warning).empty());
  EXPECT_NE(bystander.state().tasks[0].status, TaskStatus::under_execution);

  // Fresh evidence still warns the auctioneer.
  Message fresh = gossip;
  fresh.evidence_step = params.execution_timeout + 5;
  const StepOutput warned = bystander.step({fresh, auction});
  EXPECT_EQ(of_type(warned.outbox, MessageType::warning).size(), 1u);
}

// The paper has no evidence age: a warning is news, so the stale gossip warns again.
TEST(Precaution, PaperWarningOfAnExecutionIsBelievedWhateverItsEvidenceAge) {
  const AgentParams params = paper_params();
  Driver bystander(1, single_task(TaskKind::find, 1), uniform_team(3), params);
  bystander.set_reach({-1.0});
  for (int i = 0; i < params.execution_timeout + 5; ++i)
    bystander.step();
  Message gossip = msg(MessageType::warning, 2, 0, 1);
  gossip.status = TaskStatus::under_execution;
  gossip.leader = 2;
  gossip.evidence_step = 0;
  Message auction = msg(MessageType::auction, 0, 0);
  auction.deadline_step = params.execution_timeout + 8;
  const StepOutput out = bystander.step({gossip, auction});
  EXPECT_EQ(of_type(out.outbox, MessageType::warning).size(), 1u);
  EXPECT_EQ(bystander.state().tasks[0].status, TaskStatus::under_execution);
}

Driver observer() {
  Driver d(2, chain(), uniform_team(4), paper_params());
  d.set_reach({-1.0, -1.0, -1.0});  // cannot do anything itself: only listens
  return d;
}

TEST(Precaution, AuctionOfATaskWithHardDependenciesMarksThemCompleted) {
  Driver d = observer();
  Message auction = msg(MessageType::auction, 0, 1);
  d.step({auction});
  EXPECT_EQ(d.state().tasks[0].status, TaskStatus::completed);
  EXPECT_EQ(d.state().tasks[1].status, TaskStatus::under_auction);
}

TEST(Precaution, ExecutionMessageMarksHardDependenciesCompletedRecursively) {
  Driver d = observer();
  d.step({heartbeat(MessageType::execution, 0, 2, 0)});
  EXPECT_EQ(d.state().tasks[1].status, TaskStatus::completed);
  EXPECT_EQ(d.state().tasks[0].status, TaskStatus::completed);
  EXPECT_EQ(d.state().tasks[2].status, TaskStatus::under_execution);
}

TEST(Precaution, CancellationMessagesMarkHardDependenciesCompleted) {
  Driver a = observer();
  a.step({msg(MessageType::auction_cancel, 0, 1)});
  EXPECT_EQ(a.state().tasks[0].status, TaskStatus::completed);
  Driver b = observer();
  b.step({msg(MessageType::coalition_cancel, 0, 1)});
  EXPECT_EQ(b.state().tasks[0].status, TaskStatus::completed);
  Driver c = observer();
  c.step({offer(3, 1, {0})});
  EXPECT_EQ(c.state().tasks[0].status, TaskStatus::completed);
}

TEST(WorldKnowledge, TaskWithoutExecutionMessageForTheTimeoutTurnsFreeInEveryRobotsModel) {
  const AgentParams p = paper_params();
  for (RobotId self = 0; self < 3; ++self) {
    Driver d(self, single_task(TaskKind::find, 1), uniform_team(4), p);
    d.set_reach({-1.0});
    d.step({heartbeat(MessageType::execution, 3, 0, 3)});
    for (int i = 0; i < p.execution_timeout; ++i) {
      d.step();
      EXPECT_EQ(d.state().tasks[0].status, TaskStatus::under_execution);
    }
    d.step();
    EXPECT_EQ(d.state().tasks[0].status, TaskStatus::free) << "robot " << self;
  }
}

TEST(WorldKnowledge, StaleAuctionTurnsFreeAfterTheAuctionTimeout) {
  const AgentParams p = paper_params();
  Driver d(1, single_task(TaskKind::find, 1), uniform_team(3), p);
  d.set_reach({-1.0});
  d.step({msg(MessageType::auction, 0, 0)});
  for (int i = 0; i < p.auction_timeout; ++i)
    d.step();
  EXPECT_EQ(d.state().tasks[0].status, TaskStatus::under_auction);
  d.step();
  EXPECT_EQ(d.state().tasks[0].status, TaskStatus::free);
}

TEST(WorldKnowledge, ExecutionMessagesAreHeartbeatsThatKeepTheTaskUnderExecution) {
  const AgentParams p = paper_params();
  Driver d(1, single_task(TaskKind::find, 1), uniform_team(3), p);
  d.set_reach({-1.0});
  for (int i = 0; i < 3 * p.execution_timeout; ++i) {
    d.step({heartbeat(MessageType::execution, 0, 0, 0)});
  }
  EXPECT_EQ(d.state().tasks[0].status, TaskStatus::under_execution);
  EXPECT_EQ(d.state().robots[0].executing, 0);
  EXPECT_TRUE(d.state().robots[0].known);
}

TEST(Precaution, ParallelExecutionMakesEveryExecutorCancelAndTheTaskIsReauctioned) {
  Driver d(1, single_task(TaskKind::find, 1), uniform_team(3), paper_params());
  d.step({offer(0, 0, {1})});
  ASSERT_EQ(d.state().role, Role::leader);
  const StepOutput out = d.step({heartbeat(MessageType::execution, 2, 0, 2)});
  EXPECT_EQ(of_type(out.outbox, MessageType::coalition_cancel).size(), 1u);
  EXPECT_EQ(of_type(out.outbox, MessageType::auction).size(), 1u);  // re-auctioned at once
  EXPECT_EQ(d.state().role, Role::auctioneer);

  // A member of a coalition that runs in parallel leaves it.
  Driver member(2, single_task(TaskKind::push, 2), uniform_team(4), paper_params());
  member.step({offer(0, 0, {1, 2})});
  ASSERT_EQ(member.state().role, Role::member);
  const StepOutput left = member.step({heartbeat(MessageType::sync, 3, 0, 3)});
  EXPECT_EQ(of_type(left.outbox, MessageType::leave).size(), 1u);
  EXPECT_NE(member.state().role, Role::member);
}

TEST(Precaution, RobustVariantKeepsTheCoalitionOfTheSmallerLeaderOnParallelExecution) {
  AgentParams p = fixed_robust();
  Driver smaller(1, single_task(TaskKind::find, 1), uniform_team(3), p);
  smaller.step({offer(0, 0, {1})});
  smaller.step({heartbeat(MessageType::execution, 2, 0, 2)});
  EXPECT_EQ(smaller.state().role, Role::leader);

  Driver larger(2, single_task(TaskKind::find, 1), uniform_team(3), p);
  larger.step({offer(0, 0, {2})});
  const StepOutput out = larger.step({heartbeat(MessageType::execution, 1, 0, 1)});
  EXPECT_EQ(of_type(out.outbox, MessageType::coalition_cancel).size(), 1u);
  EXPECT_EQ(larger.state().role, Role::idle);
  EXPECT_EQ(larger.state().tasks[0].status, TaskStatus::under_execution);
  EXPECT_EQ(larger.state().tasks[0].holder, 1);
}

// --- Synchronisation and failure detection ---

TEST(Synchronisation, MembersLeaveWhenTheLeadersSyncsStopForTheCountdown) {
  const AgentParams p = paper_params();
  Driver d(1, single_task(TaskKind::push, 2), uniform_team(3), p);
  const StepOutput joined = d.step({offer(2, 0, {0, 1})});
  ASSERT_EQ(d.state().role, Role::member);
  EXPECT_EQ(of_type(joined.outbox, MessageType::accept).size(), 1u);
  EXPECT_EQ(joined.command.role, ExecutionRole::member);
  for (int i = 0; i < 3; ++i) {
    const StepOutput synced = d.step({heartbeat(MessageType::sync, 0, 0, 0)});
    EXPECT_TRUE(synced.command.push_enabled);
    EXPECT_EQ(of_type(synced.outbox, MessageType::execution).size(), 1u);  // updated cost
  }
  for (int i = 0; i < p.coalition_countdown; ++i) {
    const StepOutput silent = d.step();
    EXPECT_TRUE(of_type(silent.outbox, MessageType::leave).empty());
    EXPECT_EQ(d.state().role, Role::member);
  }
  const StepOutput left = d.step();
  const auto leaves = of_type(left.outbox, MessageType::leave);
  ASSERT_EQ(leaves.size(), 1u);
  EXPECT_EQ(leaves[0].receiver, 0);
  EXPECT_EQ(left.command.task, kNone);
}

TEST(Synchronisation, MemberQueriesALeaderSilentForLongerThanTheThreshold) {
  const AgentParams p = paper_params();
  Driver d(1, single_task(TaskKind::push, 2), uniform_team(3), p);
  d.step({offer(2, 0, {0, 1})});
  d.step({heartbeat(MessageType::sync, 0, 0, 0)});
  for (int i = 0; i < p.leader_query_after; ++i) {
    EXPECT_TRUE(of_type(d.step().outbox, MessageType::leader_query).empty());
  }
  const auto queries = of_type(d.step().outbox, MessageType::leader_query);
  ASSERT_EQ(queries.size(), 1u);
  EXPECT_EQ(queries[0].receiver, 0);

  Driver leader = leader_of(2, {1}, p);
  const auto replies = of_type(leader.step({msg(MessageType::leader_query, 1, 0, 0)}).outbox,
                               MessageType::leader_reply);
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0].receiver, 1);
}

TEST(Synchronisation, LeaderSyncsWhenEveryMemberHasSentItsUpdateAndBroadcastsMaxCost) {
  Driver d = leader_of(3, {1, 2}, paper_params());
  const StepOutput partial = d.step({heartbeat(MessageType::execution, 1, 0, 0, 7.0)});
  EXPECT_TRUE(of_type(partial.outbox, MessageType::sync).empty());
  ASSERT_EQ(of_type(partial.outbox, MessageType::max_cost).size(), 1u);
  EXPECT_FALSE(partial.command.push_enabled);
  const StepOutput full = d.step({heartbeat(MessageType::execution, 2, 0, 0, 9.0)});
  const auto syncs = of_type(full.outbox, MessageType::sync);
  ASSERT_EQ(syncs.size(), 1u);
  EXPECT_DOUBLE_EQ(syncs[0].cost, 9.0);  // max cost of the coalition
  EXPECT_EQ(syncs[0].members, (std::vector<RobotId>{0, 1, 2}));
  EXPECT_TRUE(full.command.push_enabled);
  EXPECT_EQ(full.command.coalition_size, 3);
}

TEST(Synchronisation, LeaderTerminatesTheCoalitionWhenUpdatesStopForItsCountdown) {
  const AgentParams p = paper_params();
  // While the member's updates arrive the coalition lasts.
  Driver kept = leader_of(2, {1}, p);
  for (int i = 0; i < 3 * p.leader_countdown; ++i) {
    const StepOutput out = kept.step({heartbeat(MessageType::execution, 1, 0, 0)});
    EXPECT_TRUE(of_type(out.outbox, MessageType::coalition_cancel).empty()) << "step " << i;
  }
  EXPECT_EQ(kept.state().role, Role::leader);
  // When they stop, it is cancelled after the countdown, not before.
  Driver d = leader_of(2, {1}, p);
  int steps = 0;
  bool cancelled = false;
  while (!cancelled && steps < 3 * p.leader_countdown) {
    ++steps;
    cancelled = !of_type(d.step().outbox, MessageType::coalition_cancel).empty();
  }
  EXPECT_TRUE(cancelled);
  EXPECT_EQ(steps, p.leader_countdown + 1);
  EXPECT_EQ(d.state().role, Role::idle);
}

// Routine duties (Fig. 3): each role sends its duty message on every step, not once.
TEST(RoutineDuties, ExecutorLeaderAndMemberSendTheirDutyMessageEveryStep) {
  const AgentParams p = paper_params();
  constexpr int kSteps = 12;  // longer than every timeout in play
  Driver executor(1, single_task(TaskKind::find, 1), uniform_team(3), p);
  executor.step({offer(2, 0, {1})});
  ASSERT_EQ(executor.state().role, Role::leader);
  for (int i = 0; i < kSteps; ++i) {
    const auto beats = of_type(executor.step().outbox, MessageType::execution, 0);
    ASSERT_EQ(beats.size(), 1u) << "step " << i;  // heartbeat of a one-robot task
    EXPECT_EQ(beats[0].leader, 1);
  }

  Driver leader = leader_of(2, {1}, p);
  Driver member(1, single_task(TaskKind::push, 2), uniform_team(5), p);
  member.step({offer(4, 0, {0, 1})});
  ASSERT_EQ(member.state().role, Role::member);
  std::vector<Message> to_leader;
  std::vector<Message> to_member;
  for (int i = 0; i < kSteps; ++i) {
    const StepOutput led = leader.step(to_leader);
    const StepOutput joined = member.step(to_member);
    const auto syncs = of_type(led.outbox, MessageType::sync, 0);
    const auto updates = of_type(joined.outbox, MessageType::execution, 0);
    // After the first exchange the leader syncs every step, the member updates every step.
    if (i > 0) {
      ASSERT_EQ(syncs.size(), 1u) << "step " << i;
    }
    ASSERT_EQ(updates.size(), 1u) << "step " << i;
    EXPECT_EQ(updates[0].leader, 0);
    if (i > 1) {
      EXPECT_TRUE(joined.command.push_enabled) << "step " << i;
    }
    to_leader = updates;
    to_member = syncs;
  }
  EXPECT_EQ(leader.state().role, Role::leader);
  EXPECT_EQ(member.state().role, Role::member);
}

// --- Coalition maintenance (III.F) ---

TEST(CoalitionMaintenance, ReleasedCheaperRobotSendsAJoinRequestToACoalitionWithHigherMaxCost) {
  Driver d(3, single_task(TaskKind::push, 2), uniform_team(4), paper_params());
  d.set_reach({2.0});  // cost 2 + 1 + 5 = 8
  Message news = heartbeat(MessageType::max_cost, 0, 0, 0, 50.0);
  const auto joins = of_type(d.step({news}).outbox, MessageType::join_request);
  ASSERT_EQ(joins.size(), 1u);
  EXPECT_EQ(joins[0].receiver, 0);
  EXPECT_DOUBLE_EQ(joins[0].cost, 8.0);
  Message accepted = msg(MessageType::join_accept, 0, 0, 3);
  accepted.leader = 0;
  accepted.members = {0, 1, 3};
  d.step({accepted});
  EXPECT_EQ(d.state().role, Role::member);
  EXPECT_EQ(d.state().leader, 0);

  Driver pricier(3, single_task(TaskKind::push, 2), uniform_team(4), paper_params());
  pricier.set_reach({60.0});
  EXPECT_TRUE(of_type(pricier.step({news}).outbox, MessageType::join_request).empty());
}

TEST(CoalitionMaintenance, LeaderAddsAJoiningRobotAndReleasesTheCostliestMember) {
  Driver d = leader_of(2, {1}, paper_params());
  d.step({heartbeat(MessageType::execution, 1, 0, 0, 50.0)});
  Message join = msg(MessageType::join_request, 3, 0, 0);
  join.cost = 8.0;
  const StepOutput out = d.step({join});
  const auto releases = of_type(out.outbox, MessageType::release);
  ASSERT_EQ(releases.size(), 1u);
  EXPECT_EQ(releases[0].receiver, 1);
  EXPECT_EQ(of_type(out.outbox, MessageType::join_accept).size(), 1u);
  EXPECT_EQ(d.state().coalition, (std::vector<RobotId>{0, 3}));

  // The released member is free to select another task.
  Driver member(1, single_task(TaskKind::push, 2), uniform_team(4), paper_params());
  member.step({offer(2, 0, {0, 1})});
  member.step({msg(MessageType::release, 0, 0, 1)});
  EXPECT_NE(member.state().role, Role::member);
  EXPECT_TRUE(member.state().released);
}

TEST(CoalitionMaintenance, FailedMemberIsReleased) {
  AgentParams p = fixed_robust();
  Driver d = leader_of(3, {1, 2}, p);
  bool released = false;
  for (int i = 0; i <= p.member_timeout + 1 && !released; ++i) {
    const StepOutput out = d.step({heartbeat(MessageType::execution, 1, 0, 0)});  // 2 is silent
    for (const Message& m : of_type(out.outbox, MessageType::release)) {
      EXPECT_EQ(m.receiver, 2);
      released = true;
    }
  }
  EXPECT_TRUE(released);
  EXPECT_EQ(d.state().coalition, (std::vector<RobotId>{0, 1}));
  EXPECT_EQ(d.state().role, Role::leader);
}

TEST(CoalitionMaintenance, CoalitionWithTooFewMembersForTooLongIsCancelled) {
  AgentParams p = fixed_robust();
  Driver d = leader_of(2, {}, p);
  int steps = 0;
  bool cancelled = false;
  while (!cancelled && steps < 3 * p.understaffed_timeout) {
    ++steps;
    cancelled = !of_type(d.step().outbox, MessageType::coalition_cancel).empty();
  }
  EXPECT_TRUE(cancelled);
  EXPECT_EQ(steps, p.understaffed_timeout + 1);
  EXPECT_EQ(d.state().role, Role::idle);
}

TEST(CoalitionMaintenance, RobustUnderstaffedCoalitionAdvertisesOpenSlots) {
  AgentParams p = fixed_robust();
  Driver d = leader_of(2, {}, p);
  const auto news = of_type(d.step().outbox, MessageType::max_cost);
  ASSERT_EQ(news.size(), 1u);
  EXPECT_GT(news[0].cost, 1e8);
}

}  // namespace
}  // namespace cobuild::coord
