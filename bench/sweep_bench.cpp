// The full kinematic Table 3 sweep (11 loss rates x 0/1/2 failures x 100 seeds, 200 steps) on
// two threads, as `cobuild sweep` runs it: issue 2 asks for under 10 s wall time.
// Scene: COBUILD_SWEEP_SCENE or scenes/construction.toml. Run via bench/table3.sh, which writes
// the figures to bench/results/kinematic/sweep_bench.json.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "cobuild/sim/scene.hpp"
#include "cobuild/sim/sweep.hpp"

namespace {

using cobuild::sim::SweepConfig;

std::string scene_path() {
  const char* env = std::getenv("COBUILD_SWEEP_SCENE");
  return env != nullptr ? env : COBUILD_SOURCE_DIR "/scenes/construction.toml";
}

void Table3SweepKinematic(benchmark::State& state, cobuild::coord::ProtocolVariant variant) {
  const cobuild::sim::Scene scene = cobuild::sim::load_scene(scene_path());
  SweepConfig sweep;
  sweep.losses.clear();
  for (int i = 0; i <= 10; ++i)
    sweep.losses.push_back(i / 10.0);
  sweep.failures = {0, 1, 2};
  sweep.runs = 100;
  sweep.jobs = static_cast<int>(state.range(0));
  sweep.base = cobuild::sim::default_config(scene);
  sweep.base.backend = cobuild::sim::BackendKind::kinematic;
  sweep.base.variant = variant;
  sweep.base.check_invariants = true;  // as `cobuild sweep` does by default
  long completed = 0, violations = 0, runs = 0, steps = 0;
  for (auto _ : state) {
    const auto results = cobuild::sim::run_sweep(scene, sweep);
    completed = violations = steps = 0;
    runs = static_cast<long>(results.size());
    for (const auto& run : results) {
      completed += run.metrics.completed ? 1 : 0;
      violations += static_cast<long>(run.metrics.violations.size());
      steps += run.metrics.steps;
    }
  }
  state.counters["runs"] = static_cast<double>(runs);
  state.counters["completed"] = static_cast<double>(completed);
  state.counters["violations"] = static_cast<double>(violations);
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(Table3SweepKinematic, robust, cobuild::coord::ProtocolVariant::robust)
    ->Arg(2)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(Table3SweepKinematic, paper, cobuild::coord::ProtocolVariant::paper)
    ->Arg(2)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
