#pragma once
// One robot's coordination agent: world knowledge, roles, auctions, coalitions, precautions.
// Immutable model (AgentModel) apart from mutable state (AgentState); agent_step takes both and
// maps (inbox, body report) to (outbox, command), once per step. No clocks, files or threads.
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "cobuild/coord/body.hpp"
#include "cobuild/coord/inbox.hpp"
#include "cobuild/coord/message.hpp"
#include "cobuild/coord/mission.hpp"
#include "cobuild/coord/random.hpp"

namespace cobuild::coord {

// `paper`: the protocol as the paper writes it. `robust`: cobuild's improvements, measured side by
// side with the paper's in bench/results. Each improvement is its own switch in RobustOptions and
// only acts under the robust variant; the paper variant ignores all of them.
enum class ProtocolVariant : std::uint8_t { paper, robust };
std::string_view protocol_variant_name(ProtocolVariant variant);

// Differences of the robust variant from the paper, each a switch (bench/results/ablation_*.md
// measures each one off alone). Switches that changed nothing alone on either backend were merged
// into the related switch they now share; their old names still load as aliases of it.
// - adaptive_timeouts: every robot estimates the loss rate from the gaps in its peers' broadcast
//   sequence numbers; countdowns, heartbeat timeouts and auction deadlines grow so that a live
//   peer is wrongly given up with probability below `false_alarm`, and repeated completions
//   (completed_repeats > 1) go on until a receiver misses every copy with that probability
//   (paper: fixed values).
// - repeat_auction: the auctioneer re-announces every step until its deadline, bidders re-send
//   their bid every step until the deadline (and past it while they believe the auction open:
//   the extension's announcements may all be lost), and an auction short of bids is extended
//   auction_extensions times before it is cancelled (paper: one announcement, one bid, cancelled
//   at the first deadline).
// - repeat_offers: an auctioneer not in the coalition re-sends its offer until the leader is heard
//   executing, for at most offer_timeout steps; an offered leader never heard has declined or is
//   gone, and the auctioneer re-ranks the remaining bids (paper: one offer).
// - sync_as_offer: a sync or max-cost message listing a robot as member is a standing offer, so a
//   member that missed the offer or left too early re-joins a leader that is alive, and a leader
//   that missed its offer adopts the coalition its members name, or that a member's leader query
//   names (unless it left that task's coalition lately) (paper: only the offer counts).
// - completed_repeats: completions are broadcast this many steps in a row (paper: once); 1 is
//   the paper's single try.
// - answer_queries_with_completions: every robot that knows a task is completed answers queries
//   about it (paper: only the executor answers).
// - sync_window: the leader synchronises when every member was heard within the last window
//   steps, not only since the previous sync; 0 is the paper's rule.
// - leader_liveness (aliases leader_alive_resets_countdown, broadcast_leave,
//   deny_stale_leader_queries): what a member knows of its leader's liveness goes further than
//   the paper's syncs. Any message from the leader (sync, max cost, reply) keeps a member in the
//   coalition, though pushing still needs a recent sync (paper: only a sync resets it); a member
//   leaving a silent leader tells everybody, so robots that also lost that leader free the task
//   at once (paper: the leave goes to the leader only); a robot asked about a coalition it no
//   longer leads answers with a cancel, so the member stops waiting (paper: no answer).
// - resolve_contention (aliases yield_parallel, yield_concurrent_auctions, merge_understaffed,
//   retry_jitter): rivals yield by id instead of all cancelling or all waiting: of two
//   coalitions executing one task the one with the smaller leader id goes on (only the other
//   leader's own messages count as evidence); an auctioneer of a multi-robot task that hears a
//   winning auction (more robot models, then smaller id) of another task it can bid on gives its
//   own up; the leader of an understaffed coalition that hears another understaffed coalition of
//   a task it can do, led by a smaller id, cancels its own; and a failed auction or cancelled
//   coalition waits 0..auction_retry_jitter steps before the robot auctions again (paper: both
//   executors cancel, only auctions of one task are resolved, understaffed coalitions wait, the
//   next auction comes the next step).
// - open_slots (alias stable_leader): an understaffed coalition advertises an unbounded max cost,
//   so any capable idle robot may join it, and the leader is never replaced: it advertises the max
//   cost of its members only, so a joiner replaces the costliest member, and a single-robot
//   executor advertises none (paper: only robots cheaper than the max cost, which counts the
//   leader, may join; a costliest leader hands the coalition to its cheapest member).
// - busy_no_bid: robots locked in a coalition do not bid (paper: every valid receiver bids). It
//   costs completions at 80-90 % loss, but without it a locked member is drafted into a second
//   coalition and counted by two leaders at once.
// - release_failed_always: a failed member is released even when too few members remain, so its
//   slot reopens (paper: only "if there is enough number of members").
// - release_for_blocking_dependency: a leader whose coalition waits on a dependency (soft or
//   hard, transitively) that is free or under auction releases at once the members able to do
//   it that robots heard free outside the coalition cannot make up (at least one when it is
//   free), and cancels the coalition when it is wanted too; an idle robot takes such a
//   dependency before the task waiting on it, and does not take the waiting task while the
//   dependency is under auction; a released executor (of a single-robot task) takes a task its
//   own task waits on before any other and leaves its task for it whatever the costs, and never
//   leaves its task for one that waits on it (paper: the coalition waits).
// - situation_costs (aliases busy_cost_term, soft_wait_cost_term): the bid adds busy_cost while
//   the robot is locked in another coalition and soft_wait_cost per open soft dependency (paper:
//   energy + exchange cost).
// - rejoin_guard: a robot does not join or adopt a coalition of a task it left or was released
//   from in the last coalition_countdown steps, except that one that left because its leader
//   fell silent (its own countdown) may ask to join at once and takes a standing offer sent
//   after it left; and a robot whose last join request went to another leader within its member
//   timeout asks no other leader meanwhile, since that one counts it at once (paper: it may at
//   once, and ask any leader any step).
// - stale_evidence_filter (aliases ignore_stale_updates, distrust_stuck_estimate): evidence is
//   weighed by its age: second-hand execution beliefs (warnings, status replies) age from the
//   step of their evidence, no warning is raised on evidence older than the execution timeout, a
//   leader ignores accepts and updates its released member sent before the release, and a push
//   that got stuck demotes its object estimate and asks the finders (paper: any such message is
//   news, and an estimate stays until a newer one).
// - relay_dependency_completions (alias observe_completions): execution, sync and max-cost
//   messages list the soft dependencies of their task that the sender knows completed, receivers
//   take them as completed, and a push whose block the robot's own sensors see resting in its
//   slot is completed in its model (paper: only completion broadcasts and query answers inform;
//   "robots are not able to infer the state of others by observation").
// - focused_queries: a robot queries only the free tasks it can do and the soft dependencies of
//   its own task, these whatever it believes of them until it knows them completed (paper: "send
//   query messages for the tasks which are free", every one).
// - batch_queries: a robot sends the queries of one step as one message listing their tasks,
//   and answers such a query with one status reply listing what it knows of them, or not at all
//   (paper: a query message per free task, a reply per query). A team's traffic then grows with
//   the robots, not with robots times tasks; but one loss loses a whole batch, so it is off by
//   default (scenes run as they always did) and on in the scenes `cobuild generate` writes.
struct RobustOptions {
  bool adaptive_timeouts = true;
  double false_alarm = 0.01;   // accepted chance of giving up a live peer (adaptive timeouts)
  double auction_miss = 0.25;  // accepted chance a bidder's bid misses the deadline
  double sync_miss = 0.02;     // accepted chance a live member falls out of the sync window
  bool repeat_auction = true;
  int auction_extensions = 3;  // with repeat_auction
  bool repeat_offers = true;
  int offer_timeout = 8;  // steps an auctioneer keeps re-sending an unanswered offer
  bool sync_as_offer = true;
  int completed_repeats = 4;  // steps a completion is broadcast
  bool answer_queries_with_completions = true;
  int sync_window = 1;  // steps; 1 = heard this step, 0 the paper rule; adaptive may widen it
  bool leader_liveness = true;
  bool resolve_contention = true;
  bool open_slots = true;
  bool busy_no_bid = true;
  bool release_failed_always = true;
  bool release_for_blocking_dependency = true;
  bool situation_costs = true;
  bool rejoin_guard = true;
  bool stale_evidence_filter = true;
  bool focused_queries = true;
  bool relay_dependency_completions = true;
  bool batch_queries = false;
  int max_adaptive_steps = 30;  // cap of any adapted timeout

  // Every addition off and every repeat count at the paper's single try: the robust variant then
  // runs the paper's protocol (a test holds this), the baseline of the ablation.
  static RobustOptions paper_equivalent();
};

// Choices where the paper is silent, in both variants (see the .cpp files for details):
// - cost (cost.hpp): energy (reach + work) + task exchange cost; the robust variant adds its
//   situation terms (situation_costs);
// - object estimates travel with task messages, the most recently sensed wins;
// - the coalition's max cost is the largest cost of its robots, leader included; when the leader
//   is the costliest surplus robot it hands the coalition to its cheapest member (`handover`);
// - a single-robot task's executor advertises its cost in its execution heartbeat, so a cheaper
//   robot may join and take it over (the paper's Fig. 5 for coalitions of one);
// - locking: robots in a coalition of a multi-robot task are locked; an idle robot and the
//   executor of a single-robot task are released and run action selection every step, and the
//   executor switches (Fig. 4: cancel, leave) only to a candidate cheaper than its current task;
// - a member pushes while its last sync is at most sync_hold steps old (the robust variant
//   widens this to the silence after which its adapted timeouts give a live peer up).
// Timeouts are in steps (one step = one coordination period). The paper leaves their values open;
// these are cobuild's choices, each a scene parameter.
struct AgentParams {
  ProtocolVariant variant = ProtocolVariant::robust;
  int auction_duration = 2;      // steps from announce to deadline
  int execution_timeout = 10;    // no execution message this long: under_execution -> free
  int auction_timeout = 6;       // no auction news this long: under_auction -> free
  int coalition_countdown = 6;   // member: steps without sync before leaving
  int leader_countdown = 6;      // leader: steps without every member's update before cancel
  int leader_query_after = 2;    // member: steps of silence before a leader query
  int understaffed_timeout = 8;  // leader: steps with too few members before cancelling
  int recently_executing = 3;    // auctioneer skips bidders seen executing within this many steps
  double exchange_cost = 5.0;    // cost units added to a task other than the current one
  // Added by coord.
  int member_timeout = 6;       // leader: a member silent this long has failed
  int offer_validity = 3;       // steps a received offer stays a confirmed task
  int query_period = 3;         // steps between two queries of one free task
  double reach_weight = 1.0;    // cost units per m of path to the task
  double work_weight = 1.0;     // cost units per m-equivalent of work
  double busy_cost = 20.0;      // cost units added while locked in another coalition
  double soft_wait_cost = 5.0;  // cost units per soft dependency not completed (expected wait)
  // Robust resolve_contention: robots that start auctions in lockstep would pick each other for
  // their coalitions forever, so a failed auction waits a random 0..this many steps.
  int auction_retry_jitter = 3;
  int sync_hold = 2;  // member: steps a sync keeps it pushing (1: only the step it arrived)
  RobustOptions robust;
};

enum class Role : std::uint8_t { idle, auctioneer, leader, member };
std::string_view role_name(Role role);

// One robot's model of one task (FSM of Fig. 2).
struct TaskBelief {
  TaskStatus status = TaskStatus::free;
  int since_step = 0;       // step of the last message or event supporting `status`
  RobotId holder = kNone;   // auctioneer or leader the belief is about
  double max_cost = 0.0;    // coalition max cost last broadcast by its leader
  bool has_object = false;  // estimate of the task's object position
  Vec2 object;              // m
  // Added by coord.
  int max_cost_step = -1000;  // step of the last max cost / sync heard for the task
  int announce_left = 0;      // steps the robot still broadcasts the task's completion
  int last_query_step = -1000;
  bool own_completion = false;    // this robot's body completed it
  int left_step = -1000;          // step this robot last left or cancelled the task's coalition
  int silent_leave_step = -1001;  // step it last left it because its leader fell silent
  int holder_models = 0;          // under_auction: robot models its auctioneer announced
  int claimed_block = -1;         // its block, as the latest formation heard for it named it
  int claimed_step = -1000;       // step that formation's message was sent
};

// One robot's model of another robot.
struct RobotBelief {
  bool known = false;  // ever heard of (counts towards the robot-model number)
  int last_heard_step = -1;
  TaskId executing = kNone;  // task it was last seen executing
  int executing_step = -1;
  // Added by coord.
  int last_seq = -1;          // last broadcast sequence number heard from it
  int released_step = -1000;  // as leader: step this robot released it from its coalition
  // Its body on status_task, by its last execution / sync / max-cost message (see BodyReport).
  TaskId status_task = kNone;
  int status_step = -1000;
  Pose2 pose;  // m, rad, as it sent it
  BodyStatus status;
};

// An immutable value that copies share instead of duplicating: a team's agents read one mission
// and one team list, not a copy each (a thousand robots' copies of an 800-task mission were
// about 100 MB, walked by every agent step). Made from a value (one copy) or a pointer to one
// already shared.
template <class T>
class Shared {
 public:
  Shared() : value_(std::make_shared<const T>()) {}
  Shared(T value) : value_(std::make_shared<const T>(std::move(value))) {}  // NOLINT: implicit
  Shared(std::shared_ptr<const T> value)                                    // NOLINT: implicit
      : value_(value ? std::move(value) : std::make_shared<const T>()) {}
  const T& operator*() const { return *value_; }
  const T* operator->() const { return value_.get(); }

 private:
  std::shared_ptr<const T> value_;  // never null
};

struct AgentModel {
  RobotSpec self;
  Shared<Mission> mission;
  Shared<std::vector<RobotSpec>> team;
  AgentParams params;
  std::uint64_t seed = 0;  // added by coord: master seed of the run (jitter of auction retries)
};

// Timeouts in force (steps): the parameters, widened by the loss estimate under the robust
// variant's adaptive_timeouts.
struct Timeouts {
  int auction_duration = 2;
  int auction_timeout = 6;
  int execution_timeout = 10;
  int coalition_countdown = 6;
  int leader_countdown = 6;
  int member_timeout = 6;
  int understaffed_timeout = 8;
  int sync_window = 1;
  int sync_hold = 2;
};

// Internal negotiation and coalition bookkeeping lives in AgentState too; its first fields are
// the summary every other module reads (trace, metrics, render, invariants).
struct Bid {
  RobotId bidder = kNone;
  double cost = 0.0;
  int step = 0;
};

struct Auction {
  TaskId task = kNone;
  int auction_id = 0;
  int start_step = 0;
  int deadline_step = 0;
  std::vector<Bid> bids;
  // Added by coord.
  int robot_models = 0;   // robot models it announced (concurrent auctions compare these)
  int extensions = 0;     // deadlines extended so far (robust)
  bool offering = false;  // offer sent, re-sending it until the leader is heard
  int offer_step = 0;
  RobotId offered_leader = kNone;
  std::vector<RobotId> offered;  // leader first, then members by rank
};

// A bid this robot has open at some auctioneer (re-sent every step by the robust variant).
struct OpenBid {
  TaskId task = kNone;
  RobotId auctioneer = kNone;
  int auction_id = 0;
  int deadline_step = 0;
  int last_sent_step = -1000;
};

struct ObjectBelief {
  bool known = false;
  Vec2 position;  // m, estimated
  int step = -1;  // step the estimate was sensed (by this robot or the one it came from)
};

struct CoalitionMember {
  RobotId robot = kNone;
  double cost = 0.0;
  int last_update_step = 0;  // last execution/updated cost message from it
  bool updated_since_sync = false;
};

struct AgentState {
  // Summary.
  Role role = Role::idle;
  TaskId role_task = kNone;             // the task of the auctioneer / leader / member role
  TaskId executing = kNone;             // the task the body is told to execute (kNone: idle)
  RobotId leader = kNone;               // as member or leader: the coalition's leader
  std::vector<RobotId> coalition;       // as leader: members including itself, in id order
  bool synchronised = false;            // push_enabled of the last command
  std::vector<TaskBelief> tasks;        // indexed by task id
  std::vector<RobotBelief> robots;      // indexed by robot id
  std::vector<TaskId> bidding;          // tasks it has an open bid for, ascending
  std::vector<TaskId> completed_tasks;  // tasks it believes completed, ascending

  // Negotiation and coalition bookkeeping.
  int auction_counter = 0;
  Auction auction;                       // valid while role == auctioneer
  std::vector<CoalitionMember> members;  // as leader, id order
  int countdown = 0;                     // coalition countdown (member or leader)
  int last_leader_contact_step = 0;      // member: last message from the leader
  int understaffed_steps = 0;            // leader: consecutive steps below required count
  std::vector<Message> pending_offers;   // offers received and not yet decided
  double current_cost = 0.0;             // its cost for the executing task
  // Free to leave its task for a better one: idle, or executing a single-robot task. Robots in a
  // coalition of a multi-robot task are locked until their leader releases them.
  bool released = true;
  // Added by coord.
  std::vector<ObjectBelief> objects;  // indexed by object id
  std::vector<OpenBid> open_bids;
  int last_sync_step = -1000;  // member: last sync from its leader
  TaskId join_task = kNone;    // join request sent for this task
  RobotId join_leader = kNone;
  int join_step = -1000;
  int broadcast_seq = 0;                // own broadcasts so far
  long heard_broadcasts = 0;            // broadcasts received from peers
  long expected_broadcasts = 0;         // broadcasts peers sent since first heard
  int leader_since_step = 0;            // leader/member: step the role began
  int dependency_release_step = -1000;  // leader: last release for a blocking dependency
  RobotId handed_from = kNone;          // leader: the leader that handed it the coalition
  int auction_ready_step = 0;           // no new auction before this step (retry jitter)
  Rng rng;                              // jitter of auction retries (Stream::robot_agent)
  // Each object's tasks, in id order, those of object b at [object_task_start[b],
  // object_task_start[b + 1]) of object_tasks: made from the mission by make_agent_state.
  std::vector<int> object_task_start;
  std::vector<TaskId> object_tasks;
  // Each task's dependents (soft and hard, in task order), those of task d at
  // [dependent_start[d], dependent_start[d + 1]) of dependents: made by make_agent_state.
  std::vector<int> dependent_start;
  std::vector<TaskId> dependents;
  // The coalition's formation for formation_task (leader: its body's; member: its leader's last
  // heard), and, as leader, a re-grip asked for since the last command.
  Formation formation;
  TaskId formation_task = kNone;
  bool regrip_requested = false;
  // The timeouts of the last step and the loss estimate they were adapted to (-1: none yet).
  Timeouts timeouts;
  double timeouts_loss = -1.0;
  int known_robots = -1;  // robots it has a model of, kept from step to step (-1: not counted yet)
  std::vector<RobotId> heard_robots;  // the robots it heard at least once, ascending
  std::vector<TaskId> query_batch;    // robust batch_queries: a step's queries (storage reused)
  // Bookkeeping kept with the beliefs, so that a step visits only the tasks concerned:
  // completed_flags[t] is 1 when task t is believed completed (final, set with completed_tasks);
  // held_tasks lists at least the tasks under auction or under execution, each once (held_flags);
  // announcing lists the tasks whose completion it still broadcasts, claimed those it heard a
  // block claim for, both ascending. Made by make_agent_state.
  std::vector<std::uint8_t> completed_flags;
  // The same flags as a bit set (task t is bit t % 64 of word t / 64), so that a batch query's
  // bit set is intersected with them a word at a time.
  std::vector<std::uint64_t> completed_words;
  std::vector<std::uint8_t> held_flags;
  std::vector<TaskId> held_tasks;
  std::vector<TaskId> announcing;
  std::vector<TaskId> claimed;
  // The tasks its capabilities cover, in mission order, less those action selection found
  // completed (made by make_agent_state).
  std::vector<TaskId> open_capable_tasks;
};

AgentState make_agent_state(const AgentModel& model);

struct StepInput {
  int step = 0;
  Inbox inbox;  // viewed in place: it must outlive the agent_step it is given to
  BodyReport body;
};

struct StepOutput {
  std::vector<Message> outbox;
  Command command;
};

StepOutput agent_step(const AgentModel& model, AgentState& state, const StepInput& input);
// The same step, written into `outbox` (emptied first) and `command` (reset first), whose
// storage is reused from step to step.
void agent_step(const AgentModel& model, AgentState& state, const StepInput& input,
                std::vector<Message>& outbox, Command& command);

}  // namespace cobuild::coord
