#pragma once
// Experiment sweeps: loss rates x failure counts x seeds, run on threads, written as runs.csv and
// the paper's Table 3 (plus the Figs. 8-10 data). Results are kept by run index, so the output is
// the same for any number of jobs.
#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "cobuild/sim/run.hpp"

namespace cobuild::sim {

struct SweepConfig {
  std::vector<double> losses{0.0};
  std::vector<int> failures{0};
  int runs = 100;  // seeds per cell: seed_base .. seed_base + runs - 1
  std::uint64_t seed_base = 1;
  int jobs = 1;    // threads
  RunConfig base;  // backend, fail step, max steps, variant, invariant checks
};

struct SweepRun {
  int index = 0;
  double loss = 0.0;
  int failures = 0;
  std::uint64_t seed = 0;
  RunMetrics metrics;
};

// The runs of the sweep in index order: loss-major, then failures, then seed.
std::vector<SweepRun> plan_sweep(const SweepConfig& config);
RunConfig run_config(const SweepConfig& config, const SweepRun& run);

// Runs every planned run; `on_done` (if set) is called from worker threads, serialised.
std::vector<SweepRun> run_sweep(const Scene& scene, const SweepConfig& config,
                                const std::function<void(const SweepRun&)>& on_done = {});

std::string variant_label(const Scene& scene, const RunConfig& config);

void write_runs_csv(std::ostream& out, const Scene& scene, const SweepConfig& config,
                    const std::vector<SweepRun>& runs);
void write_table3(std::ostream& out, const Scene& scene, const SweepConfig& config,
                  const std::vector<SweepRun>& runs);
// One row per invariant violation, in run order: the run's key (backend, variant, loss,
// failures, seed as in runs.csv), then step, robots (';'-joined), invariant, detail (quoted).
void write_violations_csv(std::ostream& out, const Scene& scene, const SweepConfig& config,
                          const std::vector<SweepRun>& runs);

// Violations per invariant name over all runs, names in alphabetical order.
std::vector<std::pair<std::string, long>> violation_counts(const std::vector<SweepRun>& runs);
// "3 (false_completion 1, two_leaders 2)", or "0".
std::string violation_summary(const std::vector<SweepRun>& runs);

// Mean and (population) standard deviation.
struct MeanStd {
  double mean = 0.0;
  double stddev = 0.0;
};
MeanStd mean_std(const std::vector<double>& values);

}  // namespace cobuild::sim
