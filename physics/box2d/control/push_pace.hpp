#pragma once
// A pusher eases off towards a corner of its block's route, so that the block stops there for the
// re-grip instead of sliding past the turn (off its next leg, into a door's jamb).
#include "cobuild/physics/behaviour_params.hpp"

namespace cobuild::physics::box2d::control {

// `speed` (m/s) capped for a block `to_corner` m from the next corner of its route.
double ease_at_corner(double speed, double to_corner, const PushPaceParams& params);  // m/s

}  // namespace cobuild::physics::box2d::control
