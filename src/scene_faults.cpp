// The scene's [faults] table: the crash schedule (docs/faults.md). Scenes of the old two keys
// (failures, fail_step) load as they always did.
#include "cobuild/sim/faults.hpp"
#include "cobuild/sim/scene.hpp"
#include "scene_internal.hpp"

namespace cobuild::sim::scene_detail {
namespace {

FaultTarget read_target(const Table& faults, FaultTarget fallback) {
  if (!faults.has("target")) return fallback;
  const std::string name = faults.required_string("target");
  for (const FaultTarget target :
       {FaultTarget::random, FaultTarget::leaders, FaultTarget::auctioneers}) {
    if (name == fault_target_name(target)) return target;
  }
  faults.fail("target", "unknown fault target '" + name +
                            "'; expected \"random\", \"leaders\" or \"auctioneers\"");
}

void read_given_crashes(const Table& faults, int robots, FaultParams& params) {
  const toml::array* array = faults.array("crash", "an array of tables ({step = S, robot = R})");
  if (array == nullptr) return;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const Table crash =
        array_table(faults.source(), (*array)[i],
                    faults.field("crash") + "[" + std::to_string(i) + "]", {"step", "robot"});
    ScheduledCrash given;
    given.step = crash.required_integer("step", Bounds::closed(1, kMaxSteps));
    given.robot = crash.integer("robot", coord::kNone, Bounds::closed(0, robots - 1));
    for (const ScheduledCrash& other : params.crashes) {
      if (given.robot != coord::kNone && other.robot == given.robot) {
        crash.fail("robot", "robot " + std::to_string(given.robot) +
                                " is given twice; a robot crashes once");
      }
    }
    params.crashes.push_back(given);
  }
}

}  // namespace

void read_faults(const Table& top, int robots, FaultParams& params) {
  const auto faults = top.table(
      "faults", {"failures", "fail_step", "target", "waves", "wave_interval", "spread", "crash"});
  if (!faults) return;
  params.failures = faults->integer("failures", params.failures, Bounds::non_negative());
  if (params.failures > robots) {
    faults->fail("failures", "expected at most the team's " + std::to_string(robots) +
                                 " robots, got " + std::to_string(params.failures));
  }
  // Steps count from 1: a crash at step 0 would never happen (the run refused it, unlocated).
  params.fail_step = faults->integer("fail_step", params.fail_step, Bounds::closed(1, kMaxSteps));
  params.target = read_target(*faults, params.target);
  params.waves = faults->integer("waves", params.waves, Bounds::closed(1, robots));
  params.wave_interval =
      faults->integer("wave_interval", params.wave_interval, Bounds::closed(1, kMaxSteps));
  params.spread = faults->integer("spread", params.spread, Bounds::closed(0, kMaxSteps));
  read_given_crashes(*faults, robots, params);
  if (const int total = scheduled_crashes(params); total > robots) {
    const std::string key = faults->has("crash") ? "crash" : "waves";
    faults->fail(key, "the schedule crashes " + std::to_string(total) + " robots (failures " +
                          std::to_string(params.failures) + " x waves " +
                          std::to_string(params.waves) + " + " +
                          std::to_string(params.crashes.size()) +
                          " given); expected at most the team's " + std::to_string(robots));
  }
}

}  // namespace cobuild::sim::scene_detail
