#pragma once
// The agent's step, split by concern over several files:
//   agent.cpp      step order (Fig. 3 routine duties), body events, sending, effective timeouts
//   knowledge.cpp  world knowledge: task FSM of Fig. 2, robot models, message handling, precautions
//   auction.cpp    auction negotiation of III.E (announce, bid, deadline, rank, offer, conflicts)
//   coalition.cpp  coalition roles, synchronisation and coalition maintenance of III.F
//   selection.cpp  action selection of Fig. 4, completion announcements, the command
//   queries.cpp    the query duty of Fig. 3 and the answers to queries
#include <algorithm>
#include <vector>

#include "cobuild/coord/agent.hpp"
#include "cobuild/coord/cost.hpp"

namespace cobuild::coord::detail {

// Fills state.object_task_start and object_tasks from the mission.
void index_object_tasks(const AgentModel& model, AgentState& state);
// Fills state.dependent_start and dependents from the mission.
void index_dependents(const AgentModel& model, AgentState& state);
// Fills the lists kept with the task beliefs (completed_flags to claimed) from the beliefs.
void index_beliefs(AgentState& state);
// Fills state.open_capable_tasks from the mission and the robot's capabilities.
void index_capable_tasks(const AgentModel& model, AgentState& state);

// Bit sets of tasks (AgentState::completed_words, Message::queried_words): task t is bit t % 64
// of word t / 64.
inline std::size_t task_words(std::size_t tasks) {
  return (tasks + 63) / 64;
}
inline void set_task_bit(std::vector<std::uint64_t>& words, TaskId id) {
  words[static_cast<std::size_t>(id) / 64] |= std::uint64_t{1}
                                              << (static_cast<std::size_t>(id) % 64);
}
inline bool task_bit(const std::vector<std::uint64_t>& words, TaskId id) {
  const auto at = static_cast<std::size_t>(id);
  return at / 64 < words.size() && ((words[at / 64] >> (at % 64)) & 1) != 0;
}

// Cost a leader advertises when its coalition has open slots (robust open_slots).
inline constexpr double kOpenSlotCost = 1e9;

class Agent {
 public:
  Agent(const AgentModel& model, AgentState& state, const StepInput& input,
        std::vector<Message>& outbox, Command& command)
      : model_(model),
        st_(state),
        in_(input),
        outbox_(outbox),
        command_(command),
        step_(input.step) {}
  void run();

 private:
  // agent.cpp
  bool robust(bool option) const {
    return model_.params.variant == ProtocolVariant::robust && option;
  }
  const RobustOptions& ro() const { return model_.params.robust; }
  const Task& task(TaskId id) const { return model_.mission->tasks[static_cast<std::size_t>(id)]; }
  TaskBelief& belief(TaskId id) { return st_.tasks[static_cast<std::size_t>(id)]; }
  const TaskBelief& belief(TaskId id) const { return st_.tasks[static_cast<std::size_t>(id)]; }
  RobotBelief& robot(RobotId id) { return st_.robots[static_cast<std::size_t>(id)]; }
  bool valid_task(TaskId id) const {
    return id >= 0 && id < static_cast<TaskId>(model_.mission->tasks.size());
  }
  bool valid_robot(RobotId id) const {
    return id >= 0 && id < static_cast<RobotId>(st_.robots.size());
  }
  RobotId self() const { return model_.self.id; }
  Message make(MessageType type, TaskId task_id, RobotId receiver = kBroadcast) const;
  void send(Message message);
  double estimated_loss() const;
  int steps_for_heartbeat(double miss) const;
  void compute_timeouts();
  void absorb_body();
  void absorb_own_task_event();
  void finish_own_task(TaskId id);
  void distrust_object(ObjectId object);
  bool executing_role() const { return st_.role == Role::leader || st_.role == Role::member; }

  // knowledge.cpp
  void handle(const Message& m);
  void note_sender(const Message& m);
  void learn_object(const Message& m);
  void learn_object_position(ObjectId object, Vec2 position, int sensed_step);
  void attach_object(Message& m, TaskId id) const;
  void attach_completed_deps(Message& m, TaskId id) const;
  bool object_known(ObjectId object) const {
    return object >= 0 && object < static_cast<ObjectId>(st_.objects.size()) &&
           st_.objects[static_cast<std::size_t>(object)].known;
  }
  void set_status(TaskId id, TaskStatus status, RobotId holder);
  void note_held(TaskId id);
  void mark_completed(TaskId id);
  void infer_hard_deps(TaskId id);
  void note_executor(RobotId robot_id, TaskId id);
  void expire_beliefs();
  bool hard_deps_done(TaskId id) const;
  bool completed(TaskId id) const { return st_.completed_flags[static_cast<std::size_t>(id)] != 0; }
  int robot_models() const;
  void on_execution_news(const Message& m);
  void on_warning(const Message& m);
  void on_completed(const Message& m);
  void second_hand_execution(TaskId id, RobotId leader, int evidence_step);
  void resolve_parallel_execution(RobotId other_leader);

  // auction.cpp
  void start_auction(TaskId id);
  void announce_auction();
  void on_auction(const Message& m);
  void on_bid(const Message& m);
  void on_auction_cancel(const Message& m);
  void on_offer(const Message& m);
  void auction_duties();
  void cancel_auction(bool broadcast);
  void finish_auction();
  void back_off();
  void send_bid(TaskId id, RobotId auctioneer, int auction_id);
  void resend_open_bids();
  bool bid_open(const OpenBid& o, int step) const;
  bool recently_executing_other(RobotId robot_id, TaskId id) const;

  // coalition.cpp
  void become_leader(TaskId id, const std::vector<RobotId>& coalition);
  void become_member(TaskId id, RobotId leader, const std::vector<RobotId>& coalition);
  void leader_duties();
  void member_duties();
  void cancel_coalition();
  void leave_coalition(bool tell_leader);
  void drop_role();
  void release_member(std::size_t index);
  bool release_surplus(int required);
  void hand_over();
  void on_handover(const Message& m);
  bool handover_implied(const Message& m) const;
  void add_member(RobotId robot_id, double cost);
  void on_coalition_message(const Message& m);
  void adopt_standing_offer(const Message& m);
  bool join_pending_elsewhere(TaskId id, RobotId leader) const;
  bool heard_again_after_silent_leave(const Message& m) const;
  bool adopt_from_leader_query(const Message& m);
  void refresh_coalition_summary();
  double coalition_max_cost() const;
  bool release_for_blocking_dependency();
  TaskId open_blocking_dependency(TaskId id) const;
  int free_robots_outside(TaskId blocking, const CapabilitySet& needed) const;
  bool coalition_can_do(TaskId id) const;
  bool merge_into_understaffed();

  // queries.cpp
  void send_queries();
  void query(TaskId id);
  // Inline: the query walk asks it of most tasks, and most robots execute nothing.
  bool soft_dependency_of_own_task(TaskId id) const {
    if (st_.executing == kNone) return false;
    const std::vector<TaskId>& deps = task(st_.executing).soft_deps;
    return std::find(deps.begin(), deps.end(), id) != deps.end();
  }
  bool answer(TaskId id, StatusAnswer& out) const;
  void on_query(const Message& m);
  void on_query_batch(const Message& m);
  void answer_listed(const std::vector<TaskId>& asked, std::vector<StatusAnswer>& answers) const;
  void answer_set(const std::vector<std::uint64_t>& asked,
                  std::vector<StatusAnswer>& answers) const;
  void on_status_reply(const Message& m);
  void on_status_answer(const StatusAnswer& answer);

  // formation.cpp
  void formation_for(TaskId id);
  void absorb_body_formation();
  void attach_formation(Message& m) const;
  void learn_formation(const Message& m);
  void note_regrip_request(const Message& m);
  void command_formation(Command& c);
  void attach_body_status(Message& m) const;
  void note_body_status(const Message& m);
  void command_partner_status(Command& c) const;
  void command_heard(Command& c) const;
  void learn_claim(const Message& m);
  void command_claims(Command& c) const;
  int coalition_rank_of(RobotId r) const;
  // dependencies.cpp: what a task waits on, through uncompleted tasks.
  template <class Match>
  TaskId first_waited_on(TaskId id, bool hard_roots, Match&& match) const;
  std::vector<bool> tasks_waited_on_by(TaskId id) const;
  std::vector<bool> tasks_waiting_on(TaskId dep) const;
  // selection.cpp
  void select_action();
  bool switch_from_current_task(bool unblocks, double best_cost);
  bool join_request_out_elsewhere(RobotId leader) const;
  bool can_do(TaskId id) const;
  bool feasible(TaskId id) const;
  double cost_for(TaskId id) const;
  void send_announcements();
  void build_command();
  const Message* valid_offer(TaskId id) const;

  const AgentModel& model_;
  AgentState& st_;
  const StepInput& in_;
  std::vector<Message>& outbox_;
  Command& command_;
  const int step_;
  // The timeouts in force, kept in the state from step to step: they change only with the loss
  // estimate they were adapted to.
  Timeouts& to_ = st_.timeouts;
  double& timeouts_loss_ = st_.timeouts_loss;
  bool synced_this_step_ = false;  // member: a sync from its leader arrived this step
  bool leader_heard_this_step_ = false;
  // robot_models(), counted once and then kept up to date by note_sender.
  int& robot_models_ = st_.known_robots;
  // Robust batch_queries: this step's queries, sent as one (its storage kept in the state).
  std::vector<TaskId>& query_batch_ = st_.query_batch;
};

// Depth-first over the uncompleted tasks `id` waits on: its soft dependencies (and its hard ones
// too when `hard_roots`), then both kinds below each, the last listed first. Returns the first
// task `match` accepts, kNone when none does.
template <class Match>
TaskId Agent::first_waited_on(TaskId id, bool hard_roots, Match&& match) const {
  if (!valid_task(id)) return kNone;
  // Most tasks wait on nothing: no walk, and nothing allocated for one.
  if (task(id).soft_deps.empty() && (!hard_roots || task(id).hard_deps.empty())) return kNone;
  std::vector<TaskId> stack(task(id).soft_deps.begin(), task(id).soft_deps.end());
  if (hard_roots) stack.insert(stack.end(), task(id).hard_deps.begin(), task(id).hard_deps.end());
  std::vector<bool> seen(model_.mission->tasks.size(), false);
  while (!stack.empty()) {
    const TaskId dep = stack.back();
    stack.pop_back();
    if (!valid_task(dep) || seen[static_cast<std::size_t>(dep)] || completed(dep)) continue;
    if (match(dep)) return dep;
    seen[static_cast<std::size_t>(dep)] = true;
    const Task& t = task(dep);
    stack.insert(stack.end(), t.soft_deps.begin(), t.soft_deps.end());
    stack.insert(stack.end(), t.hard_deps.begin(), t.hard_deps.end());
  }
  return kNone;
}

}  // namespace cobuild::coord::detail
