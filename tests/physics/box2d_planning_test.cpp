// The box2d backend's planners on their own: the robots' grid paths and the blocks' routes into
// their slots around crashed robots (issue 3: "navigate to a push pose around obstacles").
#include <gtest/gtest.h>

#include <cmath>

#include "box2d/control/grid_planner.hpp"
#include "box2d/site.hpp"
#include "box2d_test_world.hpp"

namespace cobuild::physics {
namespace {

using box2d::BlockRoute;
using box2d::GridMap;
using testing::open_world;

double length(Vec2 a, Vec2 b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

TEST(GridPlanner, PathToAGoalInsideTheInflationEndsAtTheGoal) {
  // A pose beside a crashed robot lies inside the robot's inflated disc (the margins are
  // conservative): the path must still end there, not at the nearest free cell, or a pusher
  // stops short of its pose for good.
  const WorldModel world = open_world();
  GridMap map(world, 0.1, 0.3);
  const Vec2 body{8.0, 6.0};
  map.block_disc(body, 0.58);
  const Vec2 goal{8.52, 6.0};  // touching the body (two 0.25 m robots and 2 cm)
  ASSERT_FALSE(map.free_at(goal));
  const auto path = map.plan(Vec2{12.0, 6.0}, goal);
  ASSERT_TRUE(path.has_value());
  ASSERT_GE(path->size(), 2u);
  EXPECT_LT(length(path->back(), goal), 1e-9);
  // The leg before it starts in free space.
  EXPECT_TRUE(map.free_at((*path)[path->size() - 2]));
}

TEST(GridPlanner, PathToAFreeGoalEndsExactlyThere) {
  const WorldModel world = open_world();
  const GridMap map(world, 0.1, 0.3);
  const auto path = map.plan(Vec2{2.0, 2.0}, Vec2{10.03, 7.07});
  ASSERT_TRUE(path.has_value());
  EXPECT_LT(length(path->back(), Vec2{10.03, 7.07}), 1e-9);
  EXPECT_LT(length(path->front(), Vec2{2.0, 2.0}), 1e-9);
}

// Path lengths to the cell nearest `target` by plain relaxation until nothing changes (the same
// float steps as the planner: 8-connected, no corner cutting): what any exact shortest-path search
// must give.
std::vector<float> relaxed_field(const GridMap& map, const WorldModel& world, Vec2 target) {
  const double r = map.resolution();
  const int nx = static_cast<int>(std::ceil(world.width / r));
  const int ny = static_cast<int>(std::ceil(world.height / r));
  const auto free = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < nx && y < ny && map.free_at(Vec2{(x + 0.5) * r, (y + 0.5) * r});
  };
  std::vector<float> dist(static_cast<std::size_t>(nx) * ny, -1.0f);
  dist[static_cast<std::size_t>(static_cast<int>(target.y / r) * nx +
                                static_cast<int>(target.x / r))] = 0.0f;
  const float straight = static_cast<float>(r);
  const float diagonal = static_cast<float>(r * 1.4142135623730951);
  for (bool changed = true; changed;) {
    changed = false;
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        const float d = dist[static_cast<std::size_t>(y * nx + x)];
        if (d < 0.0f) continue;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if ((dx == 0 && dy == 0) || !free(x + dx, y + dy)) continue;
            if (dx != 0 && dy != 0 && (!free(x + dx, y) || !free(x, y + dy))) continue;
            float& n = dist[static_cast<std::size_t>((y + dy) * nx + x + dx)];
            const float nd = d + (dx != 0 && dy != 0 ? diagonal : straight);
            if (n < 0.0f || nd < n) {
              n = nd;
              changed = true;
            }
          }
        }
      }
    }
  }
  return dist;
}

TEST(GridPlanner, DistanceFieldIsTheExactShortestPathLengthAroundObstacles) {
  // The field settles cells by buckets of one straight step, not by a heap: it must still give
  // every cell its shortest path's length, bit for bit, and mark walled-in cells unreachable.
  WorldModel world = open_world();
  world.obstacles.push_back(Rect{{8.0, 6.0}, {0.2, 4.0}});   // a wall with a way round each end
  world.obstacles.push_back(Rect{{13.0, 3.0}, {1.5, 0.1}});  // a box around (13, 2) ...
  world.obstacles.push_back(Rect{{13.0, 1.0}, {1.5, 0.1}});
  world.obstacles.push_back(Rect{{11.6, 2.0}, {0.1, 1.1}});
  world.obstacles.push_back(Rect{{14.4, 2.0}, {0.1, 1.1}});
  GridMap map(world, 0.25, 0.3);
  map.block_disc(Vec2{4.0, 6.0}, 0.6);
  const Vec2 target{3.1, 6.1};  // a cell centre
  const std::vector<float> field = map.distance_field(target);
  EXPECT_EQ(field, relaxed_field(map, world, target));
  EXPECT_LT(map.field_length(field, Vec2{13.0, 2.0}), 0.0) << "inside the box";
  const double around = map.field_length(field, Vec2{12.0, 6.0});
  EXPECT_GT(around, length(target, Vec2{12.0, 6.0}) + 1.0) << "through the wall";
}

TEST(GridPlanner, AGrowingFieldReadsTheDistanceFieldBitForBitWhereverAndInWhateverOrderAsked) {
  // It searches only as far as it is read: near cells first, then far, then near again, the
  // walled-in box and blocked cells included, each read as the whole field has it.
  WorldModel world = open_world();
  world.obstacles.push_back(Rect{{8.0, 6.0}, {0.2, 4.0}});
  world.obstacles.push_back(Rect{{13.0, 3.0}, {1.5, 0.1}});
  world.obstacles.push_back(Rect{{13.0, 1.0}, {1.5, 0.1}});
  world.obstacles.push_back(Rect{{11.6, 2.0}, {0.1, 1.1}});
  world.obstacles.push_back(Rect{{14.4, 2.0}, {0.1, 1.1}});
  const GridMap map(world, 0.1, 0.3);
  const Vec2 target{3.0, 6.0};
  const std::vector<float> field = map.distance_field(target);
  box2d::GrowingField growing(map, target);
  int reads = 0;
  for (const Vec2 from : {Vec2{3.2, 6.1}, Vec2{2.0, 5.0}, Vec2{15.0, 11.0}, Vec2{4.0, 6.0},
                          Vec2{13.0, 2.0}, Vec2{8.0, 6.0}, Vec2{9.0, 6.0}, Vec2{3.0, 6.0}}) {
    EXPECT_EQ(growing.length(from), map.field_length(field, from)) << from.x << ", " << from.y;
    ++reads;
  }
  for (double x = 0.05; x < world.width; x += 0.7) {
    for (double y = 0.05; y < world.height; y += 0.9) {
      ASSERT_EQ(growing.length(Vec2{x, y}), map.field_length(field, Vec2{x, y})) << x << ", " << y;
      ++reads;
    }
  }
  EXPECT_GT(reads, 300);
  EXPECT_LT(map.field_length(field, Vec2{13.0, 2.0}), 0.0) << "the box stays walled in";
  EXPECT_EQ(growing.finish(), field);
}

struct RouteCase {
  WorldModel world = open_world();
  Vec2 slot{2.5, 6.0};
  Vec2 half{0.4, 0.4};  // a B
  double pusher = 0.25;
  GridMap block_map{world, 0.1, 0.48};
  GridMap pusher_map{world, 0.1, 0.3};

  RouteCase() { world.sites[0].slots.push_back(SlotSpec{slot, 0}); }
  BlockRoute plan(Vec2 from, const std::vector<Rect>& bodies, const std::vector<Rect>& unshovable,
                  int pushers) const {
    return box2d::plan_block_route(block_map, world.sites[0], from, world.sites[0].slots[0], {},
                                   pusher_map, half, pusher, bodies, pushers, unshovable);
  }
};

// Where pusher `i` of `pushers` stands behind a block at `a` pushed towards `b`.
Vec2 pusher_pose(Vec2 a, Vec2 b, Vec2 half, double radius, int pushers, int i) {
  const double l = length(a, b);
  const Vec2 u{(b.x - a.x) / l, (b.y - a.y) / l};
  const double back = std::abs(u.x) * half.x + std::abs(u.y) * half.y + radius + 0.05;
  const double offset = (i - (pushers - 1) / 2.0) * (2.0 * radius + 0.06);
  return Vec2{a.x - u.x * back - u.y * offset, a.y - u.y * back + u.x * offset};
}

TEST(BlockRoute, StraightInWhenNoBodyIsInTheWay) {
  const RouteCase c;
  const BlockRoute route = c.plan(Vec2{8.0, 6.0}, {}, {}, 2);
  ASSERT_TRUE(route.valid);
  EXPECT_EQ(route.points.size(), 2u);
}

TEST(BlockRoute, GoesAroundAnUnshovableBodyWhereAPusherWouldStandAndRejoinsTheLaneNearerTheSite) {
  // The B is already inside its lane's run-up, and a crashed robot lies behind its face in the
  // upper pusher's lane; the coalition can neither shove the body nor push through it. The block
  // goes aside, past it and back onto the lane nearer the site, and no pusher ever has to stand
  // on the body.
  const RouteCase c;
  const Vec2 from{5.0, 6.0};
  const Rect body{{5.0 + 0.4 + 0.27, 6.28}, {0.25, 0.25}};
  const BlockRoute straight = c.plan(from, {body}, {}, 2);
  ASSERT_TRUE(straight.valid);
  ASSERT_EQ(straight.points.size(), 2u) << "a shovable body does not bend the route";

  const BlockRoute route = c.plan(from, {body}, {body}, 2);
  ASSERT_TRUE(route.valid);
  ASSERT_GT(route.points.size(), 2u);
  for (std::size_t i = 0; i + 1 < route.points.size(); ++i) {
    for (int k = 0; k < 2; ++k) {
      const Vec2 at = pusher_pose(route.points[i], route.points[i + 1], c.half, c.pusher, 2, k);
      const double dx = std::max(0.0, std::abs(at.x - body.center.x) - body.half_extent.x);
      const double dy = std::max(0.0, std::abs(at.y - body.center.y) - body.half_extent.y);
      EXPECT_GE(std::hypot(dx, dy), c.pusher) << "leg " << i << " pusher " << k;
    }
  }
  // The last leg runs straight in along the lane, starting inside the usual run-up (the lane
  // starts kEntryRunUp out of the site) but with a metre of it at least.
  const Vec2 last = route.points[route.points.size() - 2];
  EXPECT_NEAR(last.y, c.slot.y, 1e-6);
  const double site_edge = c.world.sites[0].area.center.x + c.world.sites[0].area.half_extent.x;
  EXPECT_LT(last.x, site_edge + box2d::kEntryRunUp);
  EXPECT_GE(last.x, site_edge + 1.0 - 1e-6);
  EXPECT_LT(last.x, body.center.x - 0.5) << "rejoins the lane behind the body";
}

TEST(BlockRoute, NoLegForALongBlockOnAFaceItsCoalitionDoesNotFitOn) {
  // A C (0.8 m x 1.6 m, its long side across the lane) and its three pushers: side by side they
  // are 1.68 m wide, so they push it only on a long face, along the lane. A crashed robot in the
  // lower edge of its swath 3.5 m ahead can only be gone around with a leg across the lane, on
  // the 0.8 m short face, where the middle robot alone would push it (and cannot move it): no
  // such route. Beside the swath (its side kBodyClearance clear) the C goes straight in.
  RouteCase c;
  c.half = Vec2{0.4, 0.8};
  c.block_map = GridMap(c.world, 0.1, 0.88);
  const Vec2 from{c.slot.x + 8.3, c.slot.y - 0.07};
  const Rect in_swath{{c.slot.x + 4.8, c.slot.y - 0.8}, {0.25, 0.25}};
  EXPECT_FALSE(c.plan(from, {in_swath}, {}, 3).valid);
  const Rect beside{{c.slot.x + 4.8, c.slot.y - 0.8 - 0.25 - 0.6 - 0.1}, {0.25, 0.25}};
  const BlockRoute straight = c.plan(from, {beside}, {}, 3);
  ASSERT_TRUE(straight.valid);
  for (std::size_t i = 0; i + 1 < straight.points.size(); ++i) {
    EXPECT_NEAR(straight.points[i].y, straight.points[i + 1].y, 0.1) << "leg " << i;
  }
  // One robot fits on the short face: for it the way around is open.
  const BlockRoute around = c.plan(from, {in_swath}, {}, 1);
  ASSERT_TRUE(around.valid);
  const Vec2 last = around.points[around.points.size() - 2];
  EXPECT_LT(last.x, in_swath.center.x - 0.25 - c.half.x) << "rejoins beyond the body";
}

TEST(BlockRoute, ALongBlockKeepsItsClearanceFromABodyBetweenSidesNotFromItsCentre) {
  // A C pushed along its lane towards a crashed robot lying 1.4 m beyond its slot and 1.2 m to
  // the side: in the slot its short side is 0.75 m from the body (its long side's line passes
  // 0.15 m of it), so it keeps kBodyClearance between sides and goes straight in. A clearance
  // from its centre with its larger half-size (1.4 m) would have found no route for it.
  RouteCase c;
  c.half = Vec2{0.4, 0.8};
  c.block_map = GridMap(c.world, 0.1, 0.88);
  const Rect body{{c.slot.x - 1.4, c.slot.y + 1.2}, {0.25, 0.25}};
  const BlockRoute route = c.plan(Vec2{c.slot.x + 8.3, c.slot.y}, {body}, {}, 3);
  ASSERT_TRUE(route.valid);
  EXPECT_EQ(route.points.size(), 2u);
}

TEST(BlockRoute, BlockALittleOffItsLaneInsideTheRunInGoesStraightInNotBackOutToLineUp) {
  // A B nudged 0.2 m off its lane on the way in (by a re-grip, a body, a partner's wobble) and
  // replanned 2 m from its slot: the push steers it back on the way in. Lining up anew would
  // take it back out of the site to where the lane starts, 3 m away.
  const RouteCase c;
  const BlockRoute route = c.plan(Vec2{c.slot.x + 2.0, c.slot.y + 0.2}, {}, {}, 2);
  ASSERT_TRUE(route.valid);
  EXPECT_EQ(route.points.size(), 2u);
  // Out beyond the run-in the lane is still lined up with first.
  EXPECT_GT(c.plan(Vec2{c.slot.x + 5.0, c.slot.y + 0.2}, {}, {}, 2).points.size(), 2u);
}

TEST(BlockRoute, BlockAFewMillimetresOffItsLaneGoesStraightInBesideABuiltNeighbour) {
  // A built B in the slot beside, 0.6 m between the two slots' sides: exactly the clearance kept
  // from other blocks. A B 4 mm off its lane towards that neighbour used to fail the straight run
  // in by those 4 mm and take a detour (a grid path, or legs with re-grips around a body): the
  // run in keeps only what the slot itself leaves, less 5 cm.
  const RouteCase c;
  const Rect neighbour{{c.slot.x, c.slot.y - 1.4}, c.half};
  const auto plan = [&](Vec2 from) {
    return box2d::plan_block_route(c.block_map, c.world.sites[0], from, c.world.sites[0].slots[0],
                                   {neighbour}, c.pusher_map, c.half, c.pusher, {}, 2, {});
  };
  const BlockRoute route = plan(Vec2{c.slot.x + 4.0, c.slot.y - 0.004});
  ASSERT_TRUE(route.valid);
  EXPECT_EQ(route.points.size(), 2u);
  // 0.2 m towards it (inside the run in, where 0.3 m off still goes straight in otherwise) is
  // nearer than the slot less 5 cm: no straight run in.
  EXPECT_GT(plan(Vec2{c.slot.x + 2.0, c.slot.y - 0.2}).points.size(), 2u);
}

TEST(BlockRoute, ABodyMovedOntoTheRouteIsTold) {
  // The routes are planned anew when a crashed robot is moved (shoved by another coalition)
  // into the swath of a route it was clear of, and not for every body moved about nearby.
  const Vec2 half{0.4, 0.8};  // a C
  const std::vector<Vec2> route{{11.0, 5.0}, {5.8, 5.0}, {2.9, 5.0}};
  const Vec2 r{0.25, 0.25};
  const Rect beside{{7.7, 3.9}, r};  // 0.05 m below the C's lower side
  const Rect onto{{7.7, 4.2}, r};
  EXPECT_FALSE(box2d::route_passes_near(route, half, 0.0, beside));
  EXPECT_TRUE(box2d::route_passes_near(route, half, 0.0, onto));
  EXPECT_TRUE(box2d::route_passes_near(route, half, 0.1, beside));
  EXPECT_TRUE(box2d::body_moved_onto_route(route, half, beside.center, onto.center, r.x));
  EXPECT_FALSE(box2d::body_moved_onto_route(route, half, onto.center, beside.center, r.x));
  EXPECT_FALSE(box2d::body_moved_onto_route(route, half, Vec2{7.7, 2.0}, beside.center, r.x));
}

TEST(BlockRoute, NoRouteAroundBodiesWhenNoLegsClearThemRatherThanAGridPathThatIgnoresThem) {
  // Walled in above and below, the block cannot go around the body on its lane: the planner
  // says so instead of falling back to a grid path that knows no bodies.
  RouteCase c;
  c.world.obstacles.push_back(Rect{{8.0, 7.3}, {6.0, 0.2}});
  c.world.obstacles.push_back(Rect{{8.0, 4.7}, {6.0, 0.2}});
  c.block_map = GridMap(c.world, 0.1, 0.48);
  c.pusher_map = GridMap(c.world, 0.1, 0.3);
  const Rect body{{8.0 + 0.4 + 0.27, 6.0}, {0.25, 0.25}};
  EXPECT_FALSE(c.plan(Vec2{8.0, 6.0}, {body}, {body}, 1).valid);
  EXPECT_TRUE(c.plan(Vec2{8.0, 6.0}, {}, {}, 1).valid);
}

}  // namespace
}  // namespace cobuild::physics
