// What a coalition's bodies share goes by radio on the box2d backend (coord's Formation and the
// partners' status): the leader's body decides the block, its route and the face and reports
// them, a member pushes along the route and on the face its leader's formation names, a member
// re-grips when the formation's re-grip count rises, not before, and a pusher does not start before
// it has heard its partners are in place, nor push alone while fresh news says a partner is on its
// way.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "box2d/behaviours.hpp"
#include "box2d_test_world.hpp"

namespace cobuild::physics {
namespace {

using testing::add_block;
using testing::add_robot;
using testing::open_world;
using testing::push_command;

constexpr Vec2 kBlock{10.0, 6.0};  // a B, its slot 7.5 m to the left: pushed on its +x face
constexpr int kPlusX = 0;          // face indices (block frame): +x, -x, +y, -y
constexpr int kPlusY = 2;
constexpr Vec2 kSlot{2.5, 6.0};

// Two robots `start_gap` m behind the B's +x face, facing it; robot 0 leads, robot 1 is member.
struct Pair {
  WorldModel world;
  coord::Mission mission;
  std::unique_ptr<WorldBackend> backend;
  std::vector<coord::Command> commands;
};

Pair pair(double start_gap, bool synchronised) {
  Pair p;
  p.world = open_world();
  add_block(p.world, kBlockB, kBlock, kSlot);
  for (const double y : {6.27, 5.73}) {
    add_robot(p.world, Pose2{kBlock.x + 0.4 + 0.25 + start_gap, y, std::numbers::pi});
  }
  p.mission = testing::find_and_push_mission(p.world);
  p.backend = make_box2d_backend(p.world, p.mission, 3);
  for (int rank = 0; rank < 2; ++rank) {
    p.commands.push_back(push_command(1, 2, rank, 0, kBlock));
    p.commands.back().push_enabled = synchronised;
  }
  return p;
}

void act(Pair& p, int steps) {
  for (int i = 0; i < steps; ++i) {
    testing::relay(*p.backend, p.mission, p.commands);
    p.backend->act(p.commands, nullptr);
  }
}

TEST(Box2dFormation, LeaderDecidesTheFaceAndReportsItMembersReportNone) {
  Pair p = pair(0.3, false);
  act(p, 2);
  const coord::BodyReport leader = p.backend->sense(0, 2);
  EXPECT_NE(leader.formation.revision, 0u);
  EXPECT_EQ(leader.formation.face, kPlusX);
  EXPECT_EQ(p.backend->sense(1, 2).formation.revision, 0u);
}

// A formation the member heard from its leader, newer than any the leader's body reports in the
// test (the relay passes on only newer ones).
coord::Formation heard_formation(int face) {
  coord::Formation f;
  f.revision = 1000;
  f.face = face;
  return f;
}

TEST(Box2dFormation, LeaderPutsItsBlockAndTheBlocksRouteIntoItsFormation) {
  Pair p = pair(0.3, false);
  act(p, 1);
  const coord::Formation f = p.backend->sense(0, 1).formation;
  EXPECT_EQ(f.block, 0);
  ASSERT_GE(f.route.size(), 2u);
  EXPECT_NEAR(f.route.front().x, kBlock.x, 0.05);  // from where the block lies
  EXPECT_NEAR(f.route.back().x, kSlot.x, 1e-9);    // to its slot
  EXPECT_NEAR(f.route.back().y, kSlot.y, 1e-9);
  EXPECT_TRUE(p.backend->sense(1, 1).formation.route.empty());
}

// Blocks of a kind are interchangeable: a leader takes the nearest that no other coalition moves,
// as far as it heard (their formations' blocks, in its command's claims).
// Two B blocks 3 m apart, both slots on the left; one robot leads push task `task` (1 or 3) of an
// object believed where block 0 lies.
struct TwoBlocks {
  WorldModel world;
  coord::Mission mission;
  std::unique_ptr<WorldBackend> backend;
  std::vector<coord::Command> commands;
};

TwoBlocks two_blocks(coord::TaskId task) {
  TwoBlocks t;
  t.world = open_world();
  add_block(t.world, kBlockB, kBlock, kSlot);
  add_block(t.world, kBlockB, {kBlock.x, kBlock.y + 3.0}, {kSlot.x, kSlot.y + 1.0});
  add_robot(t.world, Pose2{kBlock.x + 1.5, kBlock.y, std::numbers::pi});
  t.mission = testing::find_and_push_mission(t.world);
  t.backend = make_box2d_backend(t.world, t.mission, 3);
  t.commands = {push_command(task, 2, 0, (task - 1) / 2, kBlock)};
  return t;
}

int leaders_block(TwoBlocks& t, std::vector<coord::BlockClaim> claims, int step) {
  t.commands[0].claims = std::move(claims);
  t.backend->act(t.commands, nullptr);
  return t.backend->sense(0, step).formation.block;
}

// Blocks of a kind are interchangeable: a leader takes the nearest that no other coalition moves,
// as far as it heard (their formations' blocks, in its command's claims).
TEST(Box2dFormation, LeaderTakesABlockNoOtherCoalitionIsHeardToMove) {
  TwoBlocks unclaimed = two_blocks(1);
  EXPECT_EQ(leaders_block(unclaimed, {}, 1), 0);
  TwoBlocks claimed = two_blocks(1);
  EXPECT_EQ(leaders_block(claimed, {coord::BlockClaim{3, 0, 1}}, 1), 1);
}

// Two leaders that took the same block before they heard of each other: the lower task id keeps
// it, the other takes another.
TEST(Box2dFormation, OfTwoCoalitionsOnOneBlockTheLowerTaskIdKeepsIt) {
  TwoBlocks keeps = two_blocks(3);
  EXPECT_EQ(leaders_block(keeps, {}, 1), 0);
  EXPECT_EQ(leaders_block(keeps, {coord::BlockClaim{5, 0, 1}}, 2), 0);
  TwoBlocks yields = two_blocks(3);
  EXPECT_EQ(leaders_block(yields, {}, 1), 0);
  EXPECT_EQ(leaders_block(yields, {coord::BlockClaim{1, 0, 1}}, 2), 1);
}

TEST(Box2dFormation, MemberWaitsWhereItsLeadersRouteLeadsNotWhereItsOwnWould) {
  // The leader's route leaves northwards first (around something the member does not know of,
  // say): the block is to go +y, so its rear face is -y. The member's own route goes west.
  Pair told = pair(0.3, false);
  coord::Formation f = heard_formation(-1);
  f.block = 0;
  f.route = {kBlock, {kBlock.x, kBlock.y + 3.0}, {kSlot.x, kBlock.y + 3.0}, kSlot};
  told.commands[1].formation = f;
  act(told, 25);
  const Pose2 member = told.backend->snapshot().robots[1].pose;
  EXPECT_LT(member.y, kBlock.y - 0.4);  // below the -y face
  EXPECT_LT(std::abs(member.x - kBlock.x), 0.4);
}

TEST(Box2dFormation, MemberWaitsOnTheFaceItsLeadersFormationNames) {
  Pair told = pair(0.3, false);
  told.commands[1].formation = heard_formation(kPlusY);
  Pair untold = pair(0.3, false);
  act(told, 25);
  act(untold, 25);
  const Pose2 on_plus_y = told.backend->snapshot().robots[1].pose;
  const Pose2 on_plus_x = untold.backend->snapshot().robots[1].pose;
  EXPECT_GT(on_plus_y.y, kBlock.y + 0.4);  // beyond the +y face
  EXPECT_GT(on_plus_x.x, kBlock.x + 0.4);  // behind the +x face, as the leader decided
  EXPECT_LT(on_plus_x.y, kBlock.y + 0.4);
}

// How far robot 1 backs away from the block (+x: the push goes towards -x) during one step.
class BackingSink final : public SubstepSink {
 public:
  explicit BackingSink(double start_x) : start_x_(start_x) {}
  double sample_period() const override { return 1.0 / 60.0; }
  void on_substep(const WorldSnapshot& s) override {
    backed = std::max(backed, s.robots[1].pose.x - start_x_);
  }
  double backed = 0.0;  // m

 private:
  double start_x_;
};

TEST(Box2dFormation, MemberReGripsWhenItsLeadersReGripCountRisesAndNotBefore) {
  const auto backs_away = [](bool regrip_told) {
    Pair p = pair(0.05, true);
    act(p, 4);
    EXPECT_EQ(p.backend->sense(1, 4).task_state, coord::BodyTaskState::pushing);
    testing::relay(*p.backend, p.mission, p.commands);
    if (regrip_told) {  // the leader's next sync raises the re-grip count
      ++p.commands[1].formation.regrip;
      ++p.commands[1].formation.revision;
    }
    BackingSink sink(p.backend->snapshot().robots[1].pose.x);
    p.backend->act(p.commands, &sink);
    return sink.backed;
  };
  EXPECT_LT(backs_away(false), 0.01);
  EXPECT_GT(backs_away(true), 0.025);  // it backs off its lane to re-grip
}

TEST(Box2dPartners, PusherWaitsUntilItHearsItsPartnerIsInPlace) {
  const auto block_moved = [](bool heard) {
    Pair p = pair(0.05, true);
    for (int step = 0; step < 5; ++step) {
      for (coord::Command& c : p.commands)
        c.partners_in_place = heard ? 1 : 0;
      p.backend->act(p.commands, nullptr);
    }
    const Pose2 b = p.backend->snapshot().blocks[0].pose;
    return std::hypot(b.x - kBlock.x, b.y - kBlock.y);
  };
  EXPECT_LT(block_moved(false), 0.02);  // both in place, neither has heard of the other
  EXPECT_GT(block_moved(true), 0.3);
}

TEST(Box2dPartners, PusherDoesNotPushAloneWhileFreshNewsSaysItsPartnerIsOnItsWay) {
  // The leader waits at the B long past the partner wait. Its member (standing still here) is
  // on its way in its latest news: heard this step, the leader waits on; heard only some steps
  // ago (the radio lost the rest), the leader pushes alone in the end.
  const auto pushes_alone = [](int news_age) {
    Pair p = pair(0.05, true);
    p.commands[1] = coord::Command{};
    coord::BodyStatus on_its_way;
    on_its_way.phase = static_cast<std::uint8_t>(box2d::PushPhase::approach);
    const Pose2 far{kBlock.x + 6.0, kBlock.y, std::numbers::pi};
    p.commands[0].partners = {coord::PartnerNews{1, 1, far, on_its_way, news_age}};
    bool pushed = false;
    for (int step = 0; step < 12; ++step) {
      p.backend->act(p.commands, nullptr);
      const coord::BodyStatus status = p.backend->sense(0, step + 1).status;
      pushed = pushed || status.phase == static_cast<std::uint8_t>(box2d::PushPhase::push);
    }
    return pushed;
  };
  EXPECT_FALSE(pushes_alone(0));
  EXPECT_TRUE(pushes_alone(3));
}

}  // namespace
}  // namespace cobuild::physics
