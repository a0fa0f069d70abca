#pragma once
// Experiment sweeps: backends x protocol variants x grid points (scene fields swept by --grid) x
// loss rates x failure counts x seeds, run on threads. Runs are planned in that order (the
// first named outermost, seeds innermost) and keep their plan index, so every output is the
// same for any number of jobs, any shard split and any interruption and resume.
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "cobuild/sim/run.hpp"

namespace cobuild::sim {

// One swept scene field: `--grid KEY=V1,V2,...` (values as given, TOML).
struct GridAxis {
  std::string key;
  std::vector<std::string> values;
};

struct SweepConfig {
  std::vector<BackendKind> backends;                            // empty: base.backend alone
  std::vector<std::optional<coord::ProtocolVariant>> variants;  // empty: base.variant alone
  std::vector<GridAxis> grid;  // point p's values: mixed radix, the first axis outermost
  std::vector<double> losses{0.0};
  std::vector<int> failures{0};
  int runs = 100;  // seeds per cell: seed_base .. seed_base + runs - 1
  std::uint64_t seed_base = 1;
  int jobs = 1;    // threads
  RunConfig base;  // fail step, max steps, invariant checks (and backend, variant when no lists)
  // Per grid point (the point's scene may set its own fail step or step limit); empty: base.
  std::vector<RunConfig> point_base;
};

struct SweepRun {
  int index = 0;  // in the whole plan
  BackendKind backend = BackendKind::kinematic;
  std::optional<coord::ProtocolVariant> variant;  // unset: the scene's
  std::size_t point = 0;                          // grid point: the scene it runs
  double loss = 0.0;
  int failures = 0;
  std::uint64_t seed = 0;
  RunMetrics metrics;
};

std::vector<BackendKind> sweep_backends(const SweepConfig& config);
std::vector<std::optional<coord::ProtocolVariant>> sweep_variants(const SweepConfig& config);
std::size_t grid_points(const SweepConfig& config);
// The value of every axis at `point`, axis order.
std::vector<std::string> grid_values(const SweepConfig& config, std::size_t point);

// The runs of the sweep in plan order (see the top of this file).
std::vector<SweepRun> plan_sweep(const SweepConfig& config);
RunConfig run_config(const SweepConfig& config, const SweepRun& run);

// Runs `runs[i]` for every i of `todo` on `scene_of_point[run.point]`; `on_done` (if set) is
// called from the worker threads, serialised. Once `stop` is set no further run starts.
void run_planned(std::span<const Scene> scene_of_point, const SweepConfig& config,
                 std::vector<SweepRun>& runs, std::span<const std::size_t> todo,
                 const std::function<void(const SweepRun&)>& on_done = {},
                 const std::atomic<bool>* stop = nullptr);
// The whole plan on one scene (a sweep without grid axes).
std::vector<SweepRun> run_sweep(const Scene& scene, const SweepConfig& config,
                                const std::function<void(const SweepRun&)>& on_done = {});

std::string variant_label(const Scene& scene, const RunConfig& config);

// Mean and (population) standard deviation.
struct MeanStd {
  double mean = 0.0;
  double stddev = 0.0;
};
MeanStd mean_std(const std::vector<double>& values);

}  // namespace cobuild::sim

#include "cobuild/sim/sweep_records.hpp"
