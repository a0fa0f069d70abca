// What a coalition's bodies share goes by radio on the box2d backend (coord's Formation and the
// partners' status): the leader's body decides the face and reports it, a member pushes on the
// face its leader's formation names, a member re-grips when the formation's re-grip count rises,
// not before, and a pusher does not start before it has heard its partners are in place, nor
// push alone while fresh news says a partner is on its way.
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
  add_block(p.world, kBlockB, kBlock, {2.5, 6.0});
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

TEST(Box2dFormation, MemberWaitsOnTheFaceItsLeadersFormationNames) {
  Pair told = pair(0.3, false);
  told.commands[1].formation = coord::Formation{1, kPlusY, {}, 0};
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
