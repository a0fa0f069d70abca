// Routes for pushed blocks through interior walls and doors (issue 18, item 2): the planner's
// clearance preference and axis-aligned legs, the fallback route's pusher room, and the push's
// pace at a corner, each on a small synthetic world.
#include <gtest/gtest.h>

#include <cmath>

#include "box2d/control/grid_planner.hpp"
#include "box2d/control/push_pace.hpp"
#include "box2d/site.hpp"
#include "box2d_test_world.hpp"

namespace cobuild::physics {
namespace {

using box2d::GridMap;
using box2d::PathStyle;
using testing::open_world;

// A wall across the arena at x = 8 with a 2.4 m door whose lower jamb ends at y = 6.2.
WorldModel door_world() {
  WorldModel world = open_world();
  world.obstacles.push_back(Rect{{8.0, 3.1}, {0.15, 3.1}});   // y 0 .. 6.2
  world.obstacles.push_back(Rect{{8.0, 10.3}, {0.15, 1.7}});  // y 8.6 .. 12
  return world;
}

// The least distance from the path's points (sampled) to the door's lower jamb's end.
double closest_to_jamb(const std::vector<Vec2>& path) {
  double best = 1e9;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    for (int k = 0; k <= 100; ++k) {
      const double t = k / 100.0;
      const Vec2 p{path[i].x + t * (path[i + 1].x - path[i].x),
                   path[i].y + t * (path[i + 1].y - path[i].y)};
      const double dx = std::max(0.0, std::abs(p.x - 8.0) - 0.15);
      const double dy = std::max(0.0, p.y - 6.2);
      best = std::min(best, p.y < 6.2 ? dx : std::hypot(dx, dy));
    }
  }
  return best;
}

TEST(GridPlanner, APreferredClearanceTakesThePathThroughTheMiddleOfADoor) {
  // From low on one side to low on the other: the shortest path grazes the jamb's end (at the
  // map's margin); with a clearance preferred it passes the door nearer its middle.
  const WorldModel world = door_world();
  GridMap map(world, 0.1, 0.38);
  const Vec2 from{10.5, 4.0};
  const Vec2 to{5.5, 4.0};
  const auto shortest = map.plan(from, to);
  ASSERT_TRUE(shortest.has_value());
  EXPECT_LT(closest_to_jamb(*shortest), 0.45);
  map.set_path_style(PathStyle{0.6, 10.0, 0.0});
  const auto clear = map.plan(from, to);
  ASSERT_TRUE(clear.has_value());
  EXPECT_GT(closest_to_jamb(*clear), 0.38 + 0.5);
  EXPECT_LT(std::hypot(clear->back().x - to.x, clear->back().y - to.y), 1e-9);
}

TEST(GridPlanner, ATurnCostGivesAxisAlignedLegsWithFewTurns) {
  const WorldModel world = door_world();
  GridMap map(world, 0.1, 0.38);
  map.set_path_style(PathStyle{0.6, 10.0, 2.0});
  const Vec2 from{10.55, 4.05};
  const Vec2 to{5.55, 4.05};
  const auto legs = map.plan(from, to);
  ASSERT_TRUE(legs.has_value());
  // Up to the door, through it, down: three legs, each along x or y.
  ASSERT_EQ(legs->size(), 4u);
  for (std::size_t i = 0; i + 1 < legs->size(); ++i) {
    const Vec2 a = (*legs)[i];
    const Vec2 b = (*legs)[i + 1];
    EXPECT_TRUE(std::abs(a.x - b.x) < 1e-9 || std::abs(a.y - b.y) < 1e-9) << "leg " << i;
  }
  EXPECT_GT((*legs)[1].y, 6.2 + 0.38) << "it crosses above the jamb";
  EXPECT_LT((*legs)[1].y, 8.6 - 0.38) << "and below the lintel";
}

TEST(GridPlanner, LegsOnlyWhereTheBodyCanBeDrivenAlongThem) {
  // A predicate that forbids driving along y anywhere right of x = 9: the legs must turn up or
  // down left of it.
  const WorldModel world = door_world();
  GridMap map(world, 0.1, 0.38);
  map.set_path_style(PathStyle{0.0, 0.0, 2.0});
  const auto can_drive = [](Vec2 p, Vec2 u) { return !(p.x > 9.0 && std::abs(u.y) > 0.5); };
  const auto legs = map.plan_legs(Vec2{12.05, 3.05}, Vec2{5.55, 3.05}, can_drive);
  ASSERT_TRUE(legs.has_value());
  for (std::size_t i = 0; i + 1 < legs->size(); ++i) {
    const Vec2 a = (*legs)[i];
    const Vec2 b = (*legs)[i + 1];
    if (std::abs(a.x - b.x) < 1e-9) {
      EXPECT_LE(a.x, 9.0) << "leg " << i << " along y";
    }
  }
}

TEST(GridPlanner, TheClearanceFieldIsTheDistanceToTheNearestBlockedCell) {
  const WorldModel world = open_world();
  GridMap map(world, 0.1, 0.3);
  const std::vector<float> field = map.clearance_field();
  const int nx = static_cast<int>(std::ceil(world.width / 0.1));
  // Cell (20, 60): x = 2.05 m, 1.75 m beyond the blocked band along the left wall (x < 0.3).
  EXPECT_NEAR(field[60 * nx + 20], 1.8, 1e-4);
  EXPECT_EQ(field[60 * nx + 0], 0.0f);
}

TEST(BlockRoute, ThroughADoorThePushersFitBehindTheBlockOnEveryLegAndAtTheLaneStart) {
  // The slot's lane runs along x out of a site on the left; a wall with a door stands 2.3 m
  // beyond the site: the usual 2.5 m run-up would put the pushers' waiting poses in the wall, so
  // the lane starts nearer the site.
  WorldModel world = open_world();
  world.obstacles.push_back(Rect{{5.6, 2.9}, {0.15, 2.9}});   // y 0 .. 5.8
  world.obstacles.push_back(Rect{{5.6, 10.1}, {0.15, 1.9}});  // y 8.2 .. 12
  world.sites[0].slots.push_back(SlotSpec{{2.5, 6.0}, 0});
  world.sites[0].slots[0].entry = Vec2{-1.0, 0.0};  // in along -x
  const Vec2 half{0.4, 0.4};
  GridMap block_map(world, 0.1, 0.48);
  block_map.set_path_style(PathStyle{0.6, 10.0, 2.0});
  const GridMap pusher_map(world, 0.1, 0.3);
  const Vec2 from{9.0, 3.0};
  const box2d::BlockRoute route = box2d::plan_block_route(
      block_map, world.sites[0], from, world.sites[0].slots[0], {}, pusher_map, half, 0.25, {}, 2);
  ASSERT_TRUE(route.valid);
  ASSERT_GE(route.points.size(), 4u);
  for (std::size_t i = 0; i + 1 < route.points.size(); ++i) {
    const Vec2 a = route.points[i];
    const Vec2 b = route.points[i + 1];
    const double l = std::hypot(b.x - a.x, b.y - a.y);
    const Vec2 u{(b.x - a.x) / l, (b.y - a.y) / l};
    const double back = 0.4 + 0.25 + box2d::kPusherRoom;
    EXPECT_TRUE(pusher_map.free_at(Vec2{a.x - u.x * back, a.y - u.y * back})) << "leg " << i;
  }
  const Vec2 lane_start = route.points[route.points.size() - 2];
  EXPECT_NEAR(lane_start.y, 6.0, 1e-6);
  // The usual run-up ends at x = 5.5, in the wall; the waiting poses behind the lane's start are
  // free.
  EXPECT_LT(lane_start.x, 5.5 - 1.0);
  EXPECT_TRUE(
      pusher_map.free_at(Vec2{lane_start.x + 0.4 + 0.25 + box2d::kPusherRoom, lane_start.y}));
}

// The site's slot on the left with its lane along x, a wall with a 2.4 m door at x = 5.6 between
// it and the blocks (as in the test above), and the block maps' path style the defaults give.
struct DoorSite {
  WorldModel world = open_world();
  GridMap block_map{world, 0.1, 0.48};
  GridMap pusher_map{world, 0.1, 0.3};
  DoorSite() {
    world.obstacles.push_back(Rect{{5.6, 2.9}, {0.15, 2.9}});   // y 0 .. 5.8
    world.obstacles.push_back(Rect{{5.6, 10.1}, {0.15, 1.9}});  // y 8.2 .. 12
    world.sites[0].slots.push_back(SlotSpec{{2.5, 6.0}, 0});
    world.sites[0].slots[0].entry = Vec2{-1.0, 0.0};  // in along -x
    block_map = GridMap(world, 0.1, 0.48);
    pusher_map = GridMap(world, 0.1, 0.3);
    const BlockRouteParams defaults;
    block_map.set_path_style(
        PathStyle{defaults.clearance, defaults.clearance_weight, defaults.turn_cost});
  }
  box2d::BlockRoute route(Vec2 from, const std::vector<Rect>& others = {}) const {
    return box2d::plan_block_route(block_map, world.sites[0], from, world.sites[0].slots[0], others,
                                   pusher_map, Vec2{0.4, 0.4}, 0.25, {}, 2);
  }
};

// Along x or y, to within a grid cell (legs join at cell centres, the last ends on the exact
// point).
bool axis_aligned(Vec2 a, Vec2 b) {
  return std::abs(a.x - b.x) < 0.1 || std::abs(a.y - b.y) < 0.1;
}

TEST(BlockRoute, ByDefaultABlockThatMustTurnThroughADoorGoesInLegsThroughItsMiddle) {
  const DoorSite door;
  const box2d::BlockRoute route = door.route(Vec2{9.05, 3.05});
  ASSERT_TRUE(route.valid);
  ASSERT_GE(route.points.size(), 4u);
  bool through_door = false;
  for (std::size_t i = 0; i + 2 < route.points.size(); ++i) {
    const Vec2 a = route.points[i];
    const Vec2 b = route.points[i + 1];
    EXPECT_TRUE(axis_aligned(a, b)) << "leg " << i;
    if ((a.x - 5.6) * (b.x - 5.6) < 0.0) {
      through_door = true;
      // 0.6 m of clearance beyond the block map's margin where the 2.4 m door has room: its
      // middle, not grazing a jamb.
      EXPECT_NEAR(a.y, 7.0, 0.15) << "leg " << i << " crosses the wall";
    }
  }
  EXPECT_TRUE(through_door);
}

TEST(BlockRoute, AStraightRunToTheLaneIsTakenWhereNoWallIsInTheWay) {
  // The same site without the wall, and another block standing on the lane's run-up so that no
  // axis-aligned legs onto the lane are clear: the block goes straight for the lane's start (the
  // other block is pushed aside or moves), as in the open it always did, not in legs around it.
  WorldModel world = open_world();
  world.sites[0].slots.push_back(SlotSpec{{2.5, 6.0}, 0});
  world.sites[0].slots[0].entry = Vec2{-1.0, 0.0};
  GridMap block_map(world, 0.1, 0.48);
  const BlockRouteParams defaults;
  block_map.set_path_style(
      PathStyle{defaults.clearance, defaults.clearance_weight, defaults.turn_cost});
  const GridMap pusher_map(world, 0.1, 0.3);
  const std::vector<Rect> others{Rect{{4.2, 6.0}, {0.4, 0.4}}};
  const Vec2 from{9.0, 3.0};
  const box2d::BlockRoute route =
      box2d::plan_block_route(block_map, world.sites[0], from, world.sites[0].slots[0], others,
                              pusher_map, Vec2{0.4, 0.4}, 0.25, {}, 2);
  ASSERT_TRUE(route.valid);
  ASSERT_EQ(route.points.size(), 3u);
  EXPECT_FALSE(axis_aligned(route.points[0], route.points[1])) << "one diagonal run";
  EXPECT_NEAR(route.points[1].y, 6.0, 1e-9) << "to the lane's start";
}

TEST(BlockRoute, ABlockInTheDoorLeavesARouteThroughItNotNone) {
  // Legs around the other blocks find none (one stands in the door); the block still has the
  // shortest way, through the other block, instead of no route at all.
  const DoorSite door;
  const std::vector<Rect> in_door{Rect{{5.6, 7.0}, {0.4, 0.4}}};
  const box2d::BlockRoute route = door.route(Vec2{9.05, 3.05}, in_door);
  ASSERT_TRUE(route.valid);
  bool through_door = false;
  for (std::size_t i = 0; i + 1 < route.points.size(); ++i) {
    const Vec2 a = route.points[i];
    const Vec2 b = route.points[i + 1];
    through_door = through_door || (a.x - 5.6) * (b.x - 5.6) < 0.0;
  }
  EXPECT_TRUE(through_door);
}

// Whether a block of `half` pushed along `route` overlaps the block `other` anywhere (sampled
// every centimetre).
bool route_overlaps(const std::vector<Vec2>& route, Vec2 half, const Rect& other) {
  for (std::size_t i = 0; i + 1 < route.size(); ++i) {
    const Vec2 a = route[i];
    const Vec2 b = route[i + 1];
    const int samples = static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / 0.01)) + 1;
    for (int k = 0; k <= samples; ++k) {
      const double t = static_cast<double>(k) / samples;
      const Vec2 p{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
      if (std::abs(p.x - other.center.x) < half.x + other.half_extent.x - 1e-6 &&
          std::abs(p.y - other.center.y) < half.y + other.half_extent.y - 1e-6)
        return true;
    }
  }
  return false;
}

TEST(BlockRoute, ABlockPushedUpAgainstABuiltOneIsRoutedAroundItNotThroughIt) {
  // The block stands 5 cm from another built in the site beside the slot's lane (built there
  // since the block's route was planned, say), and the straight run to the lane's start goes
  // through it. No leg may start that close to a block by the usual clearance: the route leads
  // the block along or away from the built one and around it, not on into it.
  WorldModel world = open_world();  // the site: x 1 .. 3, y 4 .. 8
  world.sites[0].slots.push_back(SlotSpec{{2.5, 6.0}, 0});
  world.sites[0].slots[0].entry = Vec2{-1.0, 0.0};  // in along -x
  GridMap block_map(world, 0.1, 0.48);
  const BlockRouteParams defaults;
  block_map.set_path_style(
      PathStyle{defaults.clearance, defaults.clearance_weight, defaults.turn_cost});
  const GridMap pusher_map(world, 0.1, 0.3);
  const Vec2 half{0.4, 0.4};
  const Rect built{{2.5, 4.6}, half};
  const Vec2 from{1.65, 3.9};
  const box2d::BlockRoute route =
      box2d::plan_block_route(block_map, world.sites[0], from, world.sites[0].slots[0], {built},
                              pusher_map, half, 0.25, {}, 2);
  ASSERT_TRUE(route.valid);
  EXPECT_FALSE(route_overlaps(route.points, half, built)) << "the route runs into the built block";
  EXPECT_NEAR(route.points.back().x, 2.5, 1e-9);
}

TEST(PushPace, EasesOffTowardsACornerOfTheRouteOnlyWhenAsked) {
  PushPaceParams params;
  EXPECT_EQ(box2d::control::ease_at_corner(0.96, 0.2, params), 0.96)
      << "no corner gain (the default): as fast as it was";
  params.corner_gain = 0.5;
  EXPECT_EQ(box2d::control::ease_at_corner(0.96, 8.0, params), 0.96) << "far from the corner";
  EXPECT_NEAR(box2d::control::ease_at_corner(0.96, 0.2, params),
              params.corner_floor + params.corner_gain * 0.2, 1e-12);
  EXPECT_GT(box2d::control::ease_at_corner(0.96, 0.0, params), 0.0) << "it still gets there";
}

}  // namespace
}  // namespace cobuild::physics
