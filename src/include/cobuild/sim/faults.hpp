#pragma once
// Crash-stop fault injection (docs/faults.md): which robots crash and when, drawn from the run's
// seed. The injector is harness code: it may read the agents' state to aim at leaders or
// auctioneers; no robot ever reads the schedule.
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "cobuild/coord/agent.hpp"
#include "cobuild/coord/random.hpp"
#include "cobuild/coord/types.hpp"

namespace cobuild::sim {

// Whom a crash that names no robot picks, among the robots alive at its step.
enum class FaultTarget : std::uint8_t {
  random,       // uniformly (the paper's, and the default)
  leaders,      // a robot leading a coalition at that step (else a random one)
  auctioneers,  // a robot in the middle of its own auction at that step (else a random one)
};
std::string_view fault_target_name(FaultTarget target);

// One crash at a given step: of `robot`, or (robot = kNone) of one picked by the target.
struct ScheduledCrash {
  int step = 0;
  coord::RobotId robot = coord::kNone;
};

struct FaultParams {
  int failures = 0;    // robots crashed in each wave, picked by `target`
  int fail_step = 25;  // step of the first wave (the paper's 25)
  FaultTarget target = FaultTarget::random;
  int waves = 1;           // waves of `failures` crashes
  int wave_interval = 25;  // steps from one wave to the next
  int spread = 0;          // steps: each crash of a wave at its step + 0..spread, uniformly
  std::vector<ScheduledCrash> crashes;  // crashes at given steps, besides the waves
};

// Robots crashed over the whole schedule (the waves' and the given ones).
int scheduled_crashes(const FaultParams& faults);
// The last step any crash may happen in (0: none scheduled).
int last_crash_step(const FaultParams& faults);

// `failures` distinct robots of 0..robots-1, uniformly without replacement from
// Stream::faults of `seed`, in id order. Throws std::invalid_argument unless
// 0 <= failures <= robots.
std::vector<coord::RobotId> pick_crashes(std::uint64_t seed, int robots, int failures);

// The schedule of one run, played step by step.
class FaultInjector {
 public:
  // Throws std::invalid_argument when the schedule crashes more robots than the team has.
  FaultInjector(const FaultParams& faults, int robots, std::uint64_t seed);

  // The robots that crash at the start of `step` (id order within a wave's draw), given the
  // agents' states after the previous step and who is alive; each is alive until now.
  std::vector<coord::RobotId> crashes_at(int step, std::span<const coord::AgentState> agents,
                                         std::span<const bool> alive);
  // Crashes that hit a robot of their target kind (leaders, auctioneers) so far.
  int aimed() const { return aimed_; }

 private:
  struct Slot {
    int step = 0;
    coord::RobotId robot = coord::kNone;  // kNone: picked by target at the step
  };
  coord::RobotId pick(std::span<const coord::AgentState> agents, std::span<const bool> alive,
                      const std::vector<coord::RobotId>& taken);

  FaultTarget target_;
  std::vector<Slot> slots_;  // by step, then in schedule order
  std::size_t next_ = 0;
  coord::Rng target_rng_;
  int aimed_ = 0;
};

}  // namespace cobuild::sim
