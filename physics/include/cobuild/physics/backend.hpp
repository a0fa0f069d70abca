#pragma once
// One interface for every world backend (kinematic, box2d). The run loop senses, lets the agents
// decide, then acts; backends never see messages or agents.
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "cobuild/coord/body.hpp"
#include "cobuild/coord/mission.hpp"
#include "cobuild/physics/step_profile.hpp"
#include "cobuild/physics/world_model.hpp"

namespace cobuild::physics {

struct SonarReading {
  double angle = 0.0;  // rad, in the robot frame
  double range = 0.0;  // m, as measured (noise, dropouts)
  bool hit = false;    // echo below max range
};

struct BlobDetection {
  int channel = 0;       // a block kind's blob channel (BlockKindSpec), or kRobotBlobChannel
  int left = 0;          // px
  int right = 0;         // px
  int center = 0;        // px
  double range = 0.0;    // m
  double bearing = 0.0;  // rad, robot frame
};

struct RobotSnapshot {
  RobotId id = coord::kNone;
  Pose2 pose;
  bool alive = true;
  coord::TaskId task = coord::kNone;
  coord::BodyTaskState task_state = coord::BodyTaskState::idle;
  std::vector<SonarReading> sonar;
  std::vector<BlobDetection> blobs;
};

struct BlockSnapshot {
  ObjectId id = coord::kNone;
  Pose2 pose;
  bool placed = false;
  bool found = false;  // some robot has found it
};

struct WorldSnapshot {
  double time = 0.0;                  // s, simulated
  std::vector<RobotSnapshot> robots;  // id order
  std::vector<BlockSnapshot> blocks;  // id order
};

// Receives snapshots sampled inside one act(), for smooth video.
class SubstepSink {
 public:
  virtual ~SubstepSink() = default;
  virtual double sample_period() const = 0;  // s, simulated time between samples
  virtual void on_substep(const WorldSnapshot& snapshot) = 0;
};

// A push whose block moved during the last act(), with the robots that pushed it (id order).
// The run loop checks from it that a push only progresses with enough synchronised live members.
struct PushProgress {
  coord::TaskId task = coord::kNone;
  std::vector<RobotId> pushers;
};

class WorldBackend {
 public:
  virtual ~WorldBackend() = default;
  virtual std::string_view name() const = 0;
  // Step 3: what robot `robot` can know now. Only called for live robots.
  virtual coord::BodyReport sense(RobotId robot, int step) = 0;
  // The same report written into `report`, whose lists' storage a backend may reuse (the run
  // loop passes one report robot after robot).
  virtual void sense_into(RobotId robot, int step, coord::BodyReport& report) {
    report = sense(robot, step);
  }
  // Step 5: advance one coordination step. commands[i] is robot i's (ignored when crashed).
  virtual void act(std::span<const coord::Command> commands, SubstepSink* sink) = 0;
  // Step 1: crash-stop; the body stays in the world as an obstacle.
  virtual void crash(RobotId robot) = 0;
  virtual WorldSnapshot snapshot() const = 0;
  // Physical truth for metrics and invariants: done[t] when task t's goal holds in the world.
  virtual std::vector<bool> tasks_done() const = 0;
  // Pushes that progressed in the last act(), task id order; none when the backend cannot tell.
  virtual std::vector<PushProgress> last_push_progress() const { return {}; }
  // m, travelled by all robots so far; negative when the backend does not count it (the run loop
  // then sums the step-to-step displacement of the snapshots).
  virtual double distance_travelled() const { return -1.0; }
  // From now on sense-inside-act, controllers and physics add their time to `profile` (the
  // scaling benchmark's); null, the default: no clock is read.
  void set_profile(StepProfile* profile) { profile_ = profile; }

 protected:
  StepProfile* profile_ = nullptr;
};

std::unique_ptr<WorldBackend> make_kinematic_backend(const WorldModel& world,
                                                     const coord::Mission& mission,
                                                     std::uint64_t seed);

// Returns nullptr when cobuild was built without the box2d backend.
std::unique_ptr<WorldBackend> make_box2d_backend(const WorldModel& world,
                                                 const coord::Mission& mission, std::uint64_t seed);

}  // namespace cobuild::physics
