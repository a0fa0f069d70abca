#pragma once
// The safety checker: invariants of a run, checked after every step (tests, sweeps,
// `cobuild run --check-invariants`, Debug builds), and the liveness check at the end of a run.
// Every invariant here can fail: tests/sim/invariants_test.cpp builds a violating history of hand-
// made agent states for each and sees it caught.
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "cobuild/coord/agent.hpp"
#include "cobuild/physics/backend.hpp"
#include "cobuild/sim/run.hpp"

namespace cobuild::sim {

// Everything one step leaves behind that the invariants talk about.
struct StepFacts {
  int step = 0;
  std::span<const coord::AgentState> agents;      // id order, after decide
  std::span<const bool> alive;                    // id order, during decide and act
  std::span<const coord::Command> commands;       // id order, this step's (crashed: default)
  std::span<const bool> done_before;              // per task, physical truth before act
  std::span<const bool> done_after;               // per task, physical truth after act
  std::span<const physics::PushProgress> pushes;  // pushes whose block moved in act
  // This step's medium phase: the messages due (sent in an earlier step) and one reception per
  // attempt to deliver one of them (Reception::message indexes `messages`) to a live robot.
  std::span<const coord::Message> messages;
  std::span<const Reception> receptions;
};

// The invariant names (InvariantViolation::invariant).
namespace invariant {
inline constexpr std::string_view two_leaders = "two_leaders";
inline constexpr std::string_view two_coalitions = "two_coalitions";
inline constexpr std::string_view member_follows_crashed_leader = "member_follows_crashed_leader";
inline constexpr std::string_view false_completion = "false_completion";
inline constexpr std::string_view execution_role = "execution_role";
inline constexpr std::string_view capability = "capability";
inline constexpr std::string_view hard_dependency = "hard_dependency";
inline constexpr std::string_view soft_dependency = "soft_dependency";
inline constexpr std::string_view completed_twice = "completed_twice";
inline constexpr std::string_view push_without_sync = "push_without_sync";
inline constexpr std::string_view liveness = "liveness";
}  // namespace invariant

// The step bounds of the invariants that allow a protocol some time, from the agent parameters.
// A timeout the robust variant adapts to the loss rate (adaptive_timeouts) is taken at its largest
// value: adapted(x) = max(x, robust.max_adaptive_steps + 1) (the agent caps every adapted timeout
// at max_adaptive_steps, the execution timeout at one more); otherwise adapted(x) = x.
struct InvariantBounds {
  // adapted(execution_timeout) + adapted(auction_duration): the time the protocol gives a silent
  // executor before another robot may take its task over (its belief returns to free, then one
  // auction).
  int two_leaders = 0;
  // offer_validity + max(adapted(member_timeout), adapted(leader_countdown)) + 2. A robot is
  // listed by two leaders when one of them lists it without it (one robot has one role): a new
  // leader lists the robots it offered places to at once, and an offered robot may weigh the offer
  // for offer_validity steps before it leaves its old coalition; a leader then gives up a member
  // it no longer hears after the member timeout (or, in the paper variant when too few members
  // would stay, cancels the unsynchronised coalition after its countdown); +1 for the member's
  // last update still in flight, +1 for the step the leader notices.
  int two_coalitions = 0;
  // adapted(coalition_countdown) + 3: the member's countdown runs from the leader's last sync,
  // which arrives one step after it is sent (+1), and a leader query's round trip (+2) may be
  // pending when it runs out.
  int crashed_leader = 0;
};
InvariantBounds invariant_bounds(const coord::AgentParams& params);
// The same for a medium whose deliveries may be up to `oldest_delivery` steps old (1: always the
// next step), late = oldest_delivery - 1: two_coalitions grows by late (the member's last update
// in flight), crashed_leader by 3 * late (the leader's last sync in flight and a leader query's
// round trip, two deliveries).
InvariantBounds invariant_bounds(const coord::AgentParams& params, int oldest_delivery);
// The age of the oldest copy a medium delivers: max_delay, twice that with duplication (a
// duplicate comes up to max_delay steps after a copy that took up to max_delay).
int oldest_delivery(int max_delay, double duplicate);

// The invariants, checked every step (robots are live ones unless said otherwise; a robot's
// beliefs are its AgentState after decide, "done" is the backend's physical truth):
// - two_leaders: two live robots lead one task (role leader, role_task T) at once, and over the
//   time they have both led it there were more than bounds.two_leaders steps in which one of them
//   received a message the other sent as T's leader (execution, sync or max cost with itself as
//   leader) while both still led T afterwards. The parallel-execution precaution resolves the
//   pair at the first such step (paper: the robot that hears cancels; robust yield_parallel: the
//   larger id yields when it hears the smaller), so the bound is generous. Steps in which neither
//   hears the other do not count: two leaders that cannot know of each other (at 100 % loss every
//   robot leads alone) are not a defect of the protocol. Reported once per pair and episode.
// - two_coalitions: a live robot is listed in the coalitions (AgentState::coalition, the leader
//   included) of two different live leaders for more than bounds.two_coalitions consecutive
//   steps. Reported once per robot, leader pair and episode.
// - member_follows_crashed_leader: a live robot is a member (role member) of a coalition whose
//   leader (AgentState::leader) has crashed for more than bounds.crashed_leader consecutive steps.
//   Reported once per member and episode.
// - false_completion: a live robot believes a task completed (tasks[T].status == completed) that
//   is not done in the world, neither before nor after this step's act. Completion is final, so
//   this must never happen. Reported once per robot, task and episode.
// - execution_role: a live robot commands its body to execute a task (Command::task) other than
//   the task of its leader or member role (an auctioneer or idle robot executes nothing), or holds
//   a role of no task. Reported once per robot and episode.
// - capability: a live robot executes a task its capabilities (the team's RobotSpec) do not
//   cover. Reported once per robot, task and episode.
// - hard_dependency: a live robot executes a task before its hard dependencies are done.
//   Reported once per task and episode.
// - soft_dependency: a task (any kind, finds included) becomes done while one of its soft
//   dependencies is not done.
// - completed_twice: a task becomes done a second time.
// - push_without_sync: a push progresses with fewer than its required number of live robots
//   that execute it with push_enabled, or a crashed or unsynchronised robot pushes.
// And at the end of a run (check_liveness):
// - liveness: with no loss and no crash, a mission the team can do does not complete within the
//   scene's step budget (checked only when the run was given the whole budget).
class InvariantChecker {
 public:
  // `params` as the run uses them (the variant resolved); `team` in id order.
  InvariantChecker(const coord::Mission& mission, std::span<const coord::RobotSpec> team,
                   const coord::AgentParams& params, int oldest_delivery = 1);

  std::vector<InvariantViolation> check(const StepFacts& facts);
  const InvariantBounds& bounds() const { return bounds_; }

 private:
  struct Episode {
    int since = 0;          // first step of the episode
    int last = 0;           // last step it was seen in
    int count = 0;          // steps (two_leaders: informed steps) so far
    bool reported = false;  // reported once per episode
  };
  // (invariant index, robot a, robot b, task): one episode key; -1 where a part does not apply.
  using Key = std::tuple<int, int, int, int>;
  // Advances the episode of `key` by one step (`counts`: whether this step counts) and returns
  // it; an episode not seen in the previous step starts over.
  Episode& advance(const Key& key, int step, bool counts = true);

  coord::Mission mission_;
  std::vector<coord::RobotSpec> team_;
  InvariantBounds bounds_;
  std::vector<int> completions_;  // per task
  std::map<Key, Episode> episodes_;
  // Lists check() fills every step, kept for their storage.
  struct Scratch {
    std::vector<std::vector<coord::RobotId>> leaders;    // per task
    std::vector<std::vector<coord::RobotId>> executors;  // per task
    std::vector<std::vector<coord::RobotId>> listed_by;  // per robot
    std::vector<coord::RobotId> coalition;
  };
  Scratch scratch_;
};

struct LivenessFacts {
  bool completed = false;
  int steps = 0;               // steps run
  int max_steps = 0;           // the run's step limit
  int budget = 0;              // the scene's step budget (limits.max_steps)
  double loss = 0.0;           // the medium's loss rate
  int crashed = 0;             // robots crashed
  bool feasible = true;        // the team can do the mission at all
  std::span<const bool> done;  // per task, physical truth at the end
};

// The liveness violation of a finished run, if any (see InvariantChecker).
std::vector<InvariantViolation> check_liveness(const coord::Mission& mission,
                                               const LivenessFacts& facts);

}  // namespace cobuild::sim
