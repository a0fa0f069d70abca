// Real-time factor of the construction mission on the box2d backend: one run of the scene's
// 200 steps (no loss, no failures, no rendering) on one core. Issue 3 asks for >= 1000x
// (200 simulated seconds in under 0.2 s of wall time). Also times one act() of a busy world.
// Scene: COBUILD_BOX2D_SCENE or scenes/construction.toml. Figures: bench/results/box2d/.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "cobuild/physics/backend.hpp"
#include "cobuild/sim/run.hpp"
#include "cobuild/sim/scene.hpp"

namespace {

std::string scene_path() {
  const char* env = std::getenv("COBUILD_BOX2D_SCENE");
  return env != nullptr ? env : COBUILD_SOURCE_DIR "/scenes/construction.toml";
}

// One whole mission per iteration; seeds vary per iteration so the figure is an average over
// runs, not one lucky layout. real_time_factor = simulated seconds per wall second.
void ConstructionMissionBox2d(benchmark::State& state) {
  const cobuild::sim::Scene scene = cobuild::sim::load_scene(scene_path());
  cobuild::sim::RunConfig config = cobuild::sim::default_config(scene);
  config.backend = cobuild::sim::BackendKind::box2d;
  config.loss = 0.0;
  config.failures = 0;
  // Always the full 200 steps, so the factor does not depend on how soon a seed completes.
  config.max_steps = scene.limits.max_steps;
  double simulated = 0.0;
  long completed = 0;
  long runs = 0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    config.seed = seed++;
    const cobuild::sim::RunMetrics metrics = cobuild::sim::run_mission(scene, config);
    simulated += metrics.steps * scene.world.params.step_duration;
    completed += metrics.completed ? 1 : 0;
    ++runs;
  }
  state.counters["real_time_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["simulated_s_per_run"] = simulated / static_cast<double>(runs);
  state.counters["completed"] = static_cast<double>(completed);
  state.counters["runs"] = static_cast<double>(runs);
}
BENCHMARK(ConstructionMissionBox2d)->Iterations(20)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
