#pragma once
// Steering a differential-drive robot from its own pose and sonar: no world, no Box2D. The world
// side turns the command into wheel forces (box2d/drive.hpp).
#include <vector>

#include "cobuild/physics/backend.hpp"
#include "cobuild/physics/behaviour_params.hpp"
#include "cobuild/physics/world_model.hpp"

namespace cobuild::physics::box2d {

struct DriveCommand {
  double forward = 0.0;  // m/s, wanted speed of the axle centre
  double turn = 0.0;     // rad/s, wanted yaw rate
};

// Largest yaw rate the wheels allow.
double max_turn_rate(const RobotKind& kind);  // rad/s

namespace control {

double wrap_angle(double a);  // rad, into [-pi, pi]

// Turn towards `target` and drive at up to `speed` (m/s), slowing for large heading errors.
DriveCommand steer_to(Pose2 pose, const RobotKind& kind, Vec2 target, double speed,
                      const DriveParams& params);
// Turn on the spot to `direction` (rad).
DriveCommand face(Pose2 pose, const RobotKind& kind, double direction, const DriveParams& params);

// Bends `command` away from forward echoes closer than the avoid range, and slows it for those
// straight ahead.
void bend_from_echoes(const std::vector<SonarReading>& sonar, const RobotKind& kind,
                      const NavigationParams& params, DriveCommand& command);

// An idle robot's drive away from echoes closer than the keep-clear range (forwards or
// backwards, whichever is nearer the way out); standing still when nothing is close.
DriveCommand away_from_echoes(const std::vector<SonarReading>& sonar, const RobotKind& kind,
                              const BehaviourParams& params);

}  // namespace control
}  // namespace cobuild::physics::box2d
