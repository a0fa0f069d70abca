#pragma once
// An idle robot keeps clear: out of any site first (to the nearest free corner beyond its
// keep-out margin, not into the mouth in front of it), then away from anything its sonar ring
// hears closing in, so that a robot done with its task does not stand in a push's way.
#include "grid_planner.hpp"
#include "navigator.hpp"

namespace cobuild::physics::box2d::control {

DriveCommand keep_clear(Navigation& nav, NavigationSelf& self, ControlPort& port,
                        const WorldModel& model, const GridMap& known_map, double time);

}  // namespace cobuild::physics::box2d::control
