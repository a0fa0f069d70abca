// The scaling benchmark (issue 21, item 4): a whole mission's time per step, split into its parts
// (physics::StepProfile: medium, agents, sensing, behaviours, physics and the rest), on both
// backends, for each scene given. bench/scaling.sh makes the series (10 to 1000 robots, scenes
// from `cobuild generate`) and fits each part's growth exponent; figures in
// bench/results/scaling.md.
//   COBUILD_SCALING_SCENES=a.toml:b.toml COBUILD_SCALING_STEPS=N build/release/bench/scaling_bench
// (scenes ':'-separated, default scenes/construction.toml; at most N steps per mission, default
// the scene's limit). One mission per iteration, seed 1, no loss, no failures, no invariant
// checks; the benchmark's time is that of the steps only (the backend's setup is left out).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>

#include "bench_env.hpp"
#include "cobuild/physics/step_profile.hpp"
#include "cobuild/sim/run.hpp"
#include "cobuild/sim/scene.hpp"

namespace {

using cobuild::physics::StepProfile;
using cobuild::sim::BackendKind;

void Scaling(benchmark::State& state, std::shared_ptr<const cobuild::sim::Scene> scene,
             BackendKind backend) {
  cobuild::sim::RunConfig config = cobuild::sim::default_config(*scene);
  config.backend = backend;
  config.loss = 0.0;
  config.failures = 0;
  config.check_invariants = false;
  config.max_steps = cobuild::bench::env_step_cap("COBUILD_SCALING_STEPS", config.max_steps);
  StepProfile profile;
  for (auto _ : state) {
    StepProfile run;
    config.profile = &run;
    const cobuild::sim::RunMetrics metrics = cobuild::sim::run_mission(*scene, config);
    benchmark::DoNotOptimize(metrics.trace_hash);
    state.SetIterationTime(run.total);
    profile += run;
  }
  const double ms_per_step = 1e3 / static_cast<double>(std::max(1L, profile.steps));
  const double parts =
      profile.medium + profile.agents + profile.sensing + profile.behaviours + profile.physics;
  state.counters["robots"] = static_cast<double>(scene->team.size());
  state.counters["steps"] = static_cast<double>(profile.steps);
  state.counters["medium_ms"] = profile.medium * ms_per_step;
  state.counters["agents_ms"] = profile.agents * ms_per_step;
  state.counters["sensing_ms"] = profile.sensing * ms_per_step;
  state.counters["behaviours_ms"] = profile.behaviours * ms_per_step;
  state.counters["physics_ms"] = profile.physics * ms_per_step;
  state.counters["other_ms"] = (profile.total - parts) * ms_per_step;
  state.counters["step_ms"] = profile.total * ms_per_step;
  // Simulated seconds per wall second.
  state.counters["realtime_factor"] =
      profile.total > 0.0
          ? scene->world.params.step_duration * static_cast<double>(profile.steps) / profile.total
          : 0.0;
}

void register_scenes() {
  for (const std::string& path : cobuild::bench::env_paths(
           "COBUILD_SCALING_SCENES", {COBUILD_SOURCE_DIR "/scenes/construction.toml"})) {
    std::shared_ptr<const cobuild::sim::Scene> scene;
    try {
      scene = std::make_shared<const cobuild::sim::Scene>(cobuild::sim::load_scene(path));
    } catch (const std::exception& error) {
      std::fprintf(stderr, "scaling_bench: COBUILD_SCALING_SCENES: %s\n", error.what());
      std::exit(1);
    }
    for (const BackendKind backend : {BackendKind::kinematic, BackendKind::box2d}) {
      const std::string name = "Scaling/" + std::string(cobuild::sim::backend_name(backend)) +
                               "/robots:" + std::to_string(scene->team.size()) + "/" +
                               cobuild::bench::file_name(path);
      benchmark::RegisterBenchmark(name.c_str(), Scaling, scene, backend)
          ->Iterations(1)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_scenes();
  return cobuild::bench::run_registered_benchmarks(argc, argv);
}
