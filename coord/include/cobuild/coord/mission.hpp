#pragma once
// Task model of the paper's section III.A: capabilities, robot counts, hard and soft dependencies.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cobuild/coord/types.hpp"

namespace cobuild::coord {

enum class TaskKind : std::uint8_t {
  find,  // locate an object; the result is its estimated position
  push,  // push an object into its slot of the construction site
};

std::string_view task_kind_name(TaskKind kind);

struct Task {
  TaskId id = kNone;
  std::string name;
  TaskKind kind = TaskKind::find;
  ObjectId object = kNone;
  std::vector<TaskId> hard_deps;  // cannot start before these are completed
  std::vector<TaskId> soft_deps;  // may start, cannot complete before these are completed
  CapabilitySet required_caps;
  int required_robots = 1;
};

struct RobotSpec {
  RobotId id = kNone;
  CapabilitySet caps;
};

// tasks[i].id == i.
struct Mission {
  std::vector<Task> tasks;
  // The capability names tasks and team refer to: Capability{i} is capability_names[i]. Unique
  // and non-empty. A mission that declares none has the paper's four (kPaperCapabilityNames).
  std::vector<std::string> capability_names = paper_capability_names();

  // The capability called `name`, if the mission declares it.
  std::optional<Capability> capability(std::string_view name) const {
    return find_capability(capability_names, name);
  }
  // "blob_finder,sonar" with this mission's names.
  std::string capability_list(const CapabilitySet& set) const {
    return coord::capability_list(set, capability_names);
  }
};

struct MissionIssue {
  TaskId task = kNone;
  std::string field;    // "hard_deps", "required_caps", ...
  std::string message;  // what is wrong and what was expected
};

// Capability names unique and non-empty, every capability of the tasks and the team declared, ids
// dense and in order, dependencies known and acyclic (hard and soft together), counts positive,
// and every task doable by the team (enough robots with the capabilities).
std::vector<MissionIssue> validate_mission(const Mission& mission, std::span<const RobotSpec> team);

// Whether `live` robots can still finish every task not in `done` (done[i] for task i).
bool mission_feasible(const Mission& mission, std::span<const RobotSpec> live,
                      const std::vector<bool>& done);

// Number of robots of `team` whose capabilities cover the task's.
int capable_robot_count(const Task& task, std::span<const RobotSpec> team);

}  // namespace cobuild::coord
