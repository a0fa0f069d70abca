#include "cobuild/sim/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <mutex>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>

#include "cobuild/sim/trace.hpp"

namespace cobuild::sim {

std::vector<BackendKind> sweep_backends(const SweepConfig& config) {
  if (config.backends.empty()) return {config.base.backend};
  return config.backends;
}

std::vector<std::optional<coord::ProtocolVariant>> sweep_variants(const SweepConfig& config) {
  if (config.variants.empty()) return {config.base.variant};
  return config.variants;
}

std::size_t grid_points(const SweepConfig& config) {
  std::size_t points = 1;
  for (const GridAxis& axis : config.grid)
    points *= axis.values.size();
  return points;
}

std::vector<std::string> grid_values(const SweepConfig& config, std::size_t point) {
  std::vector<std::string> values(config.grid.size());
  for (std::size_t a = config.grid.size(); a-- > 0;) {
    const std::size_t size = config.grid[a].values.size();
    values[a] = config.grid[a].values[point % size];
    point /= size;
  }
  return values;
}

std::vector<SweepRun> plan_sweep(const SweepConfig& config) {
  std::vector<SweepRun> runs;
  const auto seeds = static_cast<std::size_t>(std::max(0, config.runs));
  const std::vector<BackendKind> backends = sweep_backends(config);
  const std::vector<std::optional<coord::ProtocolVariant>> variants = sweep_variants(config);
  const std::size_t points = grid_points(config);
  runs.reserve(backends.size() * variants.size() * points * config.losses.size() *
               config.failures.size() * seeds);
  for (BackendKind backend : backends) {
    for (const std::optional<coord::ProtocolVariant>& variant : variants) {
      for (std::size_t point = 0; point < points; ++point) {
        for (double loss : config.losses) {
          for (int failures : config.failures) {
            for (std::size_t r = 0; r < seeds; ++r) {
              SweepRun run;
              run.index = static_cast<int>(runs.size());
              run.backend = backend;
              run.variant = variant;
              run.point = point;
              run.loss = loss;
              run.failures = failures;
              run.seed = config.seed_base + r;
              runs.push_back(run);
            }
          }
        }
      }
    }
  }
  return runs;
}

RunConfig run_config(const SweepConfig& config, const SweepRun& run) {
  RunConfig out = config.point_base.empty() ? config.base : config.point_base[run.point];
  out.backend = run.backend;
  if (run.variant) out.variant = run.variant;  // unset: the base's (the scene's when unset too)
  out.loss = run.loss;
  out.failures = run.failures;
  out.seed = run.seed;
  return out;
}

void run_planned(std::span<const Scene> scene_of_point, const SweepConfig& config,
                 std::vector<SweepRun>& runs, std::span<const std::size_t> todo,
                 const std::function<void(const SweepRun&)>& on_done,
                 const std::atomic<bool>* stop) {
  std::atomic<std::size_t> next{0};
  std::mutex report_mutex;
  std::exception_ptr failure;
  auto worker = [&] {
    for (;;) {
      if (stop != nullptr && stop->load()) return;
      const std::size_t slot = next.fetch_add(1);
      if (slot >= todo.size()) return;
      SweepRun& run = runs[todo[slot]];
      try {
        run.metrics = run_mission(scene_of_point[run.point], run_config(config, run));
        if (on_done) {
          const std::lock_guard<std::mutex> lock(report_mutex);
          on_done(run);
        }
      } catch (...) {
        const std::lock_guard<std::mutex> lock(report_mutex);
        if (!failure) failure = std::current_exception();
        next = todo.size();
        return;
      }
    }
  };
  const int jobs = std::max(1, config.jobs);
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j)
    threads.emplace_back(worker);
  worker();
  for (std::thread& thread : threads)
    thread.join();
  if (failure) std::rethrow_exception(failure);
}

std::vector<SweepRun> run_sweep(const Scene& scene, const SweepConfig& config,
                                const std::function<void(const SweepRun&)>& on_done) {
  std::vector<SweepRun> runs = plan_sweep(config);
  std::vector<std::size_t> todo(runs.size());
  for (std::size_t i = 0; i < todo.size(); ++i)
    todo[i] = i;
  const std::vector<Scene> scenes(grid_points(config), scene);
  run_planned(scenes, config, runs, todo, on_done);
  return runs;
}

std::string variant_label(const Scene& scene, const RunConfig& config) {
  return std::string(coord::protocol_variant_name(config.variant.value_or(scene.agent.variant)));
}

MeanStd mean_std(const std::vector<double>& values) {
  MeanStd out;
  if (values.empty()) return out;
  double sum = 0.0;
  for (double v : values)
    sum += v;
  out.mean = sum / static_cast<double>(values.size());
  double squares = 0.0;
  for (double v : values)
    squares += (v - out.mean) * (v - out.mean);
  out.stddev = std::sqrt(squares / static_cast<double>(values.size()));
  return out;
}

}  // namespace cobuild::sim
