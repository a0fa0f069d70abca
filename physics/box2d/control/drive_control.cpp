#include "drive_control.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cobuild::physics::box2d {

double max_turn_rate(const RobotKind& kind) {
  return 2.0 * kind.max_wheel_speed / kind.wheel_base;
}

namespace control {
namespace {

constexpr double kAheadBearing = 1.0;   // rad, echoes within this of the heading bend the path
constexpr double kStraightAhead = 0.6;  // rad, echoes within this slow it down
constexpr double kAvoidTurnGain = 2.0;  // rad/s of turn per unit of closeness
constexpr double kSlowestAvoid = 0.15;  // fraction of the speed kept however close the echo
constexpr double kFewTurns = 16.0;

double clamp_turn(double turn, const RobotKind& kind) {
  return std::clamp(turn, -max_turn_rate(kind), max_turn_rate(kind));
}

}  // namespace

double wrap_angle(double a) {
  // A few turns are taken off one at a time (bit for bit as the controllers always have), any
  // more at once: bounded work for any angle.
  constexpr double kTurn = 2.0 * std::numbers::pi;
  if (std::abs(a) > kFewTurns * kTurn) a = std::remainder(a, kTurn);
  while (a > std::numbers::pi)
    a -= kTurn;
  while (a < -std::numbers::pi)
    a += kTurn;
  return a;
}

DriveCommand steer_to(Pose2 pose, const RobotKind& kind, Vec2 target, double speed,
                      const DriveParams& params) {
  const double error = wrap_angle(std::atan2(target.y - pose.y, target.x - pose.x) - pose.theta);
  const double align = std::max(0.0, std::cos(error));
  DriveCommand command;
  command.forward = speed * align * align * align;
  command.turn = clamp_turn(params.heading_gain * error, kind);
  return command;
}

DriveCommand face(Pose2 pose, const RobotKind& kind, double direction, const DriveParams& params) {
  const double error = wrap_angle(direction - pose.theta);
  return DriveCommand{0.0, clamp_turn(params.heading_gain * error, kind)};
}

void bend_from_echoes(const std::vector<SonarReading>& sonar, const RobotKind& kind,
                      const NavigationParams& params, DriveCommand& command) {
  double push_turn = 0.0;
  double slow = 1.0;
  for (const SonarReading& reading : sonar) {
    if (!reading.hit || std::abs(reading.angle) > kAheadBearing ||
        reading.range >= params.avoid_range)
      continue;
    const double closeness = (params.avoid_range - reading.range) / params.avoid_range;
    push_turn += (reading.angle >= 0.0 ? -1.0 : 1.0) * closeness * kAvoidTurnGain;
    if (std::abs(reading.angle) < kStraightAhead) slow = std::min(slow, 1.0 - closeness);
  }
  command.forward *= std::max(kSlowestAvoid, slow);
  command.turn = clamp_turn(command.turn + push_turn, kind);
}

DriveCommand away_from_echoes(const std::vector<SonarReading>& sonar, const RobotKind& kind,
                              const BehaviourParams& params) {
  const KeepClearParams& keep = params.keep_clear;
  double away_x = 0.0;
  double away_y = 0.0;
  for (const SonarReading& reading : sonar) {
    if (!reading.hit || reading.range > keep.range) continue;
    const double weight = (keep.range - reading.range) / keep.range;
    away_x -= weight * std::cos(reading.angle);
    away_y -= weight * std::sin(reading.angle);
  }
  if (std::hypot(away_x, away_y) < keep.least_push) return DriveCommand{};
  // Robot frame: drive forwards or backwards, whichever is closer to `away`, turning towards it.
  const double bearing = std::atan2(away_y, away_x);
  const bool forwards = std::cos(bearing) >= 0.0;
  const double turn_error = forwards ? bearing : wrap_angle(bearing - std::numbers::pi);
  const double speed = keep.speed * kind.max_wheel_speed * std::abs(std::cos(bearing));
  return DriveCommand{forwards ? speed : -speed,
                      clamp_turn(params.drive.heading_gain * turn_error, kind)};
}

}  // namespace control
}  // namespace cobuild::physics::box2d
