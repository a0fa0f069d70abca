#include "cobuild/sim/invariants.hpp"

#include <algorithm>
#include <string>

namespace cobuild::sim {
namespace {

// Episode keys: the invariant's position in this list.
enum Kind : int {
  kTwoLeaders,
  kTwoCoalitions,
  kCrashedLeader,
  kFalseCompletion,
  kExecutionRole,
  kCapability,
  kHardDependency,
};

std::string task_label(const coord::Mission& mission, coord::TaskId task) {
  std::string out = "task " + std::to_string(task);
  if (task >= 0 && task < static_cast<int>(mission.tasks.size())) {
    out += " (" + mission.tasks[task].name + ")";
  }
  return out;
}

bool flag(std::span<const bool> flags, int i) {
  return i >= 0 && i < static_cast<int>(flags.size()) && flags[i];
}

// A message that tells its receiver the sender leads `task`.
bool leads_in(const coord::Message& m, coord::TaskId task) {
  using coord::MessageType;
  const bool kind = m.type == MessageType::execution || m.type == MessageType::sync ||
                    m.type == MessageType::max_cost;
  return kind && m.task == task && m.leader == m.sender;
}

}  // namespace

InvariantBounds invariant_bounds(const coord::AgentParams& params) {
  const bool adaptive =
      params.variant == coord::ProtocolVariant::robust && params.robust.adaptive_timeouts;
  auto adapted = [&](int steps) {
    return adaptive ? std::max(steps, params.robust.max_adaptive_steps + 1) : steps;
  };
  InvariantBounds out;
  out.two_leaders = adapted(params.execution_timeout) + adapted(params.auction_duration);
  out.two_coalitions = params.offer_validity +
                       std::max(adapted(params.member_timeout), adapted(params.leader_countdown)) +
                       2;
  out.crashed_leader = adapted(params.coalition_countdown) + 3;
  return out;
}

InvariantBounds invariant_bounds(const coord::AgentParams& params, int oldest_delivery) {
  InvariantBounds bounds = invariant_bounds(params);
  const int late = std::max(0, oldest_delivery - 1);
  bounds.two_coalitions += late;  // the member's last update in flight
  // The leader's last sync in flight, and a leader query's round trip (two deliveries).
  bounds.crashed_leader += 3 * late;
  return bounds;
}

int oldest_delivery(int max_delay, double duplicate) {
  const int delay = std::max(1, max_delay);
  return duplicate > 0.0 ? 2 * delay : delay;
}

InvariantChecker::InvariantChecker(const coord::Mission& mission,
                                   std::span<const coord::RobotSpec> team,
                                   const coord::AgentParams& params, int oldest_delivery)
    : mission_(mission),
      team_(team.begin(), team.end()),
      bounds_(invariant_bounds(params, oldest_delivery)),
      completions_(mission.tasks.size(), 0) {}

InvariantChecker::Episode& InvariantChecker::advance(const Key& key, int step, bool counts) {
  Episode& e = episodes_[key];
  if (e.last != step - 1 || e.last == 0) e = Episode{step, step, 0, false};
  e.last = step;
  if (counts) ++e.count;
  return e;
}

std::vector<InvariantViolation> InvariantChecker::check(const StepFacts& facts) {
  const coord::Mission& mission = mission_;
  const int tasks = static_cast<int>(mission.tasks.size());
  const int robots = static_cast<int>(facts.agents.size());
  const int step = facts.step;
  std::vector<InvariantViolation> out;
  auto report = [&](std::string_view invariant, std::vector<coord::RobotId> ids, std::string what) {
    out.push_back({step, std::move(ids), std::string(invariant), std::move(what)});
  };
  auto live = [&](coord::RobotId r) {
    return r >= 0 && r < robots && (facts.alive.empty() || flag(facts.alive, r));
  };
  auto done_before = [&](coord::TaskId t) { return flag(facts.done_before, t); };
  auto done_after = [&](coord::TaskId t) { return flag(facts.done_after, t); };
  auto valid_task = [&](coord::TaskId t) { return t >= 0 && t < tasks; };
  auto command_task = [&](coord::RobotId r) {
    return r < static_cast<int>(facts.commands.size()) ? facts.commands[r].task : coord::kNone;
  };
  // Reports an episode once, when `e` first breaks its bound.
  auto once = [&](Episode& e, int bound) {
    if (e.reported || e.count <= bound) return false;
    e.reported = true;
    return true;
  };

  // Live leaders and live executors (by their commands) per task, id order; their lists keep
  // their storage from step to step.
  std::vector<std::vector<coord::RobotId>>& leaders = scratch_.leaders;
  std::vector<std::vector<coord::RobotId>>& executors_of = scratch_.executors;
  for (auto* lists : {&leaders, &executors_of}) {
    lists->resize(static_cast<std::size_t>(tasks));
    for (std::vector<coord::RobotId>& list : *lists)
      list.clear();
  }
  for (coord::RobotId r = 0; r < robots; ++r) {
    if (!live(r)) continue;
    const coord::AgentState& a = facts.agents[r];
    if (a.role == coord::Role::leader && valid_task(a.role_task)) leaders[a.role_task].push_back(r);
    if (const coord::TaskId t = command_task(r); valid_task(t)) executors_of[t].push_back(r);
  }

  // two_leaders: a pair of live leaders of one task that has heard of each other.
  auto heard = [&](coord::RobotId receiver, coord::RobotId sender, coord::TaskId task) {
    for (const Reception& rx : facts.receptions) {
      if (!rx.delivered || rx.receiver != receiver) continue;
      if (rx.message < 0 || rx.message >= static_cast<int>(facts.messages.size())) continue;
      const coord::Message& m = facts.messages[rx.message];
      if (m.sender == sender && leads_in(m, task)) return true;
    }
    return false;
  };
  for (coord::TaskId t = 0; t < tasks; ++t) {
    const std::vector<coord::RobotId>& ids = leaders[t];
    for (std::size_t i = 0; i < ids.size(); ++i) {
      for (std::size_t j = i + 1; j < ids.size(); ++j) {
        const coord::RobotId a = ids[i], b = ids[j];
        const bool informed = heard(a, b, t) || heard(b, a, t);
        Episode& e = advance({kTwoLeaders, a, b, t}, step, informed);
        if (once(e, bounds_.two_leaders)) {
          report(invariant::two_leaders, {a, b},
                 "robots " + std::to_string(a) + " and " + std::to_string(b) + " both lead " +
                     task_label(mission, t) + " since step " + std::to_string(e.since) + " (" +
                     std::to_string(step - e.since + 1) + " steps), " + std::to_string(e.count) +
                     " of them after one heard the other lead it; bound " +
                     std::to_string(bounds_.two_leaders));
        }
      }
    }
  }

  // two_coalitions: a live robot listed by two live leaders' coalitions.
  {
    std::vector<std::vector<coord::RobotId>>& listed_by = scratch_.listed_by;  // robot -> leaders
    listed_by.resize(static_cast<std::size_t>(robots));
    for (std::vector<coord::RobotId>& by : listed_by)
      by.clear();
    std::vector<coord::RobotId>& coalition = scratch_.coalition;
    for (coord::TaskId t = 0; t < tasks; ++t) {
      for (coord::RobotId leader : leaders[t]) {
        coalition = facts.agents[leader].coalition;
        coalition.push_back(leader);
        std::sort(coalition.begin(), coalition.end());
        coalition.erase(std::unique(coalition.begin(), coalition.end()), coalition.end());
        for (coord::RobotId r : coalition) {
          if (live(r)) listed_by[r].push_back(leader);
        }
      }
    }
    for (coord::RobotId r = 0; r < robots; ++r) {
      std::vector<coord::RobotId>& by = listed_by[r];
      std::sort(by.begin(), by.end());
      for (std::size_t i = 0; i < by.size(); ++i) {
        for (std::size_t j = i + 1; j < by.size(); ++j) {
          const coord::RobotId l1 = by[i], l2 = by[j];
          Episode& e = advance({kTwoCoalitions, r, l1 * robots + l2, -1}, step);
          if (once(e, bounds_.two_coalitions)) {
            std::vector<coord::RobotId> ids{r, l1, l2};
            std::sort(ids.begin(), ids.end());
            ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
            report(invariant::two_coalitions, ids,
                   "robot " + std::to_string(r) + " is in the coalitions of leader " +
                       std::to_string(l1) + " (" + task_label(mission, facts.agents[l1].role_task) +
                       ") and leader " + std::to_string(l2) + " (" +
                       task_label(mission, facts.agents[l2].role_task) + ") since step " +
                       std::to_string(e.since) + " (" + std::to_string(e.count) +
                       " steps); bound " + std::to_string(bounds_.two_coalitions));
          }
        }
      }
    }
  }

  for (coord::RobotId r = 0; r < robots; ++r) {
    if (!live(r)) continue;
    const coord::AgentState& a = facts.agents[r];

    // member_follows_crashed_leader.
    if (a.role == coord::Role::member && a.leader >= 0 && a.leader < robots && !live(a.leader)) {
      Episode& e = advance({kCrashedLeader, r, a.leader, a.role_task}, step);
      if (once(e, bounds_.crashed_leader)) {
        report(invariant::member_follows_crashed_leader, {r},
               "robot " + std::to_string(r) + " is a member of " +
                   task_label(mission, a.role_task) + " under crashed leader " +
                   std::to_string(a.leader) + " since step " + std::to_string(e.since) + " (" +
                   std::to_string(e.count) + " steps); bound " +
                   std::to_string(bounds_.crashed_leader));
      }
    }

    // false_completion.
    for (coord::TaskId t = 0; t < tasks && t < static_cast<int>(a.tasks.size()); ++t) {
      if (a.tasks[t].status != coord::TaskStatus::completed) continue;
      if (done_before(t) || done_after(t)) continue;
      Episode& e = advance({kFalseCompletion, r, -1, t}, step);
      if (once(e, 0)) {
        report(invariant::false_completion, {r},
               "robot " + std::to_string(r) + " believes " + task_label(mission, t) +
                   " completed, which is not done in the world");
      }
    }

    // execution_role.
    const coord::TaskId executed = command_task(r);
    const bool executor = a.role == coord::Role::leader || a.role == coord::Role::member;
    std::string role_problem;
    if (a.role != coord::Role::idle && a.role_task == coord::kNone) {
      role_problem = "robot " + std::to_string(r) + " is " + std::string(coord::role_name(a.role)) +
                     " of no task";
    } else if (executed != coord::kNone && (!executor || a.role_task != executed)) {
      role_problem =
          "robot " + std::to_string(r) + " executes " + task_label(mission, executed) + " while " +
          std::string(coord::role_name(a.role)) +
          (a.role_task != coord::kNone ? " of " + task_label(mission, a.role_task) : std::string());
    }
    if (!role_problem.empty()) {
      Episode& e = advance({kExecutionRole, r, -1, -1}, step);
      if (once(e, 0)) report(invariant::execution_role, {r}, role_problem);
    }

    // capability.
    if (valid_task(executed)) {
      const coord::Task& task = mission.tasks[executed];
      const bool covered =
          r < static_cast<int>(team_.size()) && team_[r].caps.covers(task.required_caps);
      if (!covered) {
        Episode& e = advance({kCapability, r, -1, executed}, step);
        if (once(e, 0)) {
          report(invariant::capability, {r},
                 "robot " + std::to_string(r) + " executes " + task_label(mission, executed) +
                     " without the capabilities it requires");
        }
      }
    }
  }

  // hard_dependency: nobody executes a task whose hard dependencies are not physically done.
  for (coord::TaskId t = 0; t < tasks; ++t) {
    const std::vector<coord::RobotId>& executors = executors_of[t];
    if (executors.empty()) continue;
    std::string missing;
    for (coord::TaskId dep : mission.tasks[t].hard_deps) {
      if (done_before(dep)) continue;
      missing += (missing.empty() ? "" : ", ") + task_label(mission, dep);
    }
    if (missing.empty()) continue;
    Episode& e = advance({kHardDependency, -1, -1, t}, step);
    if (once(e, 0)) {
      report(
          invariant::hard_dependency, executors,
          task_label(mission, t) + " executed before its hard dependency " + missing + " was done");
    }
  }

  // Completions: soft dependencies first (every task kind), and only once.
  for (coord::TaskId t = 0; t < tasks; ++t) {
    if (!done_after(t) || done_before(t)) continue;
    ++completions_[t];
    for (coord::TaskId dep : mission.tasks[t].soft_deps) {
      if (!done_after(dep)) {
        report(invariant::soft_dependency, {},
               task_label(mission, t) + " completed before its soft dependency " +
                   task_label(mission, dep));
      }
    }
    if (completions_[t] > 1) {
      report(invariant::completed_twice, {},
             task_label(mission, t) + " completed " + std::to_string(completions_[t]) + " times");
    }
  }

  // Pushes progress only with enough synchronised live members, and only they push.
  for (const physics::PushProgress& push : facts.pushes) {
    if (!valid_task(push.task)) {
      report(invariant::push_without_sync, push.pushers,
             "progress reported for unknown task " + std::to_string(push.task));
      continue;
    }
    int synchronised = 0;
    std::vector<coord::RobotId> unsynchronised;
    for (coord::RobotId r : push.pushers) {
      const bool enabled = r >= 0 && r < static_cast<int>(facts.commands.size()) &&
                           facts.commands[r].task == push.task && facts.commands[r].push_enabled;
      if (live(r) && enabled) {
        ++synchronised;
      } else {
        unsynchronised.push_back(r);
      }
    }
    if (!unsynchronised.empty()) {
      report(invariant::push_without_sync, unsynchronised,
             task_label(mission, push.task) +
                 " pushed by robots that are crashed or not synchronised on it");
    }
    const int required = mission.tasks[push.task].required_robots;
    if (synchronised < required) {
      report(invariant::push_without_sync, push.pushers,
             task_label(mission, push.task) + " progressed with " + std::to_string(synchronised) +
                 " synchronised live members, " + std::to_string(required) + " required");
    }
  }

  // Episodes not seen this step are over.
  std::erase_if(episodes_, [step](const auto& entry) { return entry.second.last != step; });
  return out;
}

std::vector<InvariantViolation> check_liveness(const coord::Mission& mission,
                                               const LivenessFacts& facts) {
  if (facts.completed || facts.loss > 0.0 || facts.crashed > 0 || !facts.feasible) return {};
  if (facts.budget <= 0 || facts.max_steps < facts.budget) return {};  // cut short on purpose
  std::string open;
  for (std::size_t t = 0; t < mission.tasks.size(); ++t) {
    if (t < facts.done.size() && facts.done[t]) continue;
    open += (open.empty() ? "" : ", ") + task_label(mission, static_cast<coord::TaskId>(t));
  }
  return {{facts.steps,
           {},
           std::string(invariant::liveness),
           "no loss, no crash: the mission did not complete within its " +
               std::to_string(facts.budget) + "-step budget (" + std::to_string(facts.steps) +
               " steps run; not done: " + open + ")"}};
}

}  // namespace cobuild::sim
