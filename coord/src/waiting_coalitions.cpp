// Coalitions that wait on each other (robust release_for_blocking_dependency and
// resolve_contention): a coalition waiting on a dependency nobody executes gives it the robots it
// lacks, and of two understaffed coalitions waiting for each other's robots one gives up.
#include <algorithm>

#include "agent_internal.hpp"

namespace cobuild::coord::detail {

// "While selecting the action, the robot considers ... the soft dependencies of the current
// task": a coalition waits in vain while a task it transitively depends on (soft or hard, not
// completed) is free and nobody takes it. The dependency's robots come from outside the
// coalition first (those heard lately and not busy); the leader releases at once as many members
// able to do it as are still wanting (released one at a time, each would auction the dependency
// alone and go back), and cancels the coalition when it is wanted too. Returns true when the
// leader gave up its role.
bool Agent::release_for_blocking_dependency() {
  const TaskId id = st_.role_task;
  if (step_ - st_.dependency_release_step <= to_.auction_timeout) return false;
  const TaskId blocking = open_blocking_dependency(id);
  if (blocking == kNone) return false;
  // A free dependency gets at least one robot; one under auction only those its bidders lack.
  const bool auctioned = belief(blocking).status == TaskStatus::under_auction;
  const CapabilitySet needed = task(blocking).required_caps;
  std::vector<std::size_t> able;  // member indices, ascending
  for (std::size_t i = 0; i < st_.members.size(); ++i) {
    const RobotId r = st_.members[i].robot;
    if (valid_robot(r) && static_cast<std::size_t>(r) < model_.team->size() &&
        (*model_.team)[static_cast<std::size_t>(r)].caps.covers(needed)) {
      able.push_back(i);
    }
  }
  const int wanted = std::max(auctioned ? 0 : 1, std::max(1, task(blocking).required_robots) -
                                                     free_robots_outside(blocking, needed));
  if (wanted == 0) return false;
  if (wanted > static_cast<int>(able.size()) && can_do(blocking)) {
    cancel_coalition();
    return true;
  }
  if (able.empty()) return false;
  able.resize(std::min(able.size(), static_cast<std::size_t>(wanted)));
  // Each release erases its member: the later indices move down by one per release before them.
  for (std::size_t k = 0; k < able.size(); ++k)
    release_member(able[k] - k);
  refresh_coalition_summary();
  st_.dependency_release_step = step_;
  return false;
}

// Robots outside this coalition with `needed` that were heard within the execution timeout and
// not executing another task since: those that can take `blocking` without the coalition.
int Agent::free_robots_outside(TaskId blocking, const CapabilitySet& needed) const {
  int free = 0;
  for (const RobotSpec& spec : *model_.team) {
    const RobotId r = spec.id;
    if (r == self() || !valid_robot(r) || !spec.caps.covers(needed)) continue;
    if (std::any_of(st_.members.begin(), st_.members.end(),
                    [&](const CoalitionMember& c) { return c.robot == r; })) {
      continue;
    }
    const RobotBelief& b = st_.robots[static_cast<std::size_t>(r)];
    if (!b.known || step_ - b.last_heard_step > to_.execution_timeout) continue;
    const bool busy = b.executing != kNone && b.executing != blocking && !completed(b.executing) &&
                      step_ - b.executing_step <= to_.execution_timeout;
    if (!busy) ++free;
  }
  return free;
}

// A dependency (transitively, over hard and soft dependencies) of `id` that is not completed,
// free or under auction in this robot's model (nobody executes it), startable (its hard
// dependencies completed) and doable by a robot of the coalition; kNone if none.
TaskId Agent::open_blocking_dependency(TaskId id) const {
  return first_waited_on(id, false, [&](TaskId dep) {
    const TaskStatus status = belief(dep).status;
    const bool open = status == TaskStatus::free || status == TaskStatus::under_auction;
    return open && hard_deps_done(dep) && coalition_can_do(dep);
  });
}

// Robust resolve_contention: two understaffed coalitions wait for each other's robots; the one
// with the larger leader id gives up and its robots join the other. Returns true when cancelled.
bool Agent::merge_into_understaffed() {
  for (const Task& t : model_.mission->tasks) {
    if (t.id == st_.role_task || t.required_robots < 2 || completed(t.id)) continue;
    const TaskBelief& b = belief(t.id);
    if (b.status != TaskStatus::under_execution || b.holder == kNone || b.holder >= self())
      continue;
    if (b.max_cost < kOpenSlotCost || step_ - b.max_cost_step > 1) continue;
    if (!can_do(t.id) || !hard_deps_done(t.id)) continue;
    cancel_coalition();
    return true;
  }
  return false;
}

bool Agent::coalition_can_do(TaskId id) const {
  if (can_do(id)) return true;
  const CapabilitySet needed = task(id).required_caps;
  return std::any_of(st_.members.begin(), st_.members.end(), [&](const CoalitionMember& c) {
    return static_cast<std::size_t>(c.robot) < model_.team->size() &&
           (*model_.team)[static_cast<std::size_t>(c.robot)].caps.covers(needed);
  });
}

}  // namespace cobuild::coord::detail
