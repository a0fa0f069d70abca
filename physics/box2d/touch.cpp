#include "box2d/touch.hpp"

#include <algorithm>
#include <cmath>

namespace cobuild::physics::box2d {

double sweep_to_block(const b2Body& block, Vec2 from, Vec2 d, double r) {
  constexpr double kRange = 10.0;  // m
  const Vec2 n{-d.y, d.x};
  double travel = kNoTouch;
  for (int i = -3; i <= 3; ++i) {
    const double o = r * 0.95 * i / 3.0;
    b2RayCastInput ray;
    ray.p1 = to_b2(Vec2{from.x + n.x * o, from.y + n.y * o});
    ray.p2 = to_b2(Vec2{from.x + n.x * o + d.x * kRange, from.y + n.y * o + d.y * kRange});
    ray.maxFraction = 1.0f;
    b2RayCastOutput hit;
    if (!block.GetFixtureList()->RayCast(&hit, ray, 0)) continue;
    travel = std::min(travel, hit.fraction * kRange - std::sqrt(r * r - o * o));
  }
  return travel;
}

bool bumper_touches(b2Body& robot, const b2Body* other) {
  for (b2ContactEdge* edge = robot.GetContactList(); edge != nullptr; edge = edge->next) {
    const bool is_other =
        other != nullptr ? edge->other == other : body_ref(edge->other).tag == BodyTag::robot;
    if (is_other && edge->contact->IsTouching()) return true;
  }
  return false;
}

}  // namespace cobuild::physics::box2d
