// Action selection (III.D, Fig. 4), the query and completion duties of Fig. 3, and the command to
// the body.
//
// Candidates are the tasks the robot can do (capabilities, the body's estimate feasible) whose hard
// dependencies are completed in its model. Priorities, highest first:
//   0. coalitions it may join: under execution, its cost below the coalition's max cost (not
//      one it just left or was released from)
//   1. tasks confirmed by an auctioneer (offers naming it)
//   2. free tasks (not under auction or execution in its model)
// Within a priority: lower cost, then fewer soft dependencies, then fewer required robots, then
// the smaller task id (determinism).
#include <algorithm>
#include <optional>
#include <tuple>

#include "agent_internal.hpp"

namespace cobuild::coord::detail {

bool Agent::can_do(TaskId id) const {
  return model_.self.caps.covers(task(id).required_caps) && feasible(id);
}

// The body's estimate says it can reach and do the task.
bool Agent::feasible(TaskId id) const {
  const auto& estimates = in_.body.estimates;
  return static_cast<std::size_t>(id) < estimates.size() &&
         estimates[static_cast<std::size_t>(id)].feasible;
}

double Agent::cost_for(TaskId id) const {
  const auto& estimates = in_.body.estimates;
  const TaskEstimate estimate = static_cast<std::size_t>(id) < estimates.size()
                                    ? estimates[static_cast<std::size_t>(id)]
                                    : TaskEstimate{};
  const bool locked_elsewhere =
      robust(ro().situation_costs) && executing_role() && st_.role_task != id;
  int open_soft_deps = 0;
  if (robust(ro().situation_costs)) {
    for (TaskId dep : task(id).soft_deps)
      open_soft_deps += completed(dep) ? 0 : 1;
  }
  return task_cost(model_.params, estimate, st_.executing == id, locked_elsewhere, open_soft_deps);
}

const Message* Agent::valid_offer(TaskId id) const {
  for (const Message& offer : st_.pending_offers) {
    if (offer.task != id || step_ - offer.step > model_.params.offer_validity) continue;
    // Robust rejoin_guard: an offer heard before this robot last left the task's coalition is
    // the coalition it gave up, not a new one.
    if (robust(ro().rejoin_guard) && offer.step <= belief(id).left_step) continue;
    return &offer;
  }
  return nullptr;
}

void Agent::select_action() {
  if (executing_role() && !st_.released) return;  // locked until released or the coalition ends
  // Robust release_for_blocking_dependency, for a released executor: a task its own task waits on
  // comes first, and it leaves its task for it whatever the costs (its task cannot complete
  // before; without this a lone finder waiting on a push that needs it holds out forever).
  using Key = std::tuple<int, int, int, double, std::size_t, int, TaskId>;
  const bool blocking_rule = robust(ro().release_for_blocking_dependency);
  const bool weigh_own_task = blocking_rule && executing_role();
  const std::vector<bool> own_task_waits_on =
      weigh_own_task ? tasks_waited_on_by(st_.role_task) : std::vector<bool>{};
  const std::vector<bool> waits_on_own_task =
      weigh_own_task ? tasks_waiting_on(st_.role_task) : std::vector<bool>{};
  bool found = false;
  Key best{};
  // The tasks it has the capabilities for: a completed one leaves the list for good.
  std::vector<TaskId>& open = st_.open_capable_tasks;
  std::size_t kept = 0;
  for (const TaskId id : open) {
    if (completed(id)) continue;
    open[kept++] = id;
    const Task& t = task(id);
    if (!feasible(id) || !hard_deps_done(id)) continue;
    const TaskBelief& b = belief(id);
    if (executing_role() && id == st_.role_task) continue;  // its current task is the yardstick
    // Costed only for a task that can be chosen (most tasks cannot, for most robots).
    std::optional<double> costed;
    const auto cost = [&] { return costed ? *costed : *(costed = cost_for(id)); };
    int priority = -1;
    // A join request is a handshake only a live leader completes: after leaving a silent leader
    // (its own countdown) a robot may ask at once (robust rejoin_guard).
    const auto rejoin_ok = [&] {
      return !robust(ro().rejoin_guard) || step_ - b.left_step > to_.coalition_countdown ||
             b.left_step == b.silent_leave_step;
    };
    if (b.status == TaskStatus::under_execution && b.holder != kNone && b.holder != self() &&
        step_ - b.max_cost_step <= to_.execution_timeout && cost() < b.max_cost && rejoin_ok() &&
        !join_request_out_elsewhere(b.holder)) {
      priority = 0;
    } else if (valid_offer(id) != nullptr) {
      priority = 1;
    } else if (b.status == TaskStatus::free && st_.role != Role::auctioneer &&
               step_ >= st_.auction_ready_step) {
      priority = 2;
    }
    if (priority < 0) continue;
    // Leaving its task for one that waits on it gains nothing: the task would be free again, and
    // the other, waiting on it, given up for it in turn.
    const auto index = static_cast<std::size_t>(id);
    if (weigh_own_task && waits_on_own_task[index]) continue;
    const int unblock_rank = weigh_own_task && own_task_waits_on[index] ? 0 : 1;
    // Its key is smallest without a blocking dependency: a task that cannot beat the best so far
    // even then is neither costed (when its ranks alone lose) nor walked for one.
    if (found && std::tuple(unblock_rank, 0, priority) >
                     std::tuple(std::get<0>(best), std::get<1>(best), std::get<2>(best))) {
      continue;
    }
    Key key{unblock_rank, 0, priority, cost(), t.soft_deps.size(), t.required_robots, id};
    if (found && !(key < best)) continue;
    // A task waiting on a free dependency this robot can start comes after it: taken first,
    // release_for_blocking_dependency would give it up for the dependency (a lone executor at
    // once, a coalition when it needs the coalition's robots) and it would be taken again. While
    // the dependency is under auction it is not taken at all: the robot stays free to bid.
    const TaskId blocking = blocking_rule ? open_blocking_dependency(id) : kNone;
    if (blocking != kNone && belief(blocking).status == TaskStatus::under_auction) continue;
    if (blocking != kNone) std::get<1>(key) = 1;
    if (!found || key < best) {
      best = key;
      found = true;
    }
  }
  open.resize(kept);
  if (!found) return;
  const bool unblocks = std::get<0>(best) == 0;
  const int priority = std::get<2>(best);
  const double best_cost = std::get<3>(best);
  const TaskId id = std::get<6>(best);
  if (executing_role() && !switch_from_current_task(unblocks, best_cost)) return;
  if (priority == 0) {
    const RobotId leader = belief(id).holder;
    if (st_.role == Role::auctioneer) cancel_auction(true);
    Message join = make(MessageType::join_request, id, leader);
    join.leader = leader;
    join.cost = best_cost;
    send(std::move(join));
    st_.join_task = id;
    st_.join_leader = leader;
    st_.join_step = step_;
  } else if (priority == 1) {
    const Message* offer = valid_offer(id);
    if (offer == nullptr) return;
    const RobotId leader = offer->leader;
    const std::vector<RobotId> coalition = offer->members;  // become_* edits pending_offers
    if (leader == self()) {
      become_leader(id, coalition);
    } else {
      become_member(id, leader, coalition);
    }
  } else {
    start_auction(id);
  }
}

// Robust rejoin_guard: "the leader getting join request message, directly adds the robot to the
// coalition" and counts it until its member timeout; a robot whose last join request went to
// another leader within that time (its join accept lost) asks no other leader meanwhile, or two
// leaders count it at once for as long as it keeps asking both by turns.
bool Agent::join_request_out_elsewhere(RobotId leader) const {
  return robust(ro().rejoin_guard) && st_.join_leader != kNone && st_.join_leader != leader &&
         step_ - st_.join_step <= to_.member_timeout;
}

// Fig. 4, in a coalition: a released executor (of a single-robot task) leaves its task for a
// candidate only when that is cheaper than going on (or, robust, when its task waits on the
// candidate); then it cancels and tells the team.
bool Agent::switch_from_current_task(bool unblocks, double best_cost) {
  if (!unblocks && !(best_cost < cost_for(st_.role_task))) return false;
  if (st_.role == Role::leader) {
    cancel_coalition();
  } else {
    leave_coalition(true);
  }
  return true;
}

void Agent::send_announcements() {
  std::size_t kept = 0;
  for (const TaskId id : st_.announcing) {  // ascending, as a walk over the tasks would be
    TaskBelief& b = belief(id);
    if (b.announce_left <= 0) continue;
    --b.announce_left;
    Message done = make(MessageType::completed, id);
    done.status = TaskStatus::completed;
    attach_object(done, id);
    send(std::move(done));
    if (b.announce_left > 0) st_.announcing[kept++] = id;
  }
  st_.announcing.resize(kept);
}

void Agent::build_command() {
  Command& c = command_;
  c.task = st_.executing;
  c.role = st_.role == Role::leader   ? ExecutionRole::leader
           : st_.role == Role::member ? ExecutionRole::member
                                      : ExecutionRole::none;
  if (!executing_role()) st_.synchronised = false;
  c.push_enabled = st_.synchronised;
  c.coalition_size = c.task != kNone ? task(c.task).required_robots : 0;
  c.soft_deps_completed = true;
  if (c.task != kNone) {
    for (TaskId dep : task(c.task).soft_deps)
      c.soft_deps_completed = c.soft_deps_completed && completed(dep);
  }
  command_formation(c);
  command_partner_status(c);
  command_heard(c);
  command_claims(c);
  c.coalition_rank = st_.role == Role::member ? coalition_rank_of(self()) : 0;
  for (std::size_t i = 0; i < st_.objects.size(); ++i) {
    if (!st_.objects[i].known) continue;
    c.known_objects.push_back({static_cast<ObjectId>(i), st_.objects[i].position});
  }
  c.completed = st_.completed_tasks;
  st_.bidding.clear();
  for (const OpenBid& o : st_.open_bids)
    st_.bidding.push_back(o.task);
  std::sort(st_.bidding.begin(), st_.bidding.end());
  st_.bidding.erase(std::unique(st_.bidding.begin(), st_.bidding.end()), st_.bidding.end());
}

}  // namespace cobuild::coord::detail
