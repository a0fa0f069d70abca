#include "box2d/drive.hpp"

#include <algorithm>
#include <cmath>

namespace cobuild::physics::box2d {
namespace {
// Time constant of the wheel speed loop: the motor force that would close the speed error in
// this time, before the force bound. Longer than dt keeps the discrete loop stable.
constexpr double kWheelLoopTime = 0.1;  // s
// Integral time of the loop: removes the speed droop under load within about this time.
constexpr double kWheelIntegralTime = 0.25;  // s
}  // namespace

WheelSpeeds wheel_speeds(const RobotKind& kind, DriveCommand command) {
  WheelSpeeds speeds{command.forward - command.turn * kind.wheel_base / 2.0,
                     command.forward + command.turn * kind.wheel_base / 2.0};
  const double largest = std::max(std::abs(speeds.left), std::abs(speeds.right));
  if (largest > kind.max_wheel_speed) {
    const double scale = kind.max_wheel_speed / largest;
    speeds.left *= scale;
    speeds.right *= scale;
  }
  return speeds;
}

double apply_drive(b2Body& body, const RobotKind& kind, DriveCommand command, double dt,
                   DriveState& state) {
  const WheelSpeeds wanted = wheel_speeds(kind, command);
  const b2Vec2 forward = body.GetWorldVector(b2Vec2(1.0f, 0.0f));
  const b2Vec2 left_dir = body.GetWorldVector(b2Vec2(0.0f, 1.0f));
  const b2Vec2 centre = body.GetWorldCenter();
  const float half_base = static_cast<float>(kind.wheel_base / 2.0);
  const double wheel_mass = kind.mass / 2.0;  // kg carried by each wheel

  const double gain = wheel_mass / kWheelLoopTime;                     // N per m/s
  const double integral_gain = gain / kWheelIntegralTime;              // N per m
  const double integral_limit = kind.max_wheel_force / integral_gain;  // anti-windup
  const auto wheel_force = [&](b2Vec2 point, double target, double& integral) {
    const double speed = b2Dot(body.GetLinearVelocityFromWorldPoint(point), forward);
    const double error = target - speed;
    integral = std::clamp(integral + error * dt, -integral_limit, integral_limit);
    const double force = gain * error + integral_gain * integral;
    return std::clamp(force, -kind.max_wheel_force, kind.max_wheel_force);
  };
  const b2Vec2 left_wheel = centre + half_base * left_dir;
  const b2Vec2 right_wheel = centre - half_base * left_dir;
  const double left_force = wheel_force(left_wheel, wanted.left, state.left_integral);
  const double right_force = wheel_force(right_wheel, wanted.right, state.right_integral);
  body.ApplyForce(static_cast<float>(left_force) * forward, left_wheel, true);
  body.ApplyForce(static_cast<float>(right_force) * forward, right_wheel, true);

  // Tyres resist sliding sideways up to their grip; beyond it the robot skids.
  const double lateral_speed = b2Dot(body.GetLinearVelocity(), left_dir);
  const double grip =
      std::clamp(-kind.mass * lateral_speed / dt, -kind.lateral_grip, kind.lateral_grip);
  body.ApplyForceToCenter(static_cast<float>(grip) * left_dir, true);
  return left_force + right_force;
}

}  // namespace cobuild::physics::box2d
