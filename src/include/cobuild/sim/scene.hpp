#pragma once
// A scene file (TOML) loaded and validated: the world, the mission, the team and the run setup.
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "cobuild/coord/agent.hpp"
#include "cobuild/coord/mission.hpp"
#include "cobuild/physics/world_model.hpp"
#include "cobuild/sim/faults.hpp"
#include "cobuild/sim/radio.hpp"

namespace cobuild::sim {

struct RunLimits {
  int max_steps = 200;  // the paper's runs end at 200 steps
};

// Lines of the run-setup values in the scene file (0: not in the file), for the errors that only
// setting up a run from them and the flags can find.
struct SetupLines {
  int failures = 0;
  int fail_step = 0;
  int max_steps = 0;
  // The override ("--set faults.fail_step=90") that gave the value instead of the file, if any.
  std::string failures_flag;
  std::string fail_step_flag;
  std::string max_steps_flag;
};

struct Scene {
  std::string path;
  std::string name;
  physics::WorldModel world;
  coord::Mission mission;
  std::vector<coord::RobotSpec> team;  // team[i].id == i, caps as world.robots[i].caps
  coord::AgentParams agent;
  RadioParams radio;
  FaultParams faults;
  RunLimits limits;
  SetupLines lines;
};

// One clear error: "FILE:LINE: FIELD: what was wrong, what was expected".
class SceneError : public std::runtime_error {
 public:
  SceneError(std::string file, int line, std::string field, std::string message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
};

// Throws SceneError on the first problem found.
Scene load_scene(const std::string& path);
Scene parse_scene(const std::string& text, const std::string& path_for_errors);
// The same with command-line overrides applied to the parsed TOML before it is read (see
// cobuild/sim/scene_overrides.hpp; load_scene_with blames the override an error comes from).
struct SceneOverride;
Scene load_scene(const std::string& path, std::span<const SceneOverride> overrides);
Scene parse_scene(const std::string& text, const std::string& path_for_errors,
                  std::span<const SceneOverride> overrides);

}  // namespace cobuild::sim
