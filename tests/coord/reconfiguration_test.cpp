// Coalition maintenance and locking as the paper writes them (III.D, III.F, Figs. 3-5), driven
// message by message: the advertised max cost is what the surplus release replaces, a costliest
// leader hands its coalition over, coalitions of one can be joined, released executors switch to
// better tasks, and members stop pushing once their leader's synchronisation lapses.
#include <gtest/gtest.h>

#include <tuple>

#include "cobuild/coord/testing/harness.hpp"

namespace cobuild::coord {
namespace {

using testing::Driver;
using testing::fixed_robust;
using testing::msg;
using testing::of_type;
using testing::offer;
using testing::paper_params;
using testing::single_task;
using testing::uniform_team;

Message update(RobotId sender, RobotId leader, double cost) {
  Message m = msg(MessageType::execution, sender, 0);
  m.leader = leader;
  m.cost = cost;
  return m;
}

Message join_request(RobotId sender, RobotId leader, double cost) {
  Message m = msg(MessageType::join_request, sender, 0, leader);
  m.leader = leader;
  m.cost = cost;
  return m;
}

// Robot 0 leads task 0 (two robots) with member 1; its own cost is 1 + 1 = 2 per metre of reach 1.
Driver leader_with_member(double leader_reach, AgentParams params) {
  Driver d(0, single_task(TaskKind::push, 2), uniform_team(5), params);
  d.set_reach({leader_reach});
  d.step({offer(4, 0, {0, 1})});
  EXPECT_EQ(d.state().role, Role::leader);
  return d;
}

TEST(CoalitionMaintenance, AdvertisedMaxCostCountsTheLeaderWhoseCostTheSurplusReleaseReplaces) {
  Driver d = leader_with_member(40.0, paper_params());  // leader cost 41
  const StepOutput out = d.step({update(1, 0, 10.0)});
  const auto news = of_type(out.outbox, MessageType::sync);
  ASSERT_EQ(news.size(), 1u);
  EXPECT_DOUBLE_EQ(news[0].cost, 41.0);  // the leader is the costliest robot of its coalition
}

// Fig. 5 with the leader as the costliest: a joiner cheaper than the leader but dearer than the
// member is accepted and stays; the leader releases itself and hands the coalition to its
// cheapest member. (The old defect: join_accept and release to the joiner in the same step.)
TEST(CoalitionMaintenance,
     CostliestLeaderHandsTheCoalitionToItsCheapestMemberWhenACheaperRobotJoins) {
  Driver d = leader_with_member(40.0, paper_params());
  d.step({update(1, 0, 10.0)});
  const StepOutput out = d.step({update(1, 0, 10.0), join_request(3, 0, 20.0)});
  ASSERT_EQ(of_type(out.outbox, MessageType::join_accept).size(), 1u);
  const auto releases = of_type(out.outbox, MessageType::release);
  ASSERT_EQ(releases.size(), 1u);
  EXPECT_EQ(releases[0].receiver, kBroadcast);  // a handover, not the joiner's release
  EXPECT_EQ(releases[0].leader, 1);             // the cheapest member leads
  EXPECT_EQ(releases[0].members, (std::vector<RobotId>{1, 3}));
  EXPECT_EQ(d.state().role, Role::idle);
  EXPECT_TRUE(d.state().released);
  EXPECT_EQ(d.state().tasks[0].status, TaskStatus::under_execution);
  EXPECT_EQ(d.state().tasks[0].holder, 1);
}

TEST(CoalitionMaintenance, MemberNamedInAHandoverLeadsTheCoalitionAndTheOthersFollowIt) {
  Message handover = msg(MessageType::release, 0, 0);
  handover.leader = 1;
  handover.members = {1, 3};

  Driver successor(1, single_task(TaskKind::push, 2), uniform_team(5), paper_params());
  successor.step({offer(4, 0, {0, 1})});
  ASSERT_EQ(successor.state().role, Role::member);
  successor.step({handover});
  EXPECT_EQ(successor.state().role, Role::leader);
  EXPECT_EQ(successor.state().coalition, (std::vector<RobotId>{1, 3}));
  // A member that missed the handover still names the old leader: an update, not a rival.
  successor.step({update(3, 0, 5.0)});
  EXPECT_EQ(successor.state().role, Role::leader);

  Driver follower(3, single_task(TaskKind::push, 2), uniform_team(5), paper_params());
  follower.step({offer(4, 0, {0, 3})});
  ASSERT_EQ(follower.state().role, Role::member);
  follower.step({handover});
  EXPECT_EQ(follower.state().role, Role::member);
  EXPECT_EQ(follower.state().leader, 1);

  Driver bystander(2, single_task(TaskKind::push, 2), uniform_team(5), paper_params());
  bystander.set_reach({-1.0});
  bystander.step({update(0, 0, 9.0)});
  bystander.step({handover});
  EXPECT_EQ(bystander.state().tasks[0].holder, 1);
}

TEST(CoalitionMaintenance, MemberThatMissedTheHandoverFollowsTheNewLeadersSync) {
  Driver follower(3, single_task(TaskKind::push, 3), uniform_team(5), paper_params());
  follower.step({offer(4, 0, {0, 1, 3})});
  ASSERT_EQ(follower.state().leader, 0);
  Message sync = msg(MessageType::sync, 1, 0);
  sync.leader = 1;
  sync.members = {1, 2, 3};  // robot 2 replaced the old leader 0
  follower.step({sync});
  EXPECT_EQ(follower.state().role, Role::member);
  EXPECT_EQ(follower.state().leader, 1);
  EXPECT_TRUE(follower.last().command.push_enabled);
}

TEST(CoalitionMaintenance, RobustStableLeaderAdvertisesItsMembersMaxCostAndReleasesTheCostliest) {
  Driver d = leader_with_member(40.0, fixed_robust());
  const auto news = of_type(d.step({update(1, 0, 10.0)}).outbox, MessageType::sync);
  ASSERT_EQ(news.size(), 1u);
  EXPECT_DOUBLE_EQ(news[0].cost, 10.0);
  const StepOutput out = d.step({update(1, 0, 10.0), join_request(3, 0, 8.0)});
  const auto releases = of_type(out.outbox, MessageType::release);
  ASSERT_EQ(releases.size(), 1u);
  EXPECT_EQ(releases[0].receiver, 1);
  EXPECT_EQ(d.state().role, Role::leader);
}

// A coalition of one (a single-robot task) is joined like any other: the executor's heartbeat
// carries its cost, a cheaper released robot asks to join, and the executor hands the task over.
TEST(CoalitionMaintenance, CheaperRobotJoinsAndTakesOverASingleRobotTask) {
  Driver idle(1, single_task(TaskKind::find, 1), uniform_team(3), paper_params());
  idle.set_reach({2.0});  // cost 2 + 1 + 5 = 8
  const auto joins = of_type(idle.step({update(0, 0, 30.0)}).outbox, MessageType::join_request);
  ASSERT_EQ(joins.size(), 1u);
  EXPECT_EQ(joins[0].receiver, 0);

  Driver executor(0, single_task(TaskKind::find, 1), uniform_team(3), paper_params());
  executor.set_reach({29.0});  // cost 30
  executor.step({offer(2, 0, {0})});
  ASSERT_EQ(executor.state().role, Role::leader);
  const StepOutput out = executor.step({join_request(1, 0, 8.0)});
  const auto handovers = of_type(out.outbox, MessageType::release);
  ASSERT_EQ(handovers.size(), 1u);
  EXPECT_EQ(handovers[0].leader, 1);
  EXPECT_EQ(executor.state().role, Role::idle);
}

// Locking (III.F) and Fig. 4's branch "in a coalition: cancel executing the task, send leave":
// the released executor of a single-robot task leaves it for a cheaper confirmed task; a member
// locked in a multi-robot coalition does not.
TEST(Locking, ReleasedExecutorCancelsItsTaskForACheaperConfirmedTask) {
  Mission m;
  m.tasks.push_back(testing::make_task(0, TaskKind::find, 1));
  m.tasks.push_back(testing::make_task(1, TaskKind::push, 2));
  Driver d(0, m, uniform_team(4), paper_params());
  d.set_reach({30.0, 1.0});
  d.step({offer(3, 0, {0})});
  ASSERT_EQ(d.state().role, Role::leader);
  EXPECT_TRUE(d.state().released);  // a coalition of one locks nobody in
  const StepOutput out = d.step({offer(3, 1, {2, 0})});
  EXPECT_EQ(of_type(out.outbox, MessageType::coalition_cancel, 0).size(), 1u);
  EXPECT_EQ(d.state().role, Role::member);
  EXPECT_EQ(d.state().role_task, 1);
  EXPECT_FALSE(d.state().released);  // locked in the two-robot coalition now
  EXPECT_EQ(d.state().tasks[0].status, TaskStatus::free);

  // A dearer confirmed task does not pull a released executor off its task.
  Driver stays(0, m, uniform_team(4), paper_params());
  stays.set_reach({1.0, 30.0});
  stays.step({offer(3, 0, {0})});
  stays.step({offer(3, 1, {2, 0})});
  EXPECT_EQ(stays.state().role, Role::leader);
  EXPECT_EQ(stays.state().role_task, 0);
}

TEST(Precaution, AnAuctionMessageClearsItsSendersExecutingMark) {
  Mission m;
  m.tasks.push_back(testing::make_task(0, TaskKind::find, 1));
  m.tasks.push_back(testing::make_task(1, TaskKind::find, 1));
  Driver d(1, m, uniform_team(3), paper_params());
  d.set_reach({-1.0, -1.0});
  d.step({update(2, 2, 4.0)});
  ASSERT_EQ(d.state().robots[2].executing, 0);
  Message auction = msg(MessageType::auction, 2, 1);
  auction.deadline_step = 5;
  d.step({auction});
  EXPECT_EQ(d.state().robots[2].executing, kNone);  // an auctioneer executes nothing
}

TEST(Synchronisation, MemberStopsPushingWhenItsLeadersSyncLapses) {
  for (const AgentParams& p : {paper_params(), fixed_robust()}) {
    Driver d(1, single_task(TaskKind::push, 2), uniform_team(3), p);
    d.step({offer(2, 0, {0, 1})});
    Message sync = msg(MessageType::sync, 0, 0);
    sync.leader = 0;
    sync.members = {0, 1};
    EXPECT_TRUE(d.step({sync}).command.push_enabled);
    for (int held = 1; held < p.sync_hold; ++held)
      EXPECT_TRUE(d.step().command.push_enabled) << "step " << held << " after the sync";
    EXPECT_FALSE(d.step().command.push_enabled);  // the sync lapsed; still a member
    EXPECT_EQ(d.state().role, Role::member);
  }
}

std::vector<std::tuple<MessageType, RobotId, RobotId, TaskId, double>> digest(
    const std::vector<Message>& sent) {
  std::vector<std::tuple<MessageType, RobotId, RobotId, TaskId, double>> out;
  for (const Message& m : sent)
    out.emplace_back(m.type, m.sender, m.receiver, m.task, m.cost);
  return out;
}

// Every robust addition is behind a switch: with all of them off, the robust variant sends the
// very messages the paper variant sends, step by step, at any loss.
TEST(Variants, RobustWithEverySwitchOffIsThePapersProtocol) {
  Mission m;
  m.tasks.push_back(testing::make_task(0, TaskKind::find, 1));
  m.tasks.push_back(testing::make_task(1, TaskKind::find, 1));
  m.tasks.push_back(testing::make_task(2, TaskKind::push, 2, {0}));
  m.tasks.push_back(testing::make_task(3, TaskKind::push, 3, {1}, {2}));
  AgentParams off;
  off.robust = RobustOptions::paper_equivalent();
  const std::vector<double> robots{0.0, 2.0, 4.0, 6.0, 8.0, 9.0};
  const std::vector<double> tasks{1.0, 7.0, 3.0, 5.0};
  int messages = 0;
  for (const double loss : {0.0, 0.3, 0.6}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      testing::Team paper(m, uniform_team(6), robots, tasks, paper_params(), loss, seed);
      testing::Team robust(m, uniform_team(6), robots, tasks, off, loss, seed);
      for (int step = 0; step < 80; ++step) {
        paper.run_step();
        robust.run_step();
        ASSERT_EQ(digest(paper.last_sent), digest(robust.last_sent))
            << "loss " << loss << " seed " << seed << " step " << step;
        messages += static_cast<int>(paper.last_sent.size());
      }
    }
  }
  EXPECT_GT(messages, 1000);
}

// --- What a robot may learn besides the paper's messages (robust) ---

Mission push_after_push() {
  Mission m;
  m.tasks.push_back(testing::make_task(0, TaskKind::push, 1));
  m.tasks.push_back(testing::make_task(1, TaskKind::push, 2, {}, {0}));
  return m;
}

TEST(WorldKnowledge, RobustRobotThatSeesABlockInItsSlotTakesItsPushAsCompleted) {
  for (const AgentParams& p : {paper_params(), fixed_robust()}) {
    Driver d(1, push_after_push(), uniform_team(3), p);
    d.set_reach({-1.0, -1.0});
    BodyReport body = testing::idle_body({-1.0, -1.0});
    body.observed_done = {0};
    d.set_body(body);
    d.step();
    const bool robust = p.variant == ProtocolVariant::robust;
    EXPECT_EQ(d.state().tasks[0].status == TaskStatus::completed, robust);  // paper: no eyes
  }
}

TEST(WorldKnowledge, RobustCoalitionMessagesRelayTheCompletedSoftDependenciesOfTheirTask) {
  for (const AgentParams& p : {paper_params(), fixed_robust()}) {
    // The leader knows task 0 completed and says so in its coalition's messages.
    Driver leader(0, push_after_push(), uniform_team(3), p);
    leader.step({msg(MessageType::completed, 2, 0)});
    leader.step({offer(2, 1, {0, 1})});
    ASSERT_EQ(leader.state().role, Role::leader);
    Message member_update = update(1, 0, 3.0);
    member_update.task = 1;
    const StepOutput out = leader.step({member_update});
    std::vector<Message> news = of_type(out.outbox, MessageType::sync, 1);
    ASSERT_EQ(news.size(), 1u);
    const bool robust = p.variant == ProtocolVariant::robust;
    EXPECT_EQ(news[0].completed_deps, robust ? std::vector<TaskId>{0} : std::vector<TaskId>{});

    // A member that missed the completion learns it from its leader's sync.
    Driver member(1, push_after_push(), uniform_team(3), p);
    member.step({offer(2, 1, {0, 1})});
    news[0].completed_deps = {0};
    member.step({news[0]});
    EXPECT_EQ(member.state().tasks[0].status == TaskStatus::completed, robust);
    EXPECT_EQ(member.last().command.soft_deps_completed, robust);
  }
}

TEST(Queries, PaperQueriesEveryFreeTaskRobustItsOwnAndTheSoftDependenciesOfItsTask) {
  Mission m = push_after_push();
  m.tasks[0].required_caps = testing::caps({Capability::blob_finder, Capability::prod_b});
  for (const AgentParams& p : {paper_params(), fixed_robust()}) {
    Driver d(1, m, uniform_team(3), p);
    const auto idle_queries = of_type(d.step().outbox, MessageType::query, 0);
    const bool robust = p.variant == ProtocolVariant::robust;
    EXPECT_EQ(idle_queries.size(), robust ? 0u : 1u);  // robust: not a task it can do
    d.step({offer(2, 1, {2, 1})});
    ASSERT_EQ(d.state().role, Role::member);
    bool asked = false;
    for (int i = 0; i < p.query_period && !asked; ++i)
      asked = !of_type(d.step().outbox, MessageType::query, 0).empty();
    EXPECT_TRUE(asked);  // its own task waits for task 0: it asks about it
  }
}

}  // namespace
}  // namespace cobuild::coord
