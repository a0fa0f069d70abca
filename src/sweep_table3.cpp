// table3.md: the paper's Table 3 and the data of Figs. 8-10, one table per group of the sweep
// (backend, protocol variant, grid point), from the runs' records.
#include <algorithm>
#include <cstdio>

#include "cobuild/sim/sweep.hpp"
#include "text_join.hpp"

namespace cobuild::sim {
namespace {

// The plan's runs by group: each group is losses x failures x seeds, consecutive in the plan.
struct Groups {
  std::size_t per_group = 0;
  std::size_t count = 0;
  std::size_t runs_per_cell = 0;
};

Groups groups_of(const SweepConfig& config, std::size_t planned) {
  Groups g;
  g.runs_per_cell = static_cast<std::size_t>(std::max(0, config.runs));
  g.per_group = config.losses.size() * config.failures.size() * g.runs_per_cell;
  g.count = g.per_group == 0 ? 0 : planned / g.per_group;
  return g;
}

template <typename Visit>
void for_cell(std::span<const SweepRun> plan, const SweepResults& results, const Groups& g,
              std::size_t group, std::size_t cell, Visit visit) {
  const std::size_t first = group * g.per_group + cell * g.runs_per_cell;
  for (std::size_t i = first; i < first + g.runs_per_cell && i < plan.size(); ++i) {
    const std::optional<RunRecord>& record = results.runs[static_cast<std::size_t>(plan[i].index)];
    if (record) visit(*record);
  }
}

void write_completion(std::ostream& out, const SweepContext& context,
                      std::span<const SweepRun> plan, const SweepResults& results, const Groups& g,
                      std::size_t group) {
  const SweepConfig& config = *context.config;
  const SweepRun& first = plan[group * g.per_group];
  const Scene& scene = context.scenes[first.point];
  const RunConfig run = run_config(config, first);
  out << "Scene `" << scene.name << "`, backend " << backend_name(first.backend)
      << ", protocol variant " << variant_label(scene, run);
  const std::vector<std::string> values = grid_values(config, first.point);
  for (std::size_t a = 0; a < values.size(); ++a)
    out << ", " << config.grid[a].key << " = " << values[a];
  out << "; " << config.runs << " runs per cell (seeds " << config.seed_base << ".."
      << config.seed_base + static_cast<std::uint64_t>(std::max(0, config.runs - 1))
      << "), crashes at step " << run.fail_step << ", at most " << run.max_steps << " steps of "
      << format_general(scene.world.params.step_duration) << " s.\n\n";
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
    out << "| " << format_general(config.losses[l] * 100.0) << " |";
    for (std::size_t f = 0; f < config.failures.size(); ++f) {
      int completed = 0, leader = 0, feasible = 0;
      for_cell(plan, results, g, group, l * config.failures.size() + f, [&](const RunRecord& r) {
        completed += r.completed ? 1 : 0;
        leader += r.failed_leader ? 1 : 0;
        feasible += r.feasible ? 1 : 0;
      });
      out << ' ' << completed << " |";
      if (config.failures[f] != 0) out << ' ' << leader << " | " << feasible << " |";
    }
    out << '\n';
  }
}

void write_figures(std::ostream& out, const SweepConfig& config, std::span<const SweepRun> plan,
                   const SweepResults& results, const Groups& g, std::size_t group) {
  out << "| loss (%) | failures | completed | steps | active time | messages |\n";
  out << "|---|---|---|---|---|---|\n";
  for (std::size_t l = 0; l < config.losses.size(); ++l) {
    for (std::size_t f = 0; f < config.failures.size(); ++f) {
      std::vector<double> steps, active, messages;
      int completed = 0;
      for_cell(plan, results, g, group, l * config.failures.size() + f, [&](const RunRecord& r) {
        steps.push_back(r.steps);
        active.push_back(r.active_time);
        messages.push_back(r.messages);
        completed += r.completed ? 1 : 0;
      });
      auto both = [](const std::vector<double>& values) {
        const MeanStd s = mean_std(values);
        return format_fixed(s.mean, 1) + " ± " + format_fixed(s.stddev, 1);
      };
      out << "| " << format_general(config.losses[l] * 100.0) << " | " << config.failures[f]
          << " | " << completed << " | " << both(steps) << " | " << both(active) << " | "
          << both(messages) << " |\n";
    }
  }
}

}  // namespace

std::string group_label(const SweepContext& context, const SweepRun& run) {
  std::string label = std::string(backend_name(run.backend)) + ", " +
                      variant_label(context.scenes[run.point], run_config(*context.config, run));
  const std::vector<std::string> values = grid_values(*context.config, run.point);
  for (std::size_t a = 0; a < values.size(); ++a)
    label += ", " + context.config->grid[a].key + "=" + values[a];
  return label;
}

void write_table3(std::ostream& out, const SweepContext& context, std::span<const SweepRun> plan,
                  const SweepResults& results) {
  const SweepConfig& config = *context.config;
  const Groups g = groups_of(config, plan.size());
  auto heading = [&](std::size_t group) {
    if (g.count > 1) out << "## " << group_label(context, plan[group * g.per_group]) << "\n\n";
  };
  out << "# Mission completion (the paper's Table 3)\n\n";
  if (results.present() < plan.size()) {
    out << "Runs present: " << results.present() << " of " << plan.size()
        << " (an unfinished sweep or one shard of it); cells count the runs present.\n\n";
  }
  for (std::size_t group = 0; group < g.count; ++group) {
    heading(group);
    write_completion(out, context, plan, results, g, group);
    out << '\n';
  }
  out << "Invariant violations over all runs: " << violation_totals(results)
      << (config.base.check_invariants ? "" : " (checks were off)") << ".\n\n";

  out << "# Steps, active time, messages (the data of Figs. 8-10)\n\n";
  out << "Mean ± standard deviation over all runs of a cell; a run that does not complete counts "
         "its "
      << config.base.max_steps
      << " steps. Active time is robot-steps with a task "
         "(waiting for synchronisation included).\n\n";
  for (std::size_t group = 0; group < g.count; ++group) {
    heading(group);
    write_figures(out, config, plan, results, g, group);
    if (group + 1 < g.count) out << '\n';
  }
}

namespace {

struct InMemory {
  std::vector<Scene> scenes;
  SweepContext context;
  InMemory(const Scene& scene, const SweepConfig& config)
      : scenes(grid_points(config), scene), context{&config, scenes, ""} {}
};

}  // namespace

void write_runs_csv(std::ostream& out, const Scene& scene, const SweepConfig& config,
                    const std::vector<SweepRun>& runs) {
  const InMemory memory(scene, config);
  write_runs_csv(out, memory.context, results_of(memory.context, runs));
}

void write_table3(std::ostream& out, const Scene& scene, const SweepConfig& config,
                  const std::vector<SweepRun>& runs) {
  const InMemory memory(scene, config);
  write_table3(out, memory.context, runs, results_of(memory.context, runs));
}

void write_violations_csv(std::ostream& out, const Scene& scene, const SweepConfig& config,
                          const std::vector<SweepRun>& runs) {
  const InMemory memory(scene, config);
  write_violations_csv(out, memory.context, results_of(memory.context, runs));
}

std::string violation_summary(const std::vector<SweepRun>& runs) {
  SweepResults results;
  results.runs.resize(runs.size());
  results.violations.resize(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    for (const InvariantViolation& v : runs[i].metrics.violations)
      results.violations[i].push_back({"", v.invariant, ""});
  }
  return violation_totals(results);
}

}  // namespace cobuild::sim
