#pragma once
// Pioneer-like differential drive: two wheels on the body's axle whose forces are bounded by the
// motors, a wheel speed loop closed at the physics rate, and a bounded sideways tyre grip.
// A robot that pushes something heavier than its motors can move does not move: nothing here
// sets velocities.
#include <box2d/box2d.h>

#include "box2d/control/drive_control.hpp"
#include "cobuild/physics/world_model.hpp"

namespace cobuild::physics::box2d {

// Wheel speeds wanted for `command`, scaled down together so neither exceeds the kind's limit.
struct WheelSpeeds {
  double left = 0.0;   // m/s
  double right = 0.0;  // m/s
};
WheelSpeeds wheel_speeds(const RobotKind& kind, DriveCommand command);

// Integral terms of the two wheel speed loops (PI control, as Pioneer motor boards do).
struct DriveState {
  double left_integral = 0.0;   // m, integrated speed error
  double right_integral = 0.0;  // m
};

// Applies one physics step of wheel and grip forces to `body` (call before b2World::Step).
// Returns the two wheels' force along the heading (N; negative while braking).
double apply_drive(b2Body& body, const RobotKind& kind, DriveCommand command, double dt,
                   DriveState& state);

}  // namespace cobuild::physics::box2d
