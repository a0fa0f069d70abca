#include "cobuild/physics/slot_reach.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "box2d/control/grid_planner.hpp"  // the Box2D-free planning grid

namespace cobuild::physics {
namespace {

constexpr double kTouching = 1e-9;   // m: touching is not overlapping
constexpr double kFinestCell = 0.1;  // m
constexpr double kMostCellsASide = 500.0;

std::array<Vec2, 4> box_corners(Vec2 centre, Vec2 half, double angle) {
  std::array<Vec2, 4> corners;
  const double signs[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (int k = 0; k < 4; ++k) {
    const Vec2 d = rotate({signs[k][0] * half.x, signs[k][1] * half.y}, angle);
    corners[static_cast<std::size_t>(k)] = {centre.x + d.x, centre.y + d.y};
  }
  return corners;
}

// Separating axes: the two of the turned box and the two of the axis-aligned rectangle.
bool box_overlaps_rect(Vec2 centre, Vec2 half, double angle, const Rect& rect) {
  const Vec2 axes[4] = {
      rotate({1.0, 0.0}, angle), rotate({0.0, 1.0}, angle), {1.0, 0.0}, {0.0, 1.0}};
  const auto box = box_corners(centre, half, angle);
  const auto other = box_corners(rect.center, rect.half_extent, 0.0);
  for (const Vec2& axis : axes) {
    double lo_a = 1e300, hi_a = -1e300, lo_b = 1e300, hi_b = -1e300;
    for (const Vec2& p : box) {
      lo_a = std::min(lo_a, p.x * axis.x + p.y * axis.y);
      hi_a = std::max(hi_a, p.x * axis.x + p.y * axis.y);
    }
    for (const Vec2& p : other) {
      lo_b = std::min(lo_b, p.x * axis.x + p.y * axis.y);
      hi_b = std::max(hi_b, p.x * axis.x + p.y * axis.y);
    }
    if (hi_a <= lo_b + kTouching || hi_b <= lo_a + kTouching) return false;
  }
  return true;
}

bool route_exists(const WorldModel& world, const ObjectSpec& object, Vec2 half) {
  const double side = std::max(world.width, world.height);
  const double cell = std::max(kFinestCell, side / kMostCellsASide);
  const double inflation = std::max(0.0, std::min(half.x, half.y) - cell);
  const box2d::GridMap map(world, cell, inflation);
  return map.plan(object.region.center, slot_of(world, object).position).has_value();
}

}  // namespace

SlotReach check_slot_reach(const WorldModel& world, const ObjectSpec& object) {
  const SlotSpec& slot = slot_of(world, object);
  const SiteSpec& site = site_of(world, object);
  const Vec2 half = kind_of(world, object).half_extent;
  SlotReach reach;
  for (const Vec2& corner : box_corners(slot.position, half, slot.angle)) {
    if (corner.x < -kTouching || corner.y < -kTouching || corner.x > world.width + kTouching ||
        corner.y > world.height + kTouching) {
      reach.problem = SlotReachProblem::leaves_arena;
      return reach;
    }
  }
  for (std::size_t o = 0; o < world.obstacles.size(); ++o) {
    if (box_overlaps_rect(slot.position, half, slot.angle, world.obstacles[o])) {
      reach.problem = SlotReachProblem::overlaps_obstacle;
      reach.obstacle = static_cast<int>(o);
      return reach;
    }
  }
  for (const Vec2& corner : box_corners(slot.position, half, slot.angle)) {
    if (!site_contains(site, corner, 1e-6)) {
      reach.problem = SlotReachProblem::outside_site;
      return reach;
    }
  }
  if (!route_exists(world, object, half)) reach.problem = SlotReachProblem::no_route;
  return reach;
}

bool pushers_fit_a_face(Vec2 half_extent, int robots, double radius) {
  const double longest_face = 2.0 * std::max(half_extent.x, half_extent.y);
  return (robots - 1) * 2.0 * radius <= longest_face + kTouching;
}

}  // namespace cobuild::physics
