// The framework's rules one message at a time: auctions (III.E), world knowledge and precautions
// (III.C), synchronisation and failure detection, coalition maintenance (III.F), action selection
// (III.D, Fig. 4) and role exclusivity (III.B).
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

Message bid_for(const Driver& d, RobotId sender, double cost) {
  Message m = msg(MessageType::bid, sender, 0, d.model().self.id);
  m.auction_id = const_cast<Driver&>(d).state().auction.auction_id;
  m.cost = cost;
  return m;
}

Message heartbeat(MessageType type, RobotId sender, TaskId task, RobotId leader,
                  double cost = 1.0) {
  Message m = msg(type, sender, task);
  m.leader = leader;
  m.cost = cost;
  if (type == MessageType::sync || type == MessageType::max_cost) m.members = {leader};
  return m;
}

// A robot that has become leader of task 0 (required robots `required`) with members `others`.
Driver leader_of(int required, std::vector<RobotId> others, AgentParams params, int team = 5) {
  Driver d(0, single_task(TaskKind::push, required), uniform_team(team), params);
  std::vector<RobotId> coalition{0};
  coalition.insert(coalition.end(), others.begin(), others.end());
  d.step({offer(team - 1, 0, coalition)});
  EXPECT_EQ(d.state().role, Role::leader);
  return d;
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

Mission chain() {
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::find, 1));
  m.tasks.push_back(make_task(1, TaskKind::push, 1, {0}));
  m.tasks.push_back(make_task(2, TaskKind::push, 2, {1}));
  return m;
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
