// The lists kept with the task beliefs (AgentState::completed_flags to claimed), made afresh from
// the beliefs; the agent's step keeps them up to date as the beliefs change.
#include "agent_internal.hpp"

namespace cobuild::coord::detail {

void index_beliefs(AgentState& state) {
  const std::size_t n = state.tasks.size();
  state.completed_flags.assign(n, 0);
  state.completed_words.assign(task_words(n), 0);
  state.held_flags.assign(n, 0);
  state.held_tasks.clear();
  state.announcing.clear();
  state.claimed.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const TaskBelief& b = state.tasks[i];
    const auto id = static_cast<TaskId>(i);
    state.completed_flags[i] = b.status == TaskStatus::completed ? 1 : 0;
    if (b.status == TaskStatus::completed) set_task_bit(state.completed_words, id);
    if (b.status == TaskStatus::under_auction || b.status == TaskStatus::under_execution) {
      state.held_flags[i] = 1;
      state.held_tasks.push_back(id);
    }
    if (b.announce_left > 0) state.announcing.push_back(id);
    if (b.claimed_block >= 0) state.claimed.push_back(id);
  }
}

void index_capable_tasks(const AgentModel& model, AgentState& state) {
  state.open_capable_tasks.clear();
  for (const Task& t : model.mission->tasks) {
    if (model.self.caps.covers(t.required_caps)) state.open_capable_tasks.push_back(t.id);
  }
}

}  // namespace cobuild::coord::detail
