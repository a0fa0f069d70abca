#pragma once
// Navigation on the robot's own map: follow a planned path, bend away from forward sonar echoes,
// and get out of jams (no progress for a while: reverse with a random turn, plan again with the
// robots close by as obstacles). A state machine over Navigation; it sees the robot's own pose
// and sonar, and asks its ControlPort for paths and sonar firings.
#include <cstdint>
#include <optional>
#include <vector>

#include "cobuild/coord/random.hpp"
#include "drive_control.hpp"

namespace cobuild::physics::box2d::control {

struct Navigation {
  bool active = false;
  Vec2 goal;
  std::vector<Vec2> path;
  std::size_t next = 0;
  double best_distance = 0.0;   // m, closest to the goal since the last progress
  double best_time = 0.0;       // s, when that was
  double backoff_until = -1.0;  // s, reversing out of a jam until then
  double backoff_turn = 0.0;    // rad/s while reversing
  int jams = 0;
  std::vector<Vec2> standing;  // m, robots standing still the path was planned around
};

// What a controller may ask of its own robot and its map (the world side implements it).
class ControlPort {
 public:
  virtual ~ControlPort() = default;
  // A path from `from` to `goal` on the robot's map; with the robots close by as obstacles
  // (`with_robots`, after a jam) and around the robots standing at `standing` (m); none if
  // the map has no way.
  virtual std::optional<std::vector<Vec2>> plan_path(Vec2 from, Vec2 goal, bool with_robots,
                                                     const std::vector<Vec2>& standing) = 0;
  // Fires the forward transducers (within a radian of the heading) now.
  virtual std::vector<SonarReading> fire_front_sonar() = 0;
  // Fires the whole sonar ring now.
  virtual std::vector<SonarReading> fire_sonar_ring() = 0;
};

// The robot's own state the navigator reads and keeps.
struct NavigationSelf {
  Pose2 pose;  // m, rad: its localisation estimate
  const RobotKind& kind;
  std::vector<SonarReading>& sonar;  // its latest readings
  double& next_sonar;                // s, when its transducers fire next
  coord::Rng& rng;                   // its own random stream (jam recovery)
};

// One physics step towards `goal`: the drive command in `out`. Replans when the goal moves, after
// a jam, or when the robots standing to plan around change (one more or fewer, or one moved by
// as much as the goal must to be planned anew). True once within `tolerance` (m) of the goal.
bool navigate(Navigation& nav, NavigationSelf& self, ControlPort& port,
              const BehaviourParams& params, double time, Vec2 goal, double tolerance,
              const std::vector<Vec2>& standing, DriveCommand& out);

// Whether the robots standing at `now` differ from those at `then` (in any order): one more or
// fewer, or one not within `moved` (m) of any of the others.
bool standing_changed(const std::vector<Vec2>& then, const std::vector<Vec2>& now, double moved);

// Forgets the path (a new goal follows); a robot that jammed keeps planning around robots once.
void reset_navigation(Navigation& nav);

}  // namespace cobuild::physics::box2d::control
