// What a coalition's bodies share travels by radio, driven message by message. The formation: the
// leader's body sets it, its synchronisation carries it, a member's body gets only what its agent
// heard (kept through lost syncs, never rolled back by a late one), a handover passes it on, and
// a member's re-grip request reaches the leader's body only through its execution message. Each
// body's status (in place, pressing): counted from the partners' latest messages, while fresh.
#include <gtest/gtest.h>

#include "cobuild/coord/testing/harness.hpp"

namespace cobuild::coord {
namespace {

using testing::Driver;
using testing::fixed_robust;
using testing::msg;
using testing::of_type;
using testing::offer;
using testing::single_task;
using testing::uniform_team;

Formation formation(std::uint32_t revision, int face, std::vector<int> lanes = {},
                    std::uint32_t regrip = 0) {
  Formation f;
  f.revision = revision;
  f.face = face;
  f.lanes = std::move(lanes);
  f.regrip = regrip;
  return f;
}

Message sync_from(RobotId leader, Formation f, std::vector<RobotId> members = {0, 1}) {
  Message m = msg(MessageType::sync, leader, 0);
  m.leader = leader;
  m.members = std::move(members);
  m.formation = std::move(f);
  return m;
}

Message member_update(RobotId sender, RobotId leader, bool regrip = false) {
  Message m = msg(MessageType::execution, sender, 0);
  m.leader = leader;
  m.cost = 2.0;
  m.regrip = regrip;
  return m;
}

BodyReport pushing_body(Formation f = {}, bool regrip_wanted = false) {
  BodyReport body;
  body.task = 0;
  body.task_state = BodyTaskState::ready;
  body.formation = std::move(f);
  body.regrip_wanted = regrip_wanted;
  return body;
}

// Robot 0 leads the two-robot push task 0 with member 1.
Driver leader() {
  Driver d(0, single_task(TaskKind::push, 2), uniform_team(5), fixed_robust());
  d.step({offer(4, 0, {0, 1})});
  EXPECT_EQ(d.state().role, Role::leader);
  return d;
}

// Robot 1 is robot 0's member on task 0.
Driver member() {
  Driver d(1, single_task(TaskKind::push, 2), uniform_team(5), fixed_robust());
  d.step({offer(4, 0, {0, 1})});
  EXPECT_EQ(d.state().role, Role::member);
  return d;
}

TEST(Formation, LeadersSynchronisationCarriesTheFormationItsBodyReports) {
  Driver d = leader();
  d.set_body(pushing_body(formation(1, 2, {1, 0})));
  const StepOutput out = d.step({member_update(1, 0)});
  const auto syncs = of_type(out.outbox, MessageType::sync);
  ASSERT_EQ(syncs.size(), 1u);
  EXPECT_EQ(syncs[0].formation, formation(1, 2, {1, 0}));
  EXPECT_EQ(out.command.formation, formation(1, 2, {1, 0}));  // its own body's
}

TEST(Formation, MemberBodyGetsOnlyTheFormationOfTheSynchronisationsItsAgentHeard) {
  Driver d = member();
  EXPECT_EQ(d.step().command.formation.revision, 0u);  // nothing heard yet
  EXPECT_EQ(d.step({sync_from(0, formation(1, 2))}).command.formation, formation(1, 2));
  EXPECT_EQ(d.step().command.formation, formation(1, 2));  // the next sync was lost: kept
  EXPECT_EQ(d.step({sync_from(0, formation(2, 3, {1, 0}))}).command.formation,
            formation(2, 3, {1, 0}));
  // A late copy of an older sync does not roll it back.
  EXPECT_EQ(d.step({sync_from(0, formation(1, 2))}).command.formation, formation(2, 3, {1, 0}));
}

Formation moving_block(std::uint32_t revision, int block) {
  Formation f;
  f.revision = revision;
  f.block = block;
  return f;
}

// The radio carries a coalition's syncs to every robot in range: one outside the coalition learns
// which block it moves (its body keeps off that block), as long as it goes on hearing of it
// within the sync hold (2 steps with fixed timeouts), and not once the task is completed.
TEST(Formation, RobotsOutsideTheCoalitionHearWhichBlockItMovesWhileItIsHeardOf) {
  Driver d(3, single_task(TaskKind::push, 2), uniform_team(5), fixed_robust());
  EXPECT_TRUE(d.step().command.claims.empty());
  const Command heard = d.step({sync_from(0, moving_block(1, 4))}).command;
  ASSERT_EQ(heard.claims.size(), 1u);
  EXPECT_EQ(heard.claims[0].task, 0);
  EXPECT_EQ(heard.claims[0].block, 4);
  EXPECT_EQ(heard.claims[0].age, 1);             // sent the step before
  EXPECT_TRUE(d.step().command.claims.empty());  // not heard of again: dropped
  // A late copy of an older message does not roll the block back.
  d.step({sync_from(0, moving_block(3, 5))});
  Message late = sync_from(0, moving_block(2, 4));
  late.step = 1;  // sent before the one heard last step
  const Command kept = d.step({late, sync_from(0, moving_block(3, 5))}).command;
  ASSERT_EQ(kept.claims.size(), 1u);
  EXPECT_EQ(kept.claims[0].block, 5);
  Message done = msg(MessageType::completed, 0, 0);
  done.status = TaskStatus::completed;
  EXPECT_TRUE(d.step({done, sync_from(0, moving_block(3, 5))}).command.claims.empty());
}

// A task for one robot has no syncs: its execution heartbeat carries the block its body moves.
TEST(Formation, LoneRobotsHeartbeatTellsOthersWhichBlockItMoves) {
  Driver d(0, single_task(TaskKind::push, 1), uniform_team(5), fixed_robust());
  d.step({offer(4, 0, {0})});
  ASSERT_EQ(d.state().role, Role::leader);
  d.set_body(pushing_body(moving_block(1, 2)));
  const auto beats = of_type(d.step().outbox, MessageType::execution);
  ASSERT_EQ(beats.size(), 1u);
  EXPECT_EQ(beats[0].formation.block, 2);
}

TEST(Formation, MemberIgnoresTheFormationOfARobotThatIsNotItsLeader) {
  Driver d = member();
  d.step({sync_from(0, formation(1, 2))});
  Message stray = msg(MessageType::execution, 3, 0);  // another member of the coalition
  stray.leader = 0;
  stray.formation = formation(5, 0);
  EXPECT_EQ(d.step({stray}).command.formation, formation(1, 2));
}

TEST(Formation, MemberReGripRequestReachesTheLeadersBodyThroughItsExecutionMessage) {
  Driver m = member();
  m.set_body(pushing_body({}, true));
  const auto updates =
      of_type(m.step({sync_from(0, formation(1, 2))}).outbox, MessageType::execution);
  ASSERT_EQ(updates.size(), 1u);
  EXPECT_TRUE(updates[0].regrip);

  Driver l = leader();
  l.set_body(pushing_body(formation(1, 2)));
  EXPECT_FALSE(l.step({member_update(1, 0)}).command.regrip_requested);
  EXPECT_TRUE(l.step({member_update(1, 0, true)}).command.regrip_requested);
  EXPECT_FALSE(l.step({member_update(1, 0)}).command.regrip_requested);  // asked once, told once
  EXPECT_FALSE(l.step({}).command.regrip_requested);  // the member's message was lost: nothing
}

TEST(Formation, SuccessorOfAHandoverGoesOnFromTheFormationTheHandoverCarried) {
  Driver d = member();
  d.step({sync_from(0, formation(3, 1))});
  Message handover = msg(MessageType::release, 0, 0);
  handover.leader = 1;
  handover.members = {1, 3};
  handover.formation = formation(4, 2, {0, 1});
  const StepOutput out = d.step({handover});
  EXPECT_EQ(d.state().role, Role::leader);
  EXPECT_EQ(out.command.formation, formation(4, 2, {0, 1}));
}

TEST(Formation, IsForgottenWhenTheRoleEnds) {
  Driver d = member();
  d.step({sync_from(0, formation(3, 1))});
  const StepOutput out = d.step({msg(MessageType::coalition_cancel, 0, 0)});
  EXPECT_EQ(out.command.task, kNone);
  EXPECT_EQ(out.command.formation.revision, 0u);
  EXPECT_EQ(d.state().formation.revision, 0u);
}

TEST(PartnerStatus, ExecutionMessageSaysWhetherTheBodyIsInPlaceAndPressing) {
  Driver d = member();
  BodyReport body = pushing_body();
  body.status.in_place = true;
  body.status.pressing = true;
  body.status.phase = 3;
  body.pose = Pose2{2.0, 3.0, 0.5};
  d.set_body(body);
  const auto updates = of_type(d.step({sync_from(0, {})}).outbox, MessageType::execution);
  ASSERT_EQ(updates.size(), 1u);
  EXPECT_EQ(updates[0].body, body.status);
  EXPECT_DOUBLE_EQ(updates[0].pose.x, 2.0);
  EXPECT_DOUBLE_EQ(updates[0].pose.y, 3.0);
}

TEST(PartnerStatus, PartnersAreCountedFromTheirLatestMessagesWhileFresh) {
  // Robot 1 in robot 0's coalition of three (0, 1, 2) on a three-robot push.
  Driver d(1, single_task(TaskKind::push, 3), uniform_team(5), fixed_robust());
  d.step({offer(4, 0, {0, 1, 2})});
  ASSERT_EQ(d.state().role, Role::member);
  Message sync = sync_from(0, {}, {0, 1, 2});
  sync.body.in_place = true;
  Message partner = member_update(2, 0);
  partner.body.in_place = true;
  partner.body.pressing = true;
  const Command both = d.step({sync, partner}).command;
  EXPECT_EQ(both.partners_in_place, 2);
  EXPECT_EQ(both.partners_pressing, 1);
  partner.body.in_place = false;
  partner.body.pressing = false;
  EXPECT_EQ(d.step({partner}).command.partners_in_place, 1);  // the leader's news still fresh
  // Silence: news older than the sync hold (2 steps) no longer counts.
  d.step();
  EXPECT_EQ(d.step().command.partners_in_place, 0);
}

TEST(PartnerStatus, CommandListsEachPartnersPoseRankAndAgeFromItsLatestMessage) {
  Driver d(1, single_task(TaskKind::push, 3), uniform_team(5), fixed_robust());
  d.step({offer(4, 0, {0, 1, 2})});
  ASSERT_EQ(d.state().role, Role::member);
  Message sync = sync_from(0, {}, {0, 1, 2});
  sync.pose = Pose2{1.0, 2.0, 0.0};
  Message partner = member_update(2, 0);
  partner.pose = Pose2{4.0, 5.0, 1.0};
  partner.body.shoving = true;
  partner.body.phase = 7;
  const Command heard = d.step({sync, partner}).command;
  ASSERT_EQ(heard.partners.size(), 2u);
  EXPECT_EQ(heard.partners[0].robot, 0);
  EXPECT_EQ(heard.partners[0].rank, 0);
  EXPECT_DOUBLE_EQ(heard.partners[0].pose.y, 2.0);
  EXPECT_EQ(heard.partners[1].robot, 2);
  EXPECT_EQ(heard.partners[1].rank, 2);  // robot 1 is rank 1
  EXPECT_DOUBLE_EQ(heard.partners[1].pose.x, 4.0);
  EXPECT_TRUE(heard.partners[1].status.shoving);
  EXPECT_EQ(heard.partners[1].status.phase, 7);
  EXPECT_EQ(heard.partners[1].age, 0);
  // Moves it has not told are not known: the next command still has the pose last heard.
  const Command later = d.step({sync_from(0, {}, {0, 1, 2})}).command;
  ASSERT_EQ(later.partners.size(), 2u);
  EXPECT_DOUBLE_EQ(later.partners[1].pose.x, 4.0);
  EXPECT_EQ(later.partners[1].age, 1);
}

// The body tells a crashed robot from a live one standing still by its agent's silence: the
// command says how many steps ago each robot was last heard, by any message, -1 never.
TEST(Formation, CommandSaysHowLongAgoEachRobotWasHeard) {
  Driver d = member();
  const Command first = d.step({member_update(2, 0)}).command;
  ASSERT_EQ(first.heard_ago.size(), 5u);
  EXPECT_EQ(first.heard_ago[2], 0);
  EXPECT_EQ(first.heard_ago[3], -1);  // never heard
  EXPECT_EQ(first.heard_ago[1], -1);  // itself
  d.step();
  const Command later = d.step({sync_from(0, {})}).command;
  EXPECT_EQ(later.heard_ago[2], 2);  // silent since
  EXPECT_EQ(later.heard_ago[0], 0);
  EXPECT_EQ(later.heard_ago[3], -1);
}

// A robot that falls silent while it executes (its last message a heartbeat) is named once its
// silence is as long as a leader gives a member up, with the pose of its last heartbeat; one whose
// last message was no heartbeat is not (an idle robot need not talk).
TEST(Formation, CommandNamesRobotsThatFellSilentWhileExecuting) {
  Driver d = member();
  Message beat = member_update(2, 0);
  beat.pose = Pose2{3.0, 4.0, 0.5};
  d.step({beat, msg(MessageType::query, 3, 0)});
  int steps = 1;
  Command c = d.step().command;
  while (c.silent.empty() && steps < 30) {
    c = d.step({sync_from(0, {}, {0, 1, 2})}).command;
    ++steps;
  }
  ASSERT_EQ(c.silent.size(), 1u);
  EXPECT_EQ(c.silent[0].robot, 2);
  EXPECT_GE(c.silent[0].steps, 6);  // fixed_robust's member timeout
  EXPECT_DOUBLE_EQ(c.silent[0].pose.x, 3.0);
  EXPECT_DOUBLE_EQ(c.silent[0].pose.y, 4.0);
  // Heard again: no longer named.
  EXPECT_TRUE(d.step({member_update(2, 0)}).command.silent.empty());
}

}  // namespace
}  // namespace cobuild::coord
