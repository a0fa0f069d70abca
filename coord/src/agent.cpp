// The agent's step in the order of the paper's Fig. 3: update the world knowledge from the body
// and the inbox, perform the routine duties of the robot's role, select an action, send queries.
#include <algorithm>
#include <array>
#include <cmath>

#include "agent_internal.hpp"

namespace cobuild::coord {

AgentState make_agent_state(const AgentModel& model) {
  AgentState state;
  state.tasks.resize(model.mission->tasks.size());
  state.robots.resize(model.team->size());
  int objects = 0;
  for (const Task& task : model.mission->tasks)
    objects = std::max(objects, task.object + 1);
  state.objects.resize(static_cast<std::size_t>(objects));
  detail::index_object_tasks(model, state);
  detail::index_dependents(model, state);
  detail::index_beliefs(state);
  detail::index_capable_tasks(model, state);
  state.rng = Rng(derive_seed(model.seed, Stream::robot_agent,
                              static_cast<std::uint64_t>(std::max(model.self.id, 0))));
  if (model.self.id >= 0 && model.self.id < static_cast<RobotId>(state.robots.size())) {
    state.robots[static_cast<std::size_t>(model.self.id)].known = true;
  }
  return state;
}

RobustOptions RobustOptions::paper_equivalent() {
  RobustOptions o;
  for (bool* option :
       {&o.adaptive_timeouts, &o.repeat_auction, &o.repeat_offers, &o.sync_as_offer,
        &o.answer_queries_with_completions, &o.leader_liveness, &o.open_slots, &o.busy_no_bid,
        &o.resolve_contention, &o.release_failed_always, &o.release_for_blocking_dependency,
        &o.situation_costs, &o.rejoin_guard, &o.stale_evidence_filter, &o.focused_queries,
        &o.relay_dependency_completions, &o.batch_queries}) {
    *option = false;
  }
  o.auction_extensions = 0;
  o.completed_repeats = 1;
  o.sync_window = 0;
  return o;
}

StepOutput agent_step(const AgentModel& model, AgentState& state, const StepInput& input) {
  StepOutput output;
  agent_step(model, state, input, output.outbox, output.command);
  return output;
}

namespace {
const Command kFreshCommand{};
}  // namespace

// A copy of an empty list keeps the destination's storage; Command's own copy assignment cannot
// miss a field.
void reset_keeping_storage(Command& command) {
  command = kFreshCommand;
}

void agent_step(const AgentModel& model, AgentState& state, const StepInput& input,
                std::vector<Message>& outbox, Command& command) {
  outbox.clear();
  reset_keeping_storage(command);
  detail::Agent agent(model, state, input, outbox, command);
  agent.run();
}

namespace detail {

void index_object_tasks(const AgentModel& model, AgentState& state) {
  const std::size_t objects = state.objects.size();
  std::vector<int>& start = state.object_task_start;
  start.assign(objects + 2, 0);  // counts at b + 2, then each object's next slot at b + 1
  const auto has_object = [&](const Task& t) {
    return t.object >= 0 && static_cast<std::size_t>(t.object) < objects;
  };
  for (const Task& t : model.mission->tasks) {
    if (has_object(t)) ++start[static_cast<std::size_t>(t.object) + 2];
  }
  for (std::size_t i = 2; i < start.size(); ++i)
    start[i] += start[i - 1];
  state.object_tasks.resize(static_cast<std::size_t>(start.back()));
  for (const Task& t : model.mission->tasks) {
    if (has_object(t))
      state
          .object_tasks[static_cast<std::size_t>(start[static_cast<std::size_t>(t.object) + 1]++)] =
          t.id;
  }
  start.pop_back();
}

void Agent::run() {
  if (st_.completed_flags.size() != st_.tasks.size() ||
      st_.completed_words.size() != task_words(st_.tasks.size())) {
    index_beliefs(st_);
    index_capable_tasks(model_, st_);
  }
  compute_timeouts();
  absorb_body();
  absorb_body_formation();
  for (const Message& m : in_.inbox)
    handle(m);
  compute_timeouts();  // the inbox refined the loss estimate
  expire_beliefs();

  // Routine duties (Fig. 3).
  if (st_.role == Role::auctioneer) auction_duties();
  if (st_.role == Role::member) member_duties();
  if (st_.role == Role::leader) leader_duties();
  if (!executing_role() || st_.released) select_action();
  if (robust(ro().repeat_auction)) resend_open_bids();
  send_queries();
  send_announcements();
  build_command();
}

Message Agent::make(MessageType type, TaskId task_id, RobotId receiver) const {
  Message m;
  m.type = type;
  m.sender = self();
  m.receiver = receiver;
  m.task = task_id;
  m.step = step_;
  return m;
}

void Agent::send(Message message) {
  if (message.receiver == kBroadcast) message.seq = st_.broadcast_seq++;
  outbox_.push_back(std::move(message));
}

// Share of peers' broadcasts this robot missed, from the gaps in their sequence numbers, with a
// weak prior so that the first steps do not swing the timeouts.
double Agent::estimated_loss() const {
  constexpr double kPriorMessages = 4.0;
  constexpr double kPriorLoss = 0.3;
  const double expected = static_cast<double>(st_.expected_broadcasts) + kPriorMessages;
  const double missed = static_cast<double>(st_.expected_broadcasts - st_.heard_broadcasts) +
                        kPriorMessages * kPriorLoss;
  return std::clamp(missed / expected, 0.0, 0.99);
}

namespace {
// See steps_for_heartbeat.
int heartbeat_steps(double loss, double miss, int cap) {
  if (loss <= 1e-6) return 1;
  const double steps = std::ceil(std::log(miss) / std::log(loss));
  return std::clamp(static_cast<int>(steps), 1, cap);
}
}  // namespace

// Steps of silence after which a peer that sends every step is given up, so that a live one is
// given up with probability at most `miss`.
int Agent::steps_for_heartbeat(double miss) const {
  return heartbeat_steps(estimated_loss(), miss, ro().max_adaptive_steps);
}

namespace {

// The chance that a bidder misses an auction of `duration` steps at loss rate `q`: it first hears
// one of the repeated announcements, then one of its repeated bids must arrive, so
// P(miss by deadline d) = q^(d-1) (1 + (d-1) p) with p = 1 - q. It falls strictly with d.
double auction_miss_chance(double q, int duration) {
  return std::pow(q, duration - 1) * (1.0 + (duration - 1) * (1.0 - q));
}

// The shortest duration from `start` up to `cap` whose miss chance is at most `miss` (`cap` if
// none is). The chance falls with the duration, so there is one such duration with the one before
// it above `miss`: `guess` is tried first (the last answer: the robots of a run hear alike), then
// a bisection finds it.
int shortest_auction(double q, int start, int cap, double miss, int guess) {
  if (start >= cap) return start;
  // Above `miss` before `guess` means above it from `start` on: the search's answer is `guess`.
  if (guess > start && guess <= cap && auction_miss_chance(q, guess - 1) > miss &&
      (guess == cap || auction_miss_chance(q, guess) <= miss)) {
    return guess;
  }
  if (auction_miss_chance(q, start) <= miss) return start;
  int missed = start;  // the chance is above `miss` here
  int enough = cap;
  while (enough - missed > 1) {
    const int mid = missed + (enough - missed) / 2;
    (auction_miss_chance(q, mid) > miss ? missed : enough) = mid;
  }
  return enough;
}

// std::log(miss) of an accepted miss chance: a few constants, each taken once per thread.
double log_of_miss(double miss) {
  struct Known {
    double miss = -1.0;
    double log = 0.0;
  };
  thread_local std::array<Known, 4> known;
  thread_local std::size_t next = 0;
  for (const Known& k : known) {
    if (k.miss == miss) return k.log;
  }
  Known& slot = known[next++ % known.size()];
  slot = {miss, std::log(miss)};
  return slot.log;
}

}  // namespace

void Agent::compute_timeouts() {
  // Adapted to the loss estimate alone: unchanged since the last call, so are they.
  const double loss = estimated_loss();
  if (loss == timeouts_loss_) return;
  timeouts_loss_ = loss;
  const AgentParams& p = model_.params;
  to_.auction_duration = p.auction_duration;
  to_.auction_timeout = p.auction_timeout;
  to_.execution_timeout = p.execution_timeout;
  to_.coalition_countdown = p.coalition_countdown;
  to_.leader_countdown = p.leader_countdown;
  to_.member_timeout = p.member_timeout;
  to_.understaffed_timeout = p.understaffed_timeout;
  to_.sync_window = robust(true) ? std::max(1, ro().sync_window) : 1;
  to_.sync_hold = std::max(1, p.sync_hold);
  if (!robust(ro().adaptive_timeouts)) return;
  // steps_for_heartbeat's and shortest_auction's arithmetic, each logarithm taken once.
  const int cap = ro().max_adaptive_steps;
  const double log_loss = loss <= 1e-6 ? 0.0 : std::log(loss);
  const auto heartbeat_for = [&](double miss) {
    if (loss <= 1e-6) return 1;
    return std::clamp(static_cast<int>(std::ceil(log_of_miss(miss) / log_loss)), 1, cap);
  };
  const int heartbeat = heartbeat_for(ro().false_alarm);
  thread_local int last_duration = 0;
  const int duration = last_duration = shortest_auction(loss, std::max(2, p.auction_duration), cap,
                                                        ro().auction_miss, last_duration);
  to_.auction_duration = std::max(p.auction_duration, duration);
  to_.auction_timeout = std::max(p.auction_timeout, to_.auction_duration + heartbeat);
  to_.execution_timeout = std::max(p.execution_timeout, heartbeat + 1);
  to_.coalition_countdown = std::max(p.coalition_countdown, heartbeat);
  to_.leader_countdown = std::max(p.leader_countdown, heartbeat);
  to_.member_timeout = std::max(p.member_timeout, heartbeat);
  to_.understaffed_timeout = std::max(p.understaffed_timeout, 2 * heartbeat);
  to_.sync_window = std::max(to_.sync_window, heartbeat_for(ro().sync_miss));
  to_.sync_hold = std::max(to_.sync_hold, heartbeat);  // syncs of a live leader may miss so long
}

// Events of the robot's own task: done (find: object found, push: block in its slot) completes
// the task; stuck gives it up.
void Agent::absorb_body() {
  const BodyReport& body = in_.body;
  for (const ObjectSighting& sighting : body.sightings) {
    learn_object_position(sighting.object, sighting.position, step_);
  }
  absorb_own_task_event();
  if (!robust(ro().relay_dependency_completions)) return;
  for (TaskId seen : body.observed_done) {
    if (!valid_task(seen) || completed(seen)) continue;
    if (seen == st_.executing) {
      finish_own_task(seen);  // its own goal, seen: announced as the body's done would be
    } else {
      mark_completed(seen);
    }
  }
}

void Agent::absorb_own_task_event() {
  const BodyReport& body = in_.body;
  if (body.task == kNone || body.task != st_.executing || !valid_task(body.task)) return;
  if (body.task_state == BodyTaskState::done) {
    if (body.has_object_estimate) {
      learn_object_position(task(body.task).object, body.object_estimate, step_);
    }
    finish_own_task(body.task);
  } else if (body.task_state == BodyTaskState::stuck) {
    const TaskId stuck_task = body.task;
    if (st_.role == Role::leader) cancel_coalition();
    if (st_.role == Role::member) leave_coalition(true);
    if (task(stuck_task).kind == TaskKind::push && robust(ro().stale_evidence_filter)) {
      distrust_object(task(stuck_task).object);
    }
  }
}

// A push got stuck: the block is not where this robot believed. Its estimate is demoted so that
// any estimate from another robot replaces it, and the finders are asked for theirs.
void Agent::distrust_object(ObjectId object) {
  if (object < 0 || object >= static_cast<ObjectId>(st_.objects.size())) return;
  st_.objects[static_cast<std::size_t>(object)].step = -1;
  for (const Task& t : model_.mission->tasks) {
    if (t.kind == TaskKind::find && t.object == object) {
      belief(t.id).last_query_step = step_;
      query(t.id);
    }
  }
}

void Agent::finish_own_task(TaskId id) {
  drop_role();
  mark_completed(id);
  TaskBelief& b = belief(id);
  b.own_completion = true;
  int repeats = robust(true) ? std::max(1, ro().completed_repeats) : 1;
  // Robust adaptive_timeouts: repeated completions (completed_repeats > 1) go on until a receiver
  // misses every copy with probability below false_alarm, as a live peer's heartbeats would.
  if (robust(ro().adaptive_timeouts) && repeats > 1) {
    repeats = std::max(repeats, steps_for_heartbeat(ro().false_alarm));
  }
  b.announce_left = repeats;
  const auto at = std::lower_bound(st_.announcing.begin(), st_.announcing.end(), id);
  if (at == st_.announcing.end() || *at != id) st_.announcing.insert(at, id);
}

}  // namespace detail
}  // namespace cobuild::coord
