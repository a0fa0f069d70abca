// World knowledge (III.C): each robot's model of every task (the FSM of Fig. 2) and of every
// robot, updated from the inbox, with the precautions that keep the models consistent.
//
// Task FSM (Fig. 2), as cobuild reads the figure:
//   free            -> under_auction    auction announced (own or heard), status reply
//   free/auction    -> under_execution  offer, execution / sync / max-cost heartbeat, warning
//   under_auction   -> free             auction cancelled by its auctioneer, or no news of the
//                                       auction for auction_timeout steps
//   under_execution -> free             coalition cancelled by its leader, own coalition left,
//                                       or no heartbeat for execution_timeout steps
//   any             -> completed        completion (own body, message, warning, status reply) or
//                                       inferred: a task being auctioned, offered, executed or
//                                       cancelled has its hard dependencies completed
//   completed is final.
#include <algorithm>

#include "agent_internal.hpp"

namespace cobuild::coord::detail {

void Agent::handle(const Message& m) {
  if (!valid_robot(m.sender) || m.sender == self()) return;
  if (m.receiver != kBroadcast && m.receiver != self()) return;
  note_sender(m);
  // Batches (robust batch_queries) carry their tasks in their lists.
  if (m.type == MessageType::query && !m.queried.empty()) {
    on_query_batch(m);
    return;
  }
  if (m.type == MessageType::status_reply && !m.answers.empty()) {
    for (const StatusAnswer& answer : m.answers)
      on_status_answer(answer);
    return;
  }
  if (m.task == kNone || !valid_task(m.task)) return;
  learn_object(m);
  learn_claim(m);
  switch (m.type) {
    case MessageType::auction:
      on_auction(m);
      break;
    case MessageType::bid:
      on_bid(m);
      break;
    case MessageType::auction_cancel:
      on_auction_cancel(m);
      break;
    case MessageType::offer:
      on_offer(m);
      break;
    case MessageType::warning:
      on_warning(m);
      break;
    case MessageType::completed:
      on_completed(m);
      break;
    case MessageType::query:
      on_query(m);
      break;
    case MessageType::status_reply:
      on_status_reply(m);
      break;
    case MessageType::accept:
    case MessageType::execution:
    case MessageType::sync:
    case MessageType::leave:
    case MessageType::leader_query:
    case MessageType::leader_reply:
    case MessageType::max_cost:
    case MessageType::join_request:
    case MessageType::join_accept:
    case MessageType::release:
    case MessageType::coalition_cancel:
      on_coalition_message(m);
      break;
  }
}

// Robot models: every robot heard of is a model; broadcast sequence gaps feed the loss estimate.
void Agent::note_sender(const Message& m) {
  RobotBelief& r = robot(m.sender);
  if (!r.known && robot_models_ >= 0) ++robot_models_;  // one more model
  r.known = true;
  if (r.last_heard_step < 0) {
    std::vector<RobotId>& heard = st_.heard_robots;
    heard.insert(std::lower_bound(heard.begin(), heard.end(), m.sender), m.sender);
  }
  r.last_heard_step = step_;
  if (m.seq < 0) return;
  if (r.last_seq < 0) {
    st_.expected_broadcasts += 1;
  } else if (m.seq > r.last_seq) {
    st_.expected_broadcasts += m.seq - r.last_seq;
  } else {
    return;  // duplicate or reordered
  }
  st_.heard_broadcasts += 1;
  r.last_seq = m.seq;
}

int Agent::robot_models() const {
  if (robot_models_ >= 0) return robot_models_;
  int n = 0;
  for (const RobotBelief& r : st_.robots)
    n += r.known ? 1 : 0;
  robot_models_ = n;
  return n;
}

void Agent::learn_object(const Message& m) {
  if (m.has_object) learn_object_position(task(m.task).object, m.object, m.object_step);
}

// Object estimates travel with the messages of their tasks; the most recently sensed one wins,
// so a robot joining a push late goes to where the block is now, not where it was found.
void Agent::learn_object_position(ObjectId object, Vec2 position, int sensed_step) {
  if (object < 0 || object >= static_cast<ObjectId>(st_.objects.size())) return;
  ObjectBelief& o = st_.objects[static_cast<std::size_t>(object)];
  if (o.known && o.step >= sensed_step) return;
  o = {true, position, sensed_step};
  if (st_.object_task_start.size() != st_.objects.size() + 1) index_object_tasks(model_, st_);
  const auto at = static_cast<std::size_t>(object);
  for (int k = st_.object_task_start[at]; k < st_.object_task_start[at + 1]; ++k) {
    TaskBelief& b = belief(st_.object_tasks[static_cast<std::size_t>(k)]);
    b.has_object = true;
    b.object = position;
  }
}

// Robust relay_dependency_completions: a coalition's messages say which soft dependencies of its
// task its sender knows completed, so every robot that must wait for them learns it from any of
// them, not only from the completion broadcasts.
void Agent::attach_completed_deps(Message& m, TaskId id) const {
  if (!robust(ro().relay_dependency_completions)) return;
  for (TaskId dep : task(id).soft_deps) {
    if (completed(dep)) m.completed_deps.push_back(dep);
  }
}

void Agent::attach_object(Message& m, TaskId id) const {
  const ObjectId object = task(id).object;
  if (object < 0 || object >= static_cast<ObjectId>(st_.objects.size())) return;
  const ObjectBelief& o = st_.objects[static_cast<std::size_t>(object)];
  if (!o.known) return;
  m.has_object = true;
  m.object = o.position;
  m.object_step = o.step;
}

void Agent::set_status(TaskId id, TaskStatus status, RobotId holder) {
  TaskBelief& b = belief(id);
  if (b.status == TaskStatus::completed) return;
  if (status == TaskStatus::completed) {
    mark_completed(id);
    return;
  }
  b.status = status;
  b.holder = holder;
  b.since_step = step_;
  if (status == TaskStatus::under_auction || status == TaskStatus::under_execution) note_held(id);
}

void Agent::note_held(TaskId id) {
  std::uint8_t& held = st_.held_flags[static_cast<std::size_t>(id)];
  if (held != 0) return;
  held = 1;
  st_.held_tasks.push_back(id);
}

void Agent::mark_completed(TaskId id) {
  TaskBelief& b = belief(id);
  const bool was_completed = b.status == TaskStatus::completed;
  b.status = TaskStatus::completed;
  b.holder = kNone;
  if (!was_completed) {
    b.since_step = step_;
    st_.completed_flags[static_cast<std::size_t>(id)] = 1;
    set_task_bit(st_.completed_words, id);
    const auto at = std::lower_bound(st_.completed_tasks.begin(), st_.completed_tasks.end(), id);
    st_.completed_tasks.insert(at, id);
  }
  if (st_.role == Role::auctioneer && st_.auction.task == id) cancel_auction(false);
  if (executing_role() && st_.role_task == id) drop_role();
  std::erase_if(st_.open_bids, [id](const OpenBid& o) { return o.task == id; });
  std::erase_if(st_.pending_offers, [id](const Message& o) { return o.task == id; });
  if (st_.join_task == id) st_.join_task = kNone;
  if (!was_completed) infer_hard_deps(id);
}

// Precaution: a task that is auctioned, offered, executed or cancelled cannot have started
// before its hard dependencies completed, so they are completed (and so, recursively, theirs).
void Agent::infer_hard_deps(TaskId id) {
  for (TaskId dep : task(id).hard_deps) {
    if (!completed(dep)) mark_completed(dep);
  }
}

bool Agent::hard_deps_done(TaskId id) const {
  for (TaskId dep : task(id).hard_deps) {
    if (!completed(dep)) return false;
  }
  return true;
}

void Agent::note_executor(RobotId robot_id, TaskId id) {
  RobotBelief& r = robot(robot_id);
  r.executing = id;
  r.executing_step = step_;
}

// Execution messages are heartbeats: the task stays under execution while they arrive.
void Agent::on_execution_news(const Message& m) {
  infer_hard_deps(m.task);
  if (robust(ro().relay_dependency_completions)) {
    for (TaskId dep : m.completed_deps) {
      const std::vector<TaskId>& soft = task(m.task).soft_deps;
      if (std::find(soft.begin(), soft.end(), dep) != soft.end()) mark_completed(dep);
    }
  }
  set_status(m.task, TaskStatus::under_execution, m.leader);
  note_executor(m.sender, m.task);
  // A single-robot task's executor is its coalition: its heartbeat's cost is the max cost.
  const bool sole_executor = m.type == MessageType::execution && m.sender == m.leader &&
                             task(m.task).required_robots <= 1 && !robust(ro().open_slots);
  if (m.type == MessageType::sync || m.type == MessageType::max_cost || sole_executor) {
    TaskBelief& b = belief(m.task);
    b.max_cost = m.cost;
    b.max_cost_step = step_;
  }
}

// Timeouts of Fig. 2: stale auctions and executions turn free. Beliefs about the robot's own
// auction or coalition are kept fresh by the robot itself.
void Agent::expire_beliefs() {
  const TaskId own_auction = st_.role == Role::auctioneer ? st_.auction.task : kNone;
  const TaskId own_execution = executing_role() ? st_.role_task : kNone;
  for (const TaskId own : {own_auction, own_execution}) {
    if (valid_task(own)) belief(own).since_step = step_;
  }
  // Only the tasks under auction or execution can expire; the others leave the list.
  std::size_t kept = 0;
  for (const TaskId id : st_.held_tasks) {
    TaskBelief& b = belief(id);
    const bool own = id == own_auction || id == own_execution;
    if (!own && b.status == TaskStatus::under_auction &&
        step_ - b.since_step > to_.auction_timeout) {
      b.status = TaskStatus::free;
      b.holder = kNone;
    } else if (!own && b.status == TaskStatus::under_execution &&
               step_ - b.since_step > to_.execution_timeout) {
      b.status = TaskStatus::free;
      b.holder = kNone;
    }
    if (b.status == TaskStatus::under_auction || b.status == TaskStatus::under_execution) {
      st_.held_tasks[kept++] = id;
    } else {
      st_.held_flags[static_cast<std::size_t>(id)] = 0;
    }
  }
  st_.held_tasks.resize(kept);
  const int validity = model_.params.offer_validity;
  std::erase_if(st_.pending_offers,
                [&](const Message& o) { return step_ - o.step > validity + 1; });
  std::erase_if(st_.open_bids, [&](const OpenBid& o) { return !bid_open(o, step_ - 1); });
  if (st_.join_task != kNone && step_ - st_.join_step > validity + 1) st_.join_task = kNone;
}

void Agent::on_warning(const Message& m) {
  // Precaution: a misinformed auctioneer corrects its model and gives up its auction.
  if (m.status == TaskStatus::completed) {
    mark_completed(m.task);
  } else if (m.status == TaskStatus::under_execution) {
    const bool stale = step_ - m.evidence_step > to_.execution_timeout;
    if (stale && robust(ro().stale_evidence_filter)) return;  // stale gossip, not evidence
    if (st_.role == Role::auctioneer && st_.auction.task == m.task && !st_.auction.offering) {
      cancel_auction(true);
    }
    second_hand_execution(m.task, m.leader, m.evidence_step);
  }
}

// A belief reported by another robot ages from its evidence step, so that gossip does not keep
// a stale execution alive forever.
void Agent::second_hand_execution(TaskId id, RobotId leader, int evidence_step) {
  TaskBelief& b = belief(id);
  if (b.status == TaskStatus::completed) return;
  if (!robust(ro().stale_evidence_filter)) {
    set_status(id, TaskStatus::under_execution, leader);  // paper: news is news
    return;
  }
  if (b.status == TaskStatus::under_execution && b.since_step >= evidence_step) return;
  b.status = TaskStatus::under_execution;
  b.holder = leader;
  b.since_step = std::min(step_, evidence_step);
  note_held(id);
}

void Agent::on_completed(const Message& m) {
  mark_completed(m.task);
}

// Precaution (execution conflicts): two coalitions execute one task. Paper: every executor
// cancels and the task is re-auctioned with everybody's costs. Robust resolve_contention: the
// coalition whose leader has the smaller id goes on, the other yields.
void Agent::resolve_parallel_execution(RobotId other_leader) {
  const TaskId id = st_.role_task;
  const RobotId mine = st_.leader;
  const bool yield = robust(ro().resolve_contention);
  if (yield && mine < other_leader) return;
  if (st_.role == Role::leader) {
    cancel_coalition();
  } else {
    leave_coalition(true);
  }
  if (yield) set_status(id, TaskStatus::under_execution, other_leader);
}

}  // namespace cobuild::coord::detail
