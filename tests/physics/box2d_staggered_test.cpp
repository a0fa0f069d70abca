// A coalition too wide for the face it must push stands in staggered rows (control/formation.hpp):
// the places, the block routes that use such a face only when no other will do, and three robots
// moving a C along its long axis, pushed on its 0.8 m short face.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "box2d/control/formation.hpp"
#include "box2d/site.hpp"
#include "box2d_test_world.hpp"

namespace cobuild::physics {
namespace {

using box2d::BlockRoute;
using box2d::GridMap;
using box2d::control::abreast_on_face;
using box2d::control::formation_places;
using box2d::control::FormationPlace;

constexpr double kRadius = 0.25;  // m, a Pioneer

TEST(Formation, SideBySideWhenEveryRobotMeetsTheFace) {
  const FormationParams params;
  EXPECT_EQ(abreast_on_face(0.8, kRadius, params), 3) << "a C's long face";
  EXPECT_EQ(abreast_on_face(0.4, kRadius, params), 2) << "a C's short face";
  EXPECT_EQ(abreast_on_face(0.2, kRadius, params), 1);
  const std::vector<FormationPlace> places = formation_places(3, 0.8, kRadius, params);
  ASSERT_EQ(places.size(), 3U);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(places[i].row, 0);
    EXPECT_DOUBLE_EQ(places[i].depth, 0.0);
    EXPECT_NEAR(places[i].along, (i - 1) * (2.0 * kRadius + params.lane_gap), 1e-12);
  }
}

TEST(Formation, ThreeOnAFaceForTwoStandTwoAtTheFaceAndOneInTheNotchBehind) {
  const FormationParams params;
  const double lane = 2.0 * kRadius + params.lane_gap;
  const std::vector<FormationPlace> places = formation_places(3, 0.4, kRadius, params);
  ASSERT_EQ(places.size(), 3U);
  EXPECT_NEAR(places[0].along, -lane / 2, 1e-12);
  EXPECT_NEAR(places[1].along, lane / 2, 1e-12);
  EXPECT_EQ(places[2].row, 1);
  EXPECT_NEAR(places[2].along, 0.0, 1e-12) << "centred: it pushes both neighbours alike";
  // Its body row_gap clear of both robots it pushes.
  const double apart = std::hypot(lane / 2, places[2].depth);
  EXPECT_NEAR(apart, 2.0 * kRadius + params.row_gap, 1e-9);
  // Every front robot's centre lies on the face.
  EXPECT_LE(std::abs(places[0].along), 0.4);
}

TEST(Formation, NoTwoPlacesOverlapAndOnePerRowIsAColumn) {
  const FormationParams params;
  for (const double half_width : {0.1, 0.4, 0.6, 0.8}) {
    for (int size = 1; size <= 7; ++size) {
      const std::vector<FormationPlace> places =
          formation_places(size, half_width, kRadius, params);
      ASSERT_EQ(static_cast<int>(places.size()), size);
      for (int i = 0; i < size; ++i) {
        EXPECT_LE(std::abs(places[i].along) - 1e-9, std::max(half_width, 0.0) + kRadius + 0.31)
            << half_width << " " << size;
        for (int j = i + 1; j < size; ++j) {
          const double d =
              std::hypot(places[i].along - places[j].along, places[i].depth - places[j].depth);
          EXPECT_GE(d, 2.0 * kRadius + std::min(params.row_gap, params.lane_gap) - 1e-9)
              << "half width " << half_width << ", " << size << " robots, places " << i << " " << j;
        }
      }
    }
  }
  const std::vector<FormationPlace> column = formation_places(3, 0.1, kRadius, params);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(column[i].along, 0.0);
    EXPECT_NEAR(column[i].depth, i * (2.0 * kRadius + params.row_gap), 1e-12);
  }
}

// A C (long side along y) whose slot lies straight along +y, 7 m on: it can only get there
// pushed on its short face.
struct AlongItsLength {
  WorldModel world = testing::open_world();
  Vec2 block{8.0, 2.0};
  Vec2 slot{8.0, 9.0};
  AlongItsLength() {
    world.sites[0].area = Rect{{8.0, 9.5}, {1.5, 1.5}};
    testing::add_block(world, kBlockC, block, slot);
  }
};

TEST(BlockRoute, ALongBlockGoesAlongItsLengthInStaggeredRowsOnlyWhenNoOtherRouteDoes) {
  const AlongItsLength c;
  const GridMap block_map(c.world, 0.1, 0.88);
  const GridMap pusher_map(c.world, 0.1, 0.3);
  const Vec2 half{0.4, 0.8};
  const auto plan = [&](Vec2 from, const FormationParams& params) {
    return box2d::plan_block_route(block_map, c.world.sites[0], from, c.world.sites[0].slots[0], {},
                                   pusher_map, half, kRadius, {}, 3, {}, params);
  };
  // Straight up the lane: no leg on a long face gets it there, so the short face it is.
  const BlockRoute up = plan(c.block, {});
  ASSERT_TRUE(up.valid);
  ASSERT_EQ(up.points.size(), 2U);
  EXPECT_NEAR(up.points.back().y, c.slot.y, 1e-9);
  // From the side the legs along x (its long faces) are preferred wherever they do: the run up
  // the lane's line is the only leg along y.
  const BlockRoute from_side = plan(Vec2{3.0, 2.0}, {});
  ASSERT_TRUE(from_side.valid);
  int legs_along_y = 0;
  for (std::size_t i = 0; i + 1 < from_side.points.size(); ++i) {
    const double dx = from_side.points[i + 1].x - from_side.points[i].x;
    const double dy = from_side.points[i + 1].y - from_side.points[i].y;
    if (std::abs(dy) > std::abs(dx)) ++legs_along_y;
  }
  EXPECT_EQ(legs_along_y, 1);
}

TEST(Box2dStaggered, ThreeRobotsPushACOnItsShortFaceTwoAtTheFaceOneBehindThem) {
  AlongItsLength c;
  for (const double x : {8.3, 7.7, 8.0}) {  // ranks 0 and 1 on their lanes (rank 0 right)
    testing::add_robot(c.world, Pose2{x, x == 8.0 ? 0.2 : 0.8, std::numbers::pi / 2});
  }
  const coord::Mission mission = testing::find_and_push_mission(c.world);
  auto backend = make_box2d_backend(c.world, mission, 5);
  std::vector<coord::Command> commands;
  for (int rank = 0; rank < 3; ++rank)
    commands.push_back(testing::push_command(1, 3, rank, 0, c.block));
  std::vector<Pose2> mid_push;  // the robots halfway up
  for (int step = 0; step < 30; ++step) {
    testing::relay(*backend, mission, commands);
    backend->act(commands, nullptr);
    if (step == 10) {
      for (const RobotSnapshot& r : backend->snapshot().robots)
        mid_push.push_back(r.pose);
    }
  }
  // Rank 2 pushed from the notch behind ranks 0 and 1, centred behind the block.
  ASSERT_EQ(mid_push.size(), 3U);
  EXPECT_GT(mid_push[0].y, 3.0) << "the front row went up with the block";
  EXPECT_NEAR(mid_push[0].y, mid_push[1].y, 0.1);
  EXPECT_LT(mid_push[2].y, mid_push[0].y - 0.3);
  EXPECT_NEAR(mid_push[2].x, c.block.x, 0.1);
  // And the C went up its whole length into the slot.
  const Pose2 block = backend->snapshot().blocks[0].pose;
  EXPECT_LT(std::hypot(block.x - c.slot.x, block.y - c.slot.y), c.world.sites[0].tolerance);
  EXPECT_TRUE(backend->tasks_done()[1]);
}

}  // namespace
}  // namespace cobuild::physics
