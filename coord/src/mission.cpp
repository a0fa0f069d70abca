// Task model checks of the paper's section III.A: declared capabilities, dense ids, known and
// acyclic dependencies, positive robot counts, and a team that can do every task.
#include "cobuild/coord/mission.hpp"

#include <string>

namespace cobuild::coord {
namespace {

bool known_task(const Mission& mission, TaskId id) {
  return id >= 0 && id < static_cast<TaskId>(mission.tasks.size());
}

// Depth-first search over hard and soft dependencies together: a soft cycle deadlocks completion
// just as a hard one deadlocks starting. Returns a task on a cycle, or kNone.
TaskId find_cycle(const Mission& mission) {
  const std::size_t n = mission.tasks.size();
  std::vector<int> mark(n, 0);  // 0 unvisited, 1 on the stack, 2 done
  struct Frame {
    TaskId task;
    std::size_t next;
  };
  for (std::size_t root = 0; root < n; ++root) {
    if (mark[root] != 0) continue;
    std::vector<Frame> stack{{static_cast<TaskId>(root), 0}};
    mark[root] = 1;
    while (!stack.empty()) {
      Frame& top = stack.back();
      const Task& task = mission.tasks[static_cast<std::size_t>(top.task)];
      const std::size_t hard = task.hard_deps.size();
      if (top.next >= hard + task.soft_deps.size()) {
        mark[static_cast<std::size_t>(top.task)] = 2;
        stack.pop_back();
        continue;
      }
      const TaskId dep =
          top.next < hard ? task.hard_deps[top.next] : task.soft_deps[top.next - hard];
      ++top.next;
      if (!known_task(mission, dep)) continue;
      const auto d = static_cast<std::size_t>(dep);
      if (mark[d] == 1) return dep;
      if (mark[d] == 0) {
        mark[d] = 1;
        stack.push_back({dep, 0});
      }
    }
  }
  return kNone;
}

}  // namespace

int capable_robot_count(const Task& task, std::span<const RobotSpec> team) {
  int n = 0;
  for (const auto& robot : team)
    n += robot.caps.covers(task.required_caps) ? 1 : 0;
  return n;
}

std::vector<MissionIssue> validate_mission(const Mission& mission,
                                           std::span<const RobotSpec> team) {
  std::vector<MissionIssue> issues;
  const auto& names = mission.capability_names;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i].empty()) {
      issues.push_back(
          {kNone, "capability_names", "capability " + std::to_string(i) + " has an empty name"});
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (names[j] == names[i]) {
        issues.push_back({kNone, "capability_names",
                          "capability '" + names[i] + "' is declared twice (capabilities " +
                              std::to_string(j) + " and " + std::to_string(i) + ")"});
        break;
      }
    }
  }
  const auto declared = static_cast<int>(names.size());
  for (const RobotSpec& robot : team) {
    if (robot.caps.end_index() > declared) {
      issues.push_back({kNone, "team",
                        "robot " + std::to_string(robot.id) + " has capability " +
                            std::to_string(robot.caps.end_index() - 1) + " but the mission " +
                            "declares only " + std::to_string(declared) + " capabilities"});
    }
  }
  for (std::size_t i = 0; i < mission.tasks.size(); ++i) {
    const Task& task = mission.tasks[i];
    if (task.id != static_cast<TaskId>(i)) {
      issues.push_back({task.id, "id",
                        "task ids must be dense and in order: expected " + std::to_string(i) +
                            ", got " + std::to_string(task.id)});
    }
    for (const auto* deps : {&task.hard_deps, &task.soft_deps}) {
      const char* field = deps == &task.hard_deps ? "hard_deps" : "soft_deps";
      for (TaskId dep : *deps) {
        if (!known_task(mission, dep)) {
          issues.push_back({task.id, field, "unknown dependency id " + std::to_string(dep)});
        } else if (dep == task.id) {
          issues.push_back({task.id, field, "a task cannot depend on itself"});
        }
      }
    }
    if (task.required_caps.end_index() > declared) {
      issues.push_back(
          {task.id, "required_caps",
           "requires capability " + std::to_string(task.required_caps.end_index() - 1) +
               " but the mission declares only " + std::to_string(declared) + " capabilities"});
    }
    if (task.required_robots < 1) {
      issues.push_back(
          {task.id, "required_robots",
           "expected a positive robot count, got " + std::to_string(task.required_robots)});
      continue;
    }
    const int capable = capable_robot_count(task, team);
    if (capable == 0) {
      issues.push_back({task.id, "required_caps",
                        "no robot of the team has the capabilities {" +
                            mission.capability_list(task.required_caps) + "}"});
    } else if (capable < task.required_robots) {
      issues.push_back({task.id, "required_robots",
                        "needs " + std::to_string(task.required_robots) + " robots with {" +
                            mission.capability_list(task.required_caps) + "} but the team has " +
                            std::to_string(capable)});
    }
  }
  const TaskId on_cycle = find_cycle(mission);
  if (on_cycle != kNone) {
    issues.push_back({on_cycle, "hard_deps",
                      "dependency cycle (hard and soft dependencies together) through task " +
                          std::to_string(on_cycle)});
  }
  return issues;
}

bool mission_feasible(const Mission& mission, std::span<const RobotSpec> live,
                      const std::vector<bool>& done) {
  for (std::size_t i = 0; i < mission.tasks.size(); ++i) {
    if (i < done.size() && done[i]) continue;
    const Task& task = mission.tasks[i];
    if (capable_robot_count(task, live) < task.required_robots) return false;
  }
  return true;
}

}  // namespace cobuild::coord
