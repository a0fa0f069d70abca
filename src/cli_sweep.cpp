// `cobuild sweep`: the grid of runs, runs.csv, table3.md and violations.csv.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "cobuild/sim/cli.hpp"
#include "cobuild/sim/sweep.hpp"

namespace cobuild::sim::cli {
namespace {

const char* const kSweepHelp =
    "usage: cobuild sweep SCENE --out DIR [options]\n"
    "\n"
    "Runs every (loss, failures, seed) of the grid and writes DIR/runs.csv (one row per run),\n"
    "DIR/table3.md (the paper's Table 3 and the Figs. 8-10 data) and DIR/violations.csv (one row\n"
    "per invariant violation: backend, variant, loss, failures, seed, step, robots, invariant,\n"
    "detail). Output does not depend on --jobs. The safety invariants are checked every step of\n"
    "every run (two_leaders, two_coalitions, member_follows_crashed_leader, false_completion,\n"
    "execution_role, capability, hard_dependency, soft_dependency, completed_twice,\n"
    "push_without_sync) and liveness at the end of runs without loss and crash; the summary\n"
    "prints their count per invariant and the first few.\n"
    "  --loss SPEC                loss rates: START:STOP:STEP (inclusive), A,B,C or A (default 0)\n"
    "  --failures LIST            failure counts: A,B,C, FIRST:LAST or A (default 0)\n"
    "  --runs N                   seeds per cell (default 100)\n"
    "  --seed-base N              first seed (default 1); seeds are N..N+runs-1 in every cell\n"
    "  --jobs N                   worker threads (default 1)\n"
    "  --out DIR                  output directory (created)\n"
    "  --backend kinematic|box2d  world backend (default kinematic)\n"
    "  --variant paper|robust     protocol variant (default: the scene's)\n"
    "  --fail-step S --max-steps N   as for `cobuild run`\n"
    "  --no-invariants            skip the invariant checks (they are on in sweeps)\n"
    "  --strict                   exit 3 if any invariant is violated (after writing DIR)\n"
    "  --videos DIR               render chosen runs to DIR (with --videos-of)\n"
    "  --videos-of failed|all|none   which runs to render (default none; failed: not completed)\n"
    "  --width PX --height PX --fps F --speed S   video options as for `cobuild run`\n";

std::string video_name(const SweepRun& run) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "loss%.2f_fail%d_seed%llu", run.loss, run.failures,
                static_cast<unsigned long long>(run.seed));
  return buffer;
}

}  // namespace

int sweep_command(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  Args args("sweep", argv);
  SceneArg scene_arg;
  CommonFlags common;
  SweepConfig sweep;
  std::string out_dir;
  std::string videos_dir;
  std::string videos_of = "none";
  bool invariants = true;
  bool strict = false;
  while (!args.done()) {
    const std::string flag = args.next();
    if (flag == "--help" || flag == "-h") {
      out << kSweepHelp;
      return kExitOk;
    } else if (flag == "--loss") {
      const std::string text = args.value(flag);
      try {
        sweep.losses = parse_loss_list(text);
      } catch (const std::invalid_argument& e) {
        throw UsageError("--loss: " + std::string(e.what()));
      }
    } else if (flag == "--failures") {
      const std::string text = args.value(flag);
      try {
        sweep.failures = parse_count_list(text);
      } catch (const std::invalid_argument& e) {
        throw UsageError("--failures: " + std::string(e.what()));
      }
    } else if (flag == "--runs") {
      sweep.runs = static_cast<int>(parse_integer(flag, args.value(flag), 1, kMaxRuns));
    } else if (flag == "--seed-base") {
      sweep.seed_base = parse_seed(flag, args.value(flag));
    } else if (flag == "--jobs") {
      sweep.jobs = static_cast<int>(parse_integer(flag, args.value(flag), 1, kMaxJobs));
    } else if (flag == "--out") {
      out_dir = args.value(flag);
    } else if (flag == "--videos") {
      videos_dir = args.value(flag);
    } else if (flag == "--videos-of") {
      videos_of = args.value(flag);
      if (videos_of != "failed" && videos_of != "all" && videos_of != "none") {
        throw UsageError("--videos-of: expected failed, all or none, got '" + videos_of + "'");
      }
    } else if (flag == "--no-invariants") {
      invariants = false;
    } else if (flag == "--strict") {
      strict = true;
    } else if (parse_common_flag(flag, args, common)) {
    } else if (flag.rfind("-", 0) == 0) {
      throw UsageError("unknown flag '" + flag + "' (see cobuild sweep --help)");
    } else {
      scene_arg.set("sweep", flag);
    }
  }
  if (!scene_arg.path) throw UsageError("missing SCENE (usage: cobuild sweep SCENE --out DIR)");
  if (out_dir.empty()) throw UsageError("--out: expected an output directory (it is required)");
  if (videos_of != "none" && videos_dir.empty()) {
    throw UsageError("--videos: expected a directory when --videos-of is " + videos_of);
  }
  if (!videos_dir.empty() && videos_of == "none") videos_of = "failed";
  if (strict && !invariants) {
    throw UsageError(
        "--strict: expected the invariant checks on (it cannot go with --no-invariants)");
  }
  const Scene scene = load_scene_or_throw(*scene_arg.path);
  sweep.base = default_config(scene);
  apply_common(common, sweep.base);
  sweep.base.check_invariants = invariants;
  for (int failures : sweep.failures)
    check_failures(scene, sweep.base, failures);

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    err << "cobuild sweep: error: --out: cannot create '" << out_dir << "': " << ec.message()
        << '\n';
    return kExitFailure;
  }
  const auto started = std::chrono::steady_clock::now();
  const std::vector<SweepRun> runs = run_sweep(scene, sweep);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  const std::string csv_path = (std::filesystem::path(out_dir) / "runs.csv").string();
  const std::string table_path = (std::filesystem::path(out_dir) / "table3.md").string();
  const std::string violations_path = (std::filesystem::path(out_dir) / "violations.csv").string();
  {
    std::ofstream csv(csv_path);
    write_runs_csv(csv, scene, sweep, runs);
    std::ofstream table(table_path);
    write_table3(table, scene, sweep, runs);
    std::ofstream violations_csv(violations_path);
    write_violations_csv(violations_csv, scene, sweep, runs);
    if (!csv || !table || !violations_csv) {
      err << "cobuild sweep: error: --out: cannot write into '" << out_dir << "'\n";
      return kExitFailure;
    }
  }

  long completed = 0, violations = 0;
  for (const SweepRun& run : runs) {
    completed += run.metrics.completed ? 1 : 0;
    violations += static_cast<long>(run.metrics.violations.size());
  }
  constexpr long kShownViolations = 5;
  out << "cobuild sweep " << scene.path << ": " << runs.size() << " runs (" << sweep.losses.size()
      << " loss rates x " << sweep.failures.size() << " failure counts x " << sweep.runs
      << " seeds), " << backend_name(sweep.base.backend) << ", protocol "
      << variant_label(scene, sweep.base) << ", " << sweep.jobs << " job(s), " << fixed(seconds, 2)
      << " s\n";
  out << "  completed " << completed << " of " << runs.size() << "; invariant violations "
      << violation_summary(runs) << (invariants ? "" : " (not checked)") << '\n';
  long shown = 0;
  for (const SweepRun& run : runs) {
    for (const InvariantViolation& v : run.metrics.violations) {
      if (shown == kShownViolations) break;
      ++shown;
      out << "    loss " << run.loss << ", " << run.failures << " failure(s), seed " << run.seed
          << ", step " << v.step << " robots [";
      for (std::size_t r = 0; r < v.robots.size(); ++r)
        out << (r ? " " : "") << v.robots[r];
      out << "] " << v.invariant << ": " << v.what << '\n';
    }
    if (shown >= kShownViolations) break;
  }
  if (violations > kShownViolations) {
    out << "    ... " << violations - kShownViolations << " more in " << violations_path << '\n';
  }
  for (std::size_t f = 0; f < sweep.failures.size(); ++f) {
    out << "  " << sweep.failures[f] << " failure(s), completed per loss rate:";
    for (std::size_t l = 0; l < sweep.losses.size(); ++l) {
      int cell = 0;
      const std::size_t first = (l * sweep.failures.size() + f) * sweep.runs;
      for (int r = 0; r < sweep.runs; ++r)
        cell += runs[first + r].metrics.completed ? 1 : 0;
      out << ' ' << cell;
    }
    out << '\n';
  }
  out << "  wrote " << csv_path << ", " << table_path << " and " << violations_path << '\n';

  if (videos_of != "none") {
    std::filesystem::create_directories(videos_dir, ec);
    if (ec) {
      err << "cobuild sweep: error: --videos: cannot create '" << videos_dir
          << "': " << ec.message() << '\n';
      return kExitFailure;
    }
    int rendered = 0;
    for (const SweepRun& run : runs) {
      if (videos_of == "failed" && run.metrics.completed) continue;
      RecordOptions options = common.record;
      options.video_path =
          (std::filesystem::path(videos_dir) / (video_name(run) + ".mp4")).string();
      try {
        std::unique_ptr<RunObserver> recorder = make_recorder(options);
        run_mission(scene, run_config(sweep, run), recorder.get());
      } catch (const std::exception& e) {
        err << "cobuild sweep: error: recording " << options.video_path << ": " << e.what() << '\n';
        return kExitFailure;
      }
      ++rendered;
    }
    out << "  rendered " << rendered << " video(s) into " << videos_dir << '\n';
  }
  return strict && violations > 0 ? kExitViolations : kExitOk;
}

}  // namespace cobuild::sim::cli
