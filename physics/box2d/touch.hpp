#pragma once
// What a robot's bumper and its forward view of a block tell it: whether its body touches
// another, and how far it can drive before it meets a block.
#include <box2d/box2d.h>

#include "box2d/box2d_world.hpp"

namespace cobuild::physics::box2d {

inline constexpr double kNoTouch = 1e9;  // m, sweep_to_block: it would pass by

// How far a robot of radius `r` can drive from `from` along the unit vector `d` before its body
// touches `block` (kNoTouch: it would pass by): parallel rays across its width, each shortened
// by the circle's profile, so the bumper meets a face or a corner.
double sweep_to_block(const b2Body& block, Vec2 from, Vec2 d, double r);

// The front bumper: the robot's body is in contact with `other` (any robot's body: nullptr).
bool bumper_touches(b2Body& robot, const b2Body* other);

}  // namespace cobuild::physics::box2d
