#pragma once
// Randomized torture (docs/torture.md): random missions (task DAGs with hard and soft
// dependencies, capabilities, robot counts), random feasible teams and arenas, random radio and
// fault models, each a real scene file run through the normal loader, checked for safety on
// every step and for liveness where it stays feasible; a failure is shrunk to a minimal scene.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cobuild/sim/faults.hpp"
#include "cobuild/sim/radio.hpp"
#include "cobuild/sim/run.hpp"

namespace cobuild::sim {

// The generator's ranges: the limits of what a random mission may hold.
struct TortureRanges {
  int min_robots = 2;
  int max_robots = 8;
  int max_objects = 5;
  int max_push_robots = 3;       // the heaviest block kind's crew
  double soft_dependency = 0.3;  // probability a task gets a soft dependency on an earlier one
  double hard_dependency = 0.3;  // probability a push gets a hard dependency on an earlier push
  double max_loss = 0.9;         // mean loss drawn in [0, max_loss]
  int max_delay = 4;             // steps
  int max_failures = 2;          // per wave
  int base_steps = 100;          // the step budget's margin (mission_step_budget)
  // Liveness is checked in missions that stay feasible with mean loss at most this.
  double liveness_max_loss = 0.3;
};

// One object of a mission: its block kind (index into the kinds A, B, C: 1, 2, 3 robots) and
// whether it is pushed into a slot (else only found).
struct TortureObject {
  int kind = 0;
  bool pushed = true;
  double x = 0.0, y = 0.0;  // m, the region's centre
};

struct TortureTask {
  bool push = false;
  int object = 0;
  std::vector<int> hard;  // task indices
  std::vector<int> soft;
  int robots = 1;
  bool lift = false;  // needs the rare capability "lift" besides "arm"
};

struct TortureRobot {
  // Capabilities: a camera, "blob_finder" (finds; the backends see blocks only with it), arm
  // (pushes), lift (heavy pushes).
  bool eye = true;
  bool arm = true;
  bool lift = false;
  double x = 0.0, y = 0.0;  // m
};

// A generated mission: everything its scene file says.
struct TortureMission {
  std::uint64_t seed = 1;             // the run's seed
  double width = 12.0, height = 9.0;  // m
  std::vector<TortureRobot> robots;
  std::vector<TortureObject> objects;
  std::vector<TortureTask> tasks;
  RadioParams radio;
  FaultParams faults;
  int max_steps = 200;
};

// Mission `index` of the torture run seeded `seed` (the same pair gives the same mission).
TortureMission generate_mission(std::uint64_t seed, int index, const TortureRanges& ranges);
// The step budget of a mission (docs/torture.md): base_steps plus the steps of doing its tasks one
// at a time (each task's auction and offer under the mission's loss, the travel to it from
// anywhere in the arena, its work), plus a recovery per scheduled crash.
int mission_step_budget(const TortureMission& mission, const TortureRanges& ranges);
// Its scene file (TOML), loadable by load_scene / parse_scene.
std::string mission_scene_text(const TortureMission& mission, const std::string& name);

// What a liveness failure is, from reruns of its mission with 4 times its step budget
// (docs/torture.md): `slow` completes then; else, with a perfect radio (no loss, delay,
// duplication, reordering) and its crashes, `stuck_radio` completes but not without the crashes
// under its own radio, `stuck_radio_crashes` completes either way (the wedge takes both);
// `stuck_crashes` completes only without the crashes, and `stuck` completes with neither.
enum class LivenessClass : std::uint8_t {
  none,
  slow,
  stuck_radio,
  stuck_radio_crashes,
  stuck_crashes,
  stuck
};
std::string_view liveness_class_name(LivenessClass c);

// What one mission's run gave.
struct TortureOutcome {
  bool loaded = true;      // the loader accepted the scene (false: a generator defect)
  std::string load_error;  // the loader's message when not
  std::vector<InvariantViolation> safety;  // violations other than liveness
  // Feasible by capabilities, but what a remaining task needs known (a dependency's completion,
  // its block's position) died with the crashed robots: liveness is not asked of it.
  bool knowledge_lost = false;
  bool liveness_checked = false;
  bool liveness_failed = false;
  LivenessClass liveness_class = LivenessClass::none;  // of a liveness failure
  bool completed = false;
  int steps = 0;
};

TortureOutcome run_torture_mission(const TortureMission& mission, BackendKind backend,
                                   const TortureRanges& ranges);
// The class of a liveness failure of `mission` (reruns it up to four times; `runs`, when given,
// counts them).
LivenessClass classify_liveness_failure(const TortureMission& mission, BackendKind backend,
                                        const TortureRanges& ranges, int* runs = nullptr);

// The smallest mission found, by dropping tasks, objects and robots and simplifying the radio and
// faults, that still fails as `outcome` did (a safety violation of the same invariant, or a
// liveness failure of the same class when `outcome` has one); `tries` counts the runs it took.
TortureMission shrink_mission(const TortureMission& mission, BackendKind backend,
                              const TortureRanges& ranges, const TortureOutcome& outcome,
                              int& tries);

}  // namespace cobuild::sim
