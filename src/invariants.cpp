#include "cobuild/sim/invariants.hpp"

#include <algorithm>
#include <string>

namespace cobuild::sim {
namespace {

std::string task_label(const coord::Mission& mission, coord::TaskId task) {
  std::string out = "task " + std::to_string(task);
  if (task >= 0 && task < static_cast<int>(mission.tasks.size())) {
    out += " (" + mission.tasks[task].name + ")";
  }
  return out;
}

}  // namespace

InvariantChecker::InvariantChecker(const coord::Mission& mission)
    : mission_(&mission), completions_(mission.tasks.size(), 0) {}

std::vector<InvariantViolation> InvariantChecker::check(const StepFacts& facts) {
  const coord::Mission& mission = *mission_;
  const int tasks = static_cast<int>(mission.tasks.size());
  std::vector<InvariantViolation> out;
  auto report = [&](std::vector<coord::RobotId> robots, std::string what) {
    out.push_back({facts.step, std::move(robots), std::move(what)});
  };
  auto done_before = [&](coord::TaskId t) {
    return t >= 0 && t < static_cast<int>(facts.done_before.size()) && facts.done_before[t];
  };
  auto done_after = [&](coord::TaskId t) {
    return t >= 0 && t < static_cast<int>(facts.done_after.size()) && facts.done_after[t];
  };

  // Roles: one of auctioneer / leader / member, and execution only in the role of that task.
  for (std::size_t i = 0; i < facts.agents.size(); ++i) {
    if (i < facts.alive.size() && !facts.alive[i]) continue;
    const coord::AgentState& agent = facts.agents[i];
    const auto robot = static_cast<coord::RobotId>(i);
    const bool has_role = agent.role != coord::Role::idle;
    if (has_role && agent.role_task == coord::kNone) {
      report({robot},
             std::string("robot is ") + std::string(coord::role_name(agent.role)) + " of no task");
    }
    if (agent.executing == coord::kNone) continue;
    const bool executor_role =
        agent.role == coord::Role::leader || agent.role == coord::Role::member;
    if (!executor_role) {
      report({robot},
             "robot executes " + task_label(mission, agent.executing) + " while " +
                 std::string(coord::role_name(agent.role)) +
                 (agent.role_task != coord::kNone ? " of " + task_label(mission, agent.role_task)
                                                  : std::string()) +
                 " (two roles at once or none)");
    } else if (agent.role_task != agent.executing) {
      report({robot}, "robot executes " + task_label(mission, agent.executing) + " while " +
                          std::string(coord::role_name(agent.role)) + " of " +
                          task_label(mission, agent.role_task));
    }
  }

  // Hard dependencies: nobody executes a task whose hard dependencies are not physically done.
  for (coord::TaskId t = 0; t < tasks; ++t) {
    std::vector<coord::RobotId> executors;
    for (std::size_t i = 0; i < facts.commands.size(); ++i) {
      if (i < facts.alive.size() && !facts.alive[i]) continue;
      if (facts.commands[i].task == t) executors.push_back(static_cast<coord::RobotId>(i));
    }
    if (executors.empty()) continue;
    for (coord::TaskId dep : mission.tasks[t].hard_deps) {
      if (!done_before(dep)) {
        report(executors, task_label(mission, t) + " started before its hard dependency " +
                              task_label(mission, dep) + " was done");
      }
    }
  }

  // Completions: soft dependencies first, and only once.
  for (coord::TaskId t = 0; t < tasks; ++t) {
    if (!done_after(t) || done_before(t)) continue;
    ++completions_[t];
    for (coord::TaskId dep : mission.tasks[t].soft_deps) {
      if (!done_after(dep)) {
        report({}, task_label(mission, t) + " completed before its soft dependency " +
                       task_label(mission, dep));
      }
    }
    if (completions_[t] > 1) {
      report({},
             task_label(mission, t) + " completed " + std::to_string(completions_[t]) + " times");
    }
  }

  // Pushes progress only with enough synchronised live members, and only members push.
  for (const physics::PushProgress& push : facts.pushes) {
    if (push.task < 0 || push.task >= tasks) {
      report(push.pushers, "progress reported for unknown task " + std::to_string(push.task));
      continue;
    }
    int synchronised = 0;
    std::vector<coord::RobotId> unsynchronised;
    for (coord::RobotId robot : push.pushers) {
      const bool live =
          robot >= 0 && robot < static_cast<int>(facts.alive.size()) && facts.alive[robot];
      const bool enabled = robot >= 0 && robot < static_cast<int>(facts.commands.size()) &&
                           facts.commands[robot].task == push.task &&
                           facts.commands[robot].push_enabled;
      if (live && enabled) {
        ++synchronised;
      } else {
        unsynchronised.push_back(robot);
      }
    }
    if (!unsynchronised.empty()) {
      report(unsynchronised, task_label(mission, push.task) +
                                 " pushed by robots that are crashed or not synchronised on it");
    }
    const int required = mission.tasks[push.task].required_robots;
    if (synchronised < required) {
      report(push.pushers, task_label(mission, push.task) + " progressed with " +
                               std::to_string(synchronised) + " synchronised live members, " +
                               std::to_string(required) + " required");
    }
  }

  if (facts.receptions != facts.delivered + facts.lost) {
    report({}, "medium: " + std::to_string(facts.receptions) + " receptions but " +
                   std::to_string(facts.delivered) + " delivered + " + std::to_string(facts.lost) +
                   " lost");
  }
  return out;
}

}  // namespace cobuild::sim
