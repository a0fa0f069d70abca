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

std::vector<SweepRun> plan_sweep(const SweepConfig& config) {
  std::vector<SweepRun> runs;
  runs.reserve(config.losses.size() * config.failures.size() *
               static_cast<std::size_t>(std::max(0, config.runs)));
  for (double loss : config.losses) {
    for (int failures : config.failures) {
      for (int r = 0; r < config.runs; ++r) {
        SweepRun run;
        run.index = static_cast<int>(runs.size());
        run.loss = loss;
        run.failures = failures;
        run.seed = config.seed_base + static_cast<std::uint64_t>(r);
        runs.push_back(run);
      }
    }
  }
  return runs;
}

RunConfig run_config(const SweepConfig& config, const SweepRun& run) {
  RunConfig out = config.base;
  out.loss = run.loss;
  out.failures = run.failures;
  out.seed = run.seed;
  return out;
}

std::vector<SweepRun> run_sweep(const Scene& scene, const SweepConfig& config,
                                const std::function<void(const SweepRun&)>& on_done) {
  std::vector<SweepRun> runs = plan_sweep(config);
  std::atomic<std::size_t> next{0};
  std::mutex report_mutex;
  std::exception_ptr failure;
  auto worker = [&] {
    for (;;) {
      const std::size_t index = next.fetch_add(1);
      if (index >= runs.size()) return;
      try {
        runs[index].metrics = run_mission(scene, run_config(config, runs[index]));
      } catch (...) {
        const std::lock_guard<std::mutex> lock(report_mutex);
        if (!failure) failure = std::current_exception();
        next = runs.size();
        return;
      }
      if (on_done) {
        const std::lock_guard<std::mutex> lock(report_mutex);
        on_done(runs[index]);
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
  return runs;
}

std::string variant_label(const Scene& scene, const RunConfig& config) {
  return std::string(coord::protocol_variant_name(config.variant.value_or(scene.agent.variant)));
}

namespace {

std::string general(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

std::string fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

std::string loss_text(double loss) {
  return general(loss);
}

std::string crashed_list(const std::vector<coord::RobotId>& crashed) {
  std::string out;
  for (coord::RobotId robot : crashed) {
    if (!out.empty()) out += ' ';
    out += std::to_string(robot);
  }
  return out;
}

}  // namespace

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

void write_runs_csv(std::ostream& out, const Scene& scene, const SweepConfig& config,
                    const std::vector<SweepRun>& runs) {
  out << "backend,variant,loss,failures,seed,completed,steps,active_time,messages,receptions,"
         "delivered,lost,distance,feasible,failed_leader,crashed,violations,trace_hash\n";
  const std::string backend(backend_name(config.base.backend));
  const std::string variant = variant_label(scene, config.base);
  for (const SweepRun& run : runs) {
    const RunMetrics& m = run.metrics;
    out << backend << ',' << variant << ',' << loss_text(run.loss) << ',' << run.failures << ','
        << run.seed << ',' << (m.completed ? 1 : 0) << ',' << m.steps << ',' << m.active_time << ','
        << m.messages << ',' << m.receptions << ',' << m.delivered << ',' << m.lost << ','
        << fixed(m.distance, 3) << ',' << (m.feasible ? 1 : 0) << ',' << (m.failed_leader ? 1 : 0)
        << ',' << crashed_list(m.crashed) << ',' << m.violations.size() << ','
        << hex64(m.trace_hash) << '\n';
  }
}

namespace {

std::string csv_quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c == '\n' ? ' ' : c;
  }
  return out + '"';
}

}  // namespace

void write_violations_csv(std::ostream& out, const Scene& scene, const SweepConfig& config,
                          const std::vector<SweepRun>& runs) {
  out << "backend,variant,loss,failures,seed,step,robots,invariant,detail\n";
  const std::string backend(backend_name(config.base.backend));
  const std::string variant = variant_label(scene, config.base);
  for (const SweepRun& run : runs) {
    for (const InvariantViolation& v : run.metrics.violations) {
      std::string robots;
      for (coord::RobotId robot : v.robots) {
        if (!robots.empty()) robots += ';';
        robots += std::to_string(robot);
      }
      out << backend << ',' << variant << ',' << loss_text(run.loss) << ',' << run.failures << ','
          << run.seed << ',' << v.step << ',' << robots << ',' << v.invariant << ','
          << csv_quoted(v.what) << '\n';
    }
  }
}

std::vector<std::pair<std::string, long>> violation_counts(const std::vector<SweepRun>& runs) {
  std::map<std::string, long> counts;
  for (const SweepRun& run : runs) {
    for (const InvariantViolation& v : run.metrics.violations)
      ++counts[v.invariant];
  }
  return {counts.begin(), counts.end()};
}

std::string violation_summary(const std::vector<SweepRun>& runs) {
  long total = 0;
  std::string parts;
  for (const auto& [name, count] : violation_counts(runs)) {
    total += count;
    parts += (parts.empty() ? "" : ", ") + name + ' ' + std::to_string(count);
  }
  return std::to_string(total) + (parts.empty() ? "" : " (" + parts + ")");
}

void write_table3(std::ostream& out, const Scene& scene, const SweepConfig& config,
                  const std::vector<SweepRun>& runs) {
  const std::size_t cells_per_loss = config.failures.size();
  const auto runs_per_cell = static_cast<std::size_t>(std::max(0, config.runs));
  auto cell = [&](std::size_t loss_index, std::size_t failure_index) {
    const std::size_t first = (loss_index * cells_per_loss + failure_index) * runs_per_cell;
    return std::span<const SweepRun>(runs.data() + first, runs_per_cell);
  };
  out << "# Mission completion (the paper's Table 3)\n\n";
  out << "Scene `" << scene.name << "`, backend " << backend_name(config.base.backend)
      << ", protocol variant " << variant_label(scene, config.base) << "; " << config.runs
      << " runs per cell (seeds " << config.seed_base << ".."
      << config.seed_base + static_cast<std::uint64_t>(std::max(0, config.runs - 1))
      << "), crashes at step " << config.base.fail_step << ", at most " << config.base.max_steps
      << " steps of " << general(scene.world.params.step_duration) << " s.\n\n";
  out << "`# runs`: completed runs; `#CL`: runs where a crashed robot was a coalition leader at "
         "its "
         "crash; `feasible`: runs whose surviving team could still do the mission.\n\n";
  out << "| loss (%) |";
  for (int failures : config.failures) {
    if (failures == 0) {
      out << " no failure # runs |";
    } else {
      out << ' ' << failures << " failure # runs | #CL | feasible |";
    }
  }
  out << "\n|---|";
  for (int failures : config.failures)
    out << (failures == 0 ? "---|" : "---|---|---|");
  out << '\n';
  for (std::size_t l = 0; l < config.losses.size(); ++l) {
    out << "| " << general(config.losses[l] * 100.0) << " |";
    for (std::size_t f = 0; f < config.failures.size(); ++f) {
      int completed = 0, leader = 0, feasible = 0;
      for (const SweepRun& run : cell(l, f)) {
        completed += run.metrics.completed ? 1 : 0;
        leader += run.metrics.failed_leader ? 1 : 0;
        feasible += run.metrics.feasible ? 1 : 0;
      }
      out << ' ' << completed << " |";
      if (config.failures[f] != 0) out << ' ' << leader << " | " << feasible << " |";
    }
    out << '\n';
  }
  out << "\nInvariant violations over all runs: " << violation_summary(runs)
      << (config.base.check_invariants ? "" : " (checks were off)") << ".\n\n";

  out << "# Steps, active time, messages (the data of Figs. 8-10)\n\n";
  out << "Mean ± standard deviation over all runs of a cell; a run that does not complete counts "
         "its "
      << config.base.max_steps
      << " steps. Active time is robot-steps with a task "
         "(waiting for synchronisation included).\n\n";
  out << "| loss (%) | failures | completed | steps | active time | messages |\n";
  out << "|---|---|---|---|---|---|\n";
  for (std::size_t l = 0; l < config.losses.size(); ++l) {
    for (std::size_t f = 0; f < config.failures.size(); ++f) {
      std::vector<double> steps, active, messages;
      int completed = 0;
      for (const SweepRun& run : cell(l, f)) {
        steps.push_back(run.metrics.steps);
        active.push_back(static_cast<double>(run.metrics.active_time));
        messages.push_back(static_cast<double>(run.metrics.messages));
        completed += run.metrics.completed ? 1 : 0;
      }
      auto both = [](const std::vector<double>& values) {
        const MeanStd s = mean_std(values);
        return fixed(s.mean, 1) + " ± " + fixed(s.stddev, 1);
      };
      out << "| " << general(config.losses[l] * 100.0) << " | " << config.failures[f] << " | "
          << completed << " | " << both(steps) << " | " << both(active) << " | " << both(messages)
          << " |\n";
    }
  }
}

}  // namespace cobuild::sim
