#pragma once
// Which other robots this robot believes crashed, and where their bodies lie, from nothing but
// what it hears and senses. Crashed: its agent says the robot fell silent while it executed a
// task (coord::Command::silent); a robot heard again is alive. (A robot that crashed idle is not
// told apart from a live one standing still: it is an obstacle the sonar sees.) Where a body lies:
// where the camera (averaged) or the bumper last sensed it, else its last heartbeat's pose; lost
// when the camera looks there and sees nothing (others shoved it), until sensed again.
#include <vector>

#include "cobuild/coord/body.hpp"
#include "cobuild/physics/behaviour_params.hpp"

namespace cobuild::physics::box2d::control {

using coord::Vec2;

// What this robot knows of one other robot's body.
struct WatchedRobot {
  bool crashed = false;
  bool lost = false;           // crashed, but not where it was believed (looked for, not seen)
  double crashed_since = 0.0;  // s, since when it is believed crashed
  Vec2 heartbeat_at;           // m, where its last heartbeat put it (news of its silence)
  bool seen = false;           // the camera or the bumper has sensed it
  Vec2 seen_at;                // m, where it was last sensed
  double seen_time = 0.0;      // s
  Vec2 still_at;               // m, the mean of its sightings since it stands where it does
  int still_sightings = 0;     // sightings averaged into still_at (a touch counts as many)
  int heard_ago = -1;          // steps since its agent last heard it (-1 never)
};

class CrashBelief {
 public:
  // A new command from the robot's agent at `time`: who was heard, who fell silent.
  void hear(const coord::Command& command, double time);
  // The camera sees robot `id` at `time`, its centre estimated at `at`.
  void see(coord::RobotId id, Vec2 at, double time, const PerceptionParams& params);
  // The bumper touches robot `id` at `time`, its centre thus at `at` (no noise to average out).
  void touch(coord::RobotId id, Vec2 at, double time);
  // The camera looked where the body of `id` was believed to lie and saw nothing there: it was
  // moved; where it lies now is unknown until it is sensed again.
  void lost(coord::RobotId id);

  bool crashed(coord::RobotId id) const;
  // Believed crashed, and where it lies is known.
  bool located(coord::RobotId id) const;
  // Sensed at `time` or later.
  bool seen_since(coord::RobotId id, double time) const;
  // Where the body of `id` is believed to lie (meaningful for a located one).
  Vec2 where(coord::RobotId id) const;
  // The robots believed crashed whose bodies are located, in id order.
  const std::vector<coord::RobotId>& crashed_robots() const { return crashed_ids_; }

 private:
  WatchedRobot& watched(coord::RobotId id);
  const WatchedRobot* find(coord::RobotId id) const;
  void set_crashed(coord::RobotId id, bool crashed, double time);
  void set_lost(coord::RobotId id, bool lost);
  void list(coord::RobotId id);  // keeps crashed_ids_ in step with the robot's flags

  std::vector<WatchedRobot> robots_;  // by id
  std::vector<coord::RobotId> crashed_ids_;
};

}  // namespace cobuild::physics::box2d::control
