#pragma once
// One run of a scene: the step loop of DESIGN.md (faults, medium, sense, decide, act, record).
#include <atomic>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cobuild/coord/agent.hpp"
#include "cobuild/physics/backend.hpp"
#include "cobuild/sim/scene.hpp"

namespace cobuild::sim {

enum class BackendKind : std::uint8_t { kinematic, box2d };
std::string_view backend_name(BackendKind kind);

struct RunConfig {
  BackendKind backend = BackendKind::kinematic;
  double loss = 0.0;   // the mean loss rate, whatever radio.model (radio.loss is not used)
  RadioParams radio;   // the loss model and impairments (docs/radio.md)
  int failures = 0;    // robots crashed per wave (faults.failures is not used)
  int fail_step = 25;  // step of the first wave (faults.fail_step is not used)
  FaultParams faults;  // target, waves, spread, given crashes (docs/faults.md)
  std::uint64_t seed = 1;
  int max_steps = 200;
  bool check_invariants = true;                   // sweeps, tests; `cobuild run` on request
  std::optional<coord::ProtocolVariant> variant;  // unset: the scene's agent.variant
  // Set: the run ends after the step in which it turns true (Ctrl-C), its observers ended as after
  // a whole run (a video gets its index).
  const std::atomic<bool>* stop = nullptr;
  // Set: each step's time is added to it, part by part (bench/scaling_bench.cpp); the run is
  // the same with or without it.
  physics::StepProfile* profile = nullptr;
};

// Scene defaults (radio, faults, limits) as a RunConfig.
RunConfig default_config(const Scene& scene);

// One attempt to deliver one message to one live receiver.
struct Reception {
  int message = 0;  // index into the step's sent messages
  coord::RobotId receiver = coord::kNone;
  bool delivered = false;
};

// One broken invariant (see invariants.hpp): the step it was seen in, the robots involved (id
// order; none when it is about the world), its short name and what exactly happened.
struct InvariantViolation {
  int step = 0;
  std::vector<coord::RobotId> robots;
  std::string invariant;  // e.g. "two_leaders" (cobuild::sim::invariant)
  std::string what;       // the detail
};

struct RunMetrics {
  bool completed = false;
  int steps = 0;         // completed: the step the mission completed in; else steps run
  long active_time = 0;  // robot-steps executing a task, waiting for synchronisation included
  long messages = 0;     // messages sent by agents
  long receptions = 0;   // delivery attempts to live receivers
  long delivered = 0;
  long lost = 0;
  long delayed = 0;       // receptions held back one step or more (radio.max_delay)
  long duplicated = 0;    // extra copies the medium made (radio.duplicate)
  long reordered = 0;     // copies delivered out of their send order in an inbox (radio.reorder)
  long expired = 0;       // held copies whose receiver had crashed when they came due
  double distance = 0.0;  // m, travelled by all robots
  std::vector<int> task_completed_step;  // per task, -1 when never completed
  std::vector<coord::RobotId> crashed;   // id order
  bool failed_leader = false;            // a crashed robot was a coalition leader at its crash
  int aimed_crashes = 0;                 // crashes that hit their target kind (faults.target)
  bool feasible = true;                  // the surviving team could still do the remaining mission
  std::uint64_t trace_hash = 0;
  std::vector<InvariantViolation> violations;
  bool interrupted = false;  // ended early by RunConfig::stop (no liveness verdict then)
};

// What an observer sees after each step.
struct StepView {
  int step = 0;
  double time = 0.0;  // s, simulated, at the end of the step
  const physics::WorldSnapshot* world = nullptr;
  std::span<const coord::AgentState> agents;  // id order (crashed robots keep their last state)
  std::span<const bool> alive;                // id order
  std::span<const coord::Message> sent;       // messages sent in this step's decide
  std::span<const Reception> receptions;      // deliveries made in this step's medium phase
  std::span<const coord::Message> delivered_messages;  // the messages those receptions carried
  std::span<const bool> truth_done;                    // per task, physical truth
  const RunMetrics* metrics = nullptr;                 // running totals
};

// The message `reception` carried (from view.delivered_messages); nullptr for a bad index.
inline const coord::Message* carried_message(const StepView& view, const Reception& reception) {
  if (reception.message < 0 ||
      static_cast<std::size_t>(reception.message) >= view.delivered_messages.size()) {
    return nullptr;
  }
  return &view.delivered_messages[static_cast<std::size_t>(reception.message)];
}

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_start(const Scene& scene, const RunConfig& config,
                        const physics::WorldSnapshot& initial) = 0;
  // Sink for sub-step samples inside act(); nullptr for none.
  virtual physics::SubstepSink* substep_sink() { return nullptr; }
  virtual void on_step(const StepView& view) = 0;
  virtual void on_end(const RunMetrics& metrics) = 0;
};

RunMetrics run_mission(const Scene& scene, const RunConfig& config, RunObserver* observer = nullptr,
                       std::vector<std::string>* trace = nullptr);  // event lines per step

}  // namespace cobuild::sim
