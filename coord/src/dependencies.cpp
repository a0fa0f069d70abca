// What a task waits on: the uncompleted tasks reachable from it over its dependencies, soft and
// hard, through uncompleted tasks (a completed dependency waits on nothing any more).
#include "agent_internal.hpp"

namespace cobuild::coord::detail {

// For every task, whether `id` waits on it.
std::vector<bool> Agent::tasks_waited_on_by(TaskId id) const {
  std::vector<bool> waited(model_.mission->tasks.size(), false);
  first_waited_on(id, true, [&](TaskId dep) {
    waited[static_cast<std::size_t>(dep)] = true;
    return false;
  });
  return waited;
}

void index_dependents(const AgentModel& model, AgentState& state) {
  const std::vector<Task>& tasks = model.mission->tasks;
  const std::size_t n = tasks.size();
  const auto each_edge = [&](auto&& visit) {
    for (const Task& t : tasks) {
      for (const std::vector<TaskId>* deps : {&t.soft_deps, &t.hard_deps}) {
        for (TaskId d : *deps) {
          if (d >= 0 && static_cast<std::size_t>(d) < n) visit(static_cast<std::size_t>(d), t.id);
        }
      }
    }
  };
  std::vector<int>& start = state.dependent_start;
  start.assign(n + 1, 0);
  each_edge([&](std::size_t d, TaskId) { ++start[d + 1]; });
  for (std::size_t i = 1; i <= n; ++i)
    start[i] += start[i - 1];
  state.dependents.resize(static_cast<std::size_t>(start[n]));
  std::vector<int> next(start.begin(), start.end() - 1);
  each_edge(
      [&](std::size_t d, TaskId t) { state.dependents[static_cast<std::size_t>(next[d]++)] = t; });
}

// For every task, whether it waits on `dep`: walked backwards from `dep` over the dependents of
// each uncompleted task, so once for all tasks rather than once per task.
std::vector<bool> Agent::tasks_waiting_on(TaskId dep) const {
  const std::size_t n = model_.mission->tasks.size();
  std::vector<bool> waiting(n, false);
  if (!valid_task(dep) || completed(dep)) return waiting;
  if (st_.dependent_start.size() != n + 1) index_dependents(model_, st_);
  const std::vector<int>& start = st_.dependent_start;
  const std::vector<TaskId>& dependents = st_.dependents;
  std::vector<bool> expanded(n, false);
  std::vector<TaskId> frontier{dep};
  expanded[static_cast<std::size_t>(dep)] = true;
  while (!frontier.empty()) {
    const TaskId v = frontier.back();
    frontier.pop_back();
    const auto at = static_cast<std::size_t>(v);
    for (int k = start[at]; k < start[at + 1]; ++k) {
      const TaskId u = dependents[static_cast<std::size_t>(k)];
      waiting[static_cast<std::size_t>(u)] = true;
      // A completed task waits on nothing: its own dependents do not wait on `dep` through it.
      if (completed(u) || expanded[static_cast<std::size_t>(u)]) continue;
      expanded[static_cast<std::size_t>(u)] = true;
      frontier.push_back(u);
    }
  }
  return waiting;
}

}  // namespace cobuild::coord::detail
