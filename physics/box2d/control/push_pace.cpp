#include "push_pace.hpp"

#include <algorithm>

namespace cobuild::physics::box2d::control {

double ease_at_corner(double speed, double to_corner, const PushPaceParams& params) {
  if (params.corner_gain <= 0.0) return speed;  // no easing off at corners
  return std::min(speed, params.corner_floor + params.corner_gain * to_corner);
}

}  // namespace cobuild::physics::box2d::control
