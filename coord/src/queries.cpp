// The query duty of Fig. 3, "send query messages for the tasks which are free", and the answers:
// the robots that know better than the querier reply with the task's status.
//
// Robust batch_queries: one query message per step lists every task asked about, and a receiver
// answers it with one status reply listing only what it knows. It finds those answers from its
// side (its auction, its coalition's task, the tasks it knows completed), intersecting the
// query's bit set with its own a word at a time, so a query about hundreds of tasks costs a
// receiver a dozen words and its answers.
#include <algorithm>
#include <bit>
#include <tuple>

#include "agent_internal.hpp"

namespace cobuild::coord::detail {

// Asks the team about `id`: a query of its own, or (batch_queries) an entry of this step's batch.
void Agent::query(TaskId id) {
  if (robust(ro().batch_queries)) {
    query_batch_.push_back(id);
  } else {
    send(make(MessageType::query, id));
  }
}

void Agent::send_queries() {
  const int period = std::max(1, model_.params.query_period);
  // The objects of uncompleted pushes this robot could do, found once the first time they count.
  std::vector<bool> pushable;
  const auto could_push = [&](ObjectId object) {
    if (pushable.empty()) {
      pushable.assign(st_.objects.size() + 1, false);
      for (const Task& push : model_.mission->tasks) {
        if (push.kind == TaskKind::push && push.object >= 0 && !completed(push.id) &&
            static_cast<std::size_t>(push.object) < st_.objects.size() &&
            model_.self.caps.covers(push.required_caps)) {
          pushable[static_cast<std::size_t>(push.object)] = true;
        }
      }
    }
    return object >= 0 && static_cast<std::size_t>(object) < st_.objects.size() &&
           pushable[static_cast<std::size_t>(object)];
  };
  // The options, read once for the whole walk over the tasks.
  const bool focused = robust(ro().focused_queries);
  const bool completions_answered = robust(ro().answer_queries_with_completions);
  for (std::size_t i = 0; i < st_.tasks.size(); ++i) {
    TaskBelief& b = st_.tasks[i];
    if (step_ - b.last_query_step < period) continue;
    const Task& t = model_.mission->tasks[i];
    bool ask =
        b.status == TaskStatus::free &&
        (!focused || model_.self.caps.covers(t.required_caps) || soft_dependency_of_own_task(t.id));
    // Robust focused_queries: its own task waits on its soft dependencies' completion, so it asks
    // about them until it knows them completed, whatever it believes of them meanwhile.
    if (!ask && focused && !completed(t.id) && soft_dependency_of_own_task(t.id)) {
      ask = true;
    }
    // Robust: a find inferred completed without its object estimate is asked for it when the
    // robot could push that object.
    if (!ask && completions_answered && completed(t.id) && t.kind == TaskKind::find &&
        !object_known(t.object)) {
      ask = could_push(t.object);
    }
    if (!ask) continue;
    b.last_query_step = step_;
    query(t.id);
  }
  if (query_batch_.empty()) return;
  // In id order already, unless a distrusted object's finds were asked first.
  if (!std::is_sorted(query_batch_.begin(), query_batch_.end())) {
    std::sort(query_batch_.begin(), query_batch_.end());
  }
  query_batch_.erase(std::unique(query_batch_.begin(), query_batch_.end()), query_batch_.end());
  Message batch = make(MessageType::query, kNone);
  batch.queried_words.assign(task_words(st_.tasks.size()), 0);
  for (const TaskId id : query_batch_) {
    if (valid_task(id)) set_task_bit(batch.queried_words, id);
  }
  batch.queried.assign(query_batch_.begin(), query_batch_.end());
  query_batch_.clear();
  send(std::move(batch));
}

// What this robot answers about `id`: its own auction, its coalition's task, or a task it knows
// completed (paper: only its executor knows; robust answer_queries_with_completions: anybody
// who knows). False: it knows nothing the querier should hear.
bool Agent::answer(TaskId id, StatusAnswer& out) const {
  out = StatusAnswer{};
  out.task = id;
  if (st_.role == Role::auctioneer && st_.auction.task == id && !st_.auction.offering) {
    out.status = TaskStatus::under_auction;
    out.leader = self();
  } else if (executing_role() && st_.role_task == id) {
    out.status = TaskStatus::under_execution;
    out.leader = st_.leader;
    out.evidence_step = step_;
  } else if (completed(id) &&
             (belief(id).own_completion || robust(ro().answer_queries_with_completions))) {
    out.status = TaskStatus::completed;
  } else {
    return false;
  }
  const ObjectId object = task(id).object;
  if (object >= 0 && object < static_cast<ObjectId>(st_.objects.size()) &&
      st_.objects[static_cast<std::size_t>(object)].known) {
    const ObjectBelief& o = st_.objects[static_cast<std::size_t>(object)];
    out.has_object = true;
    out.object = o.position;
    out.object_step = o.step;
  }
  return true;
}

void Agent::on_query(const Message& m) {
  StatusAnswer a;
  if (!answer(m.task, a)) return;
  Message reply = make(MessageType::status_reply, m.task, m.sender);
  std::tie(reply.status, reply.leader, reply.evidence_step, reply.has_object, reply.object,
           reply.object_step) =
      std::tie(a.status, a.leader, a.evidence_step, a.has_object, a.object, a.object_step);
  send(std::move(reply));
}

// The answers to a batch, in id order: from its bit set when the sender made one, else from its
// list.
void Agent::on_query_batch(const Message& m) {
  std::vector<StatusAnswer> answers;
  if (m.queried_words.empty()) {
    answer_listed(m.queried, answers);
  } else {
    answer_set(m.queried_words, answers);
  }
  if (answers.empty()) return;
  const auto by_task = [](const StatusAnswer& x, const StatusAnswer& y) { return x.task < y.task; };
  if (!std::is_sorted(answers.begin(), answers.end(), by_task)) {
    std::sort(answers.begin(), answers.end(), by_task);
  }
  Message reply = make(MessageType::status_reply, kNone, m.sender);
  reply.answers = std::move(answers);
  send(std::move(reply));
}

// answer() says something only about the tasks it knows completed, its auction and its
// coalition's task: those asked, a word of the two sets at a time, and its own two.
void Agent::answer_set(const std::vector<std::uint64_t>& asked,
                       std::vector<StatusAnswer>& answers) const {
  StatusAnswer a;
  const auto consider = [&](TaskId id) {
    if (answer(id, a)) answers.push_back(a);
  };
  const std::vector<std::uint64_t>& known = st_.completed_words;
  const std::size_t words = std::min(asked.size(), known.size());
  for (std::size_t w = 0; w < words; ++w) {
    for (std::uint64_t both = asked[w] & known[w]; both != 0; both &= both - 1) {
      consider(static_cast<TaskId>(w * 64 + static_cast<std::size_t>(std::countr_zero(both))));
    }
  }
  const TaskId auctioned = st_.role == Role::auctioneer ? st_.auction.task : kNone;
  const TaskId executed = executing_role() ? st_.role_task : kNone;
  for (const TaskId own : {auctioned, executed}) {
    if (own != kNone && valid_task(own) && !completed(own) && task_bit(asked, own)) consider(own);
  }
}

// The same from the list, from whichever side is shorter: the batch's tasks, or the ones this
// robot could answer about, each looked up in the batch.
void Agent::answer_listed(const std::vector<TaskId>& asked,
                          std::vector<StatusAnswer>& answers) const {
  StatusAnswer a;
  const auto consider = [&](TaskId id) {
    if (valid_task(id) && answer(id, a)) answers.push_back(a);
  };
  const std::vector<TaskId>& known = st_.completed_tasks;
  const TaskId auctioned = st_.role == Role::auctioneer ? st_.auction.task : kNone;
  const TaskId executed = executing_role() ? st_.role_task : kNone;
  const auto answerable = [&](TaskId id) {
    return valid_task(id) && (completed(id) || id == auctioned || id == executed);
  };
  if (asked.size() <= known.size() + 2) {
    for (const TaskId id : asked) {
      if (answerable(id)) consider(id);
    }
    return;
  }
  const auto in_batch = [&](TaskId id) {
    return std::binary_search(asked.begin(), asked.end(), id);
  };
  // Both lists ascending: when the completed ones are many, one pass over both finds the same
  // tasks as a search of the batch for each, without its unpredictable branches.
  constexpr std::size_t kMergeRatio = 16;
  if (known.size() * kMergeRatio >= asked.size() && std::is_sorted(asked.begin(), asked.end())) {
    std::size_t at = 0;
    for (const TaskId id : known) {
      while (at < asked.size() && asked[at] < id)
        ++at;
      if (at == asked.size()) break;
      if (asked[at] == id) consider(id);
    }
  } else {
    for (const TaskId id : known) {
      if (in_batch(id)) consider(id);
    }
  }
  for (const TaskId own : {auctioned, executed}) {
    if (own != kNone && valid_task(own) && !completed(own) && in_batch(own)) consider(own);
  }
}

void Agent::on_status_reply(const Message& m) {
  StatusAnswer a;
  a.task = m.task;
  a.status = m.status;
  a.leader = m.leader;
  a.evidence_step = m.evidence_step;
  on_status_answer(a);  // its object estimate was learnt with the message
}

void Agent::on_status_answer(const StatusAnswer& a) {
  if (!valid_task(a.task)) return;
  if (a.has_object) learn_object_position(task(a.task).object, a.object, a.object_step);
  if (a.status == TaskStatus::free) return;
  infer_hard_deps(a.task);
  if (a.status == TaskStatus::completed) {
    mark_completed(a.task);
  } else if (a.status == TaskStatus::under_execution) {
    second_hand_execution(a.task, a.leader, a.evidence_step);
  } else if (belief(a.task).status == TaskStatus::free) {
    set_status(a.task, TaskStatus::under_auction, a.leader);
  }
}

}  // namespace cobuild::coord::detail
