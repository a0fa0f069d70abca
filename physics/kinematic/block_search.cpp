#include "kinematic/block_search.hpp"

#include <algorithm>
#include <cmath>

namespace cobuild::physics::kinematic {
namespace {

double lane_spacing(double sensor_range) {
  return 2.0 * kLaneOverlap * sensor_range;
}

bool sees(const Body& body, const Block& block, double sensor_range) {
  return distance(position_of(body), block.position) <= sensor_range;
}

// Keeps where the body's search for `object` got to, for a later search around the same centre.
void remember_spent_search(Body& body, ObjectId object) {
  for (SpentSearch& spent : body.spent_searches) {
    if (spent.object != object) continue;
    spent.centre = body.search.centre;
    spent.waypoint = body.search.waypoint;
    return;
  }
  body.spent_searches.push_back({object, body.search.centre, body.search.waypoint});
}

}  // namespace

std::vector<Vec2> coverage_sweep(const Rect& region, double sensor_range) {
  const double x0 = region.center.x - region.half_extent.x;
  const double x1 = region.center.x + region.half_extent.x;
  const double y0 = region.center.y - region.half_extent.y;
  const double y1 = region.center.y + region.half_extent.y;
  const double spacing = lane_spacing(sensor_range);
  const int lanes = std::max(1, static_cast<int>(std::ceil((y1 - y0) / spacing - 1e-9)));
  std::vector<Vec2> points;
  for (int lane = 0; lane < lanes; ++lane) {
    const double y = lanes == 1 ? region.center.y : y0 + (y1 - y0) * (lane + 0.5) / lanes;
    const bool forward = lane % 2 == 0;
    points.push_back({forward ? x0 : x1, y});
    points.push_back({forward ? x1 : x0, y});
  }
  return points;
}

Vec2 spiral_point(Vec2 centre, int k, double sensor_range) {
  const double spacing = lane_spacing(sensor_range);
  const double angle = 0.25 * std::acos(-1.0) * k;
  const double radius = spacing * k / 8.0;
  return {centre.x + radius * std::cos(angle), centre.y + radius * std::sin(angle)};
}

void begin_block_search(Body& body, ObjectId object, Vec2 believed, double sensor_range) {
  body.search = BlockSearch{};
  body.search.active = true;
  body.search.centre = believed;
  for (const SpentSearch& spent : body.spent_searches) {
    if (spent.object == object &&
        distance(spent.centre, believed) <= 0.5 * lane_spacing(sensor_range)) {
      body.search.centre = spent.centre;
      body.search.waypoint = spent.waypoint;
    }
  }
}

void end_block_search(Body& body) {
  body.search = BlockSearch{};
  body.search.centre = {std::nan(""), std::nan("")};  // no belief has proved wrong yet
}

void forget_spent_searches(Body& body, ObjectId object) {
  std::erase_if(body.spent_searches, [&](const SpentSearch& s) { return s.object == object; });
}

void search_for_block(Body& body, ObjectId object, const Block& block, double budget,
                      const SearchLimits& limits, double& driven) {
  BlockSearch& search = body.search;
  while (search.active && !sees(body, block, limits.sensor_range)) {
    if (search.travelled >= limits.drive_limit) {
      search.active = false;
      search.over = true;
      remember_spent_search(body, object);
      break;
    }
    if (budget <= 0.0) break;
    const Vec2 target = spiral_point(search.centre, search.waypoint, limits.sensor_range);
    const double leg = std::min(budget, limits.drive_limit - search.travelled);
    const double travel = move_toward(body, target, leg);
    driven += travel;
    const double left = leg - travel;
    search.travelled += leg - left;
    budget -= leg - left;
    if (distance(position_of(body), target) <= kArrived) ++search.waypoint;
  }
  body.at_block = false;
  if (search.active && sees(body, block, limits.sensor_range)) {
    end_block_search(body);  // found: the next sub-step drives to the true push pose
    forget_spent_searches(body, object);
    body.state = coord::BodyTaskState::travelling;
    return;
  }
  body.state = search.over ? coord::BodyTaskState::stuck : coord::BodyTaskState::searching;
}

}  // namespace cobuild::physics::kinematic
