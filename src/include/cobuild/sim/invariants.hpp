#pragma once
// Invariants of a run, checked after every step (tests, --check-invariants, Debug builds).
#include <span>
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
  long receptions = 0;                            // this step's medium
  long delivered = 0;
  long lost = 0;
};

class InvariantChecker {
 public:
  explicit InvariantChecker(const coord::Mission& mission);

  // The invariants:
  // - roles: a robot is in at most one of auctioneer / leader / member, and a robot executing a
  //   task holds the leader or member role of that very task (the paper's executor of a
  //   single-robot task is the leader of its own coalition);
  // - no live robot executes a task before its hard dependencies are physically done;
  // - no push completes before its soft dependencies are done;
  // - no task completes twice;
  // - a push only progresses with at least its required number of live members that execute it
  //   with push_enabled, and only such robots push;
  // - receptions = delivered + lost.
  std::vector<InvariantViolation> check(const StepFacts& facts);

 private:
  const coord::Mission* mission_;
  std::vector<int> completions_;  // per task
};

}  // namespace cobuild::sim
