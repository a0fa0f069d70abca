// `cobuild sweep` once its flags are read: the output folder (fresh, resumed or forced), the
// runs with their rows appended as they finish, progress, interruption, the final files.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>

#include "cli_sweep.hpp"
#include "cobuild/sim/progress.hpp"
#include "cobuild/sim/version.hpp"
#include "stop_signals.hpp"
#include "sweep_store.hpp"
#include "text_join.hpp"

namespace cobuild::sim::cli {
namespace {

namespace fs = std::filesystem;

std::string video_name(const SweepRun& run) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "loss%.2f_fail%d_seed%llu", run.loss, run.failures,
                static_cast<unsigned long long>(run.seed));
  return buffer;
}

// The first line where two plan texts differ, for the refusal.
std::string first_difference(const std::string& a, const std::string& b) {
  std::size_t start = 0;
  for (;;) {
    const std::size_t end_a = a.find('\n', start), end_b = b.find('\n', start);
    const std::string line_a = a.substr(start, end_a - start);
    const std::string line_b = b.substr(start, end_b - start);
    if (line_a != line_b) {
      auto trim = [](std::string s) {
        return s.substr(std::min(s.find_first_not_of(' '), s.size()));
      };
      return "DIR has " + trim(line_a) + ", this sweep " + trim(line_b);
    }
    if (end_a == std::string::npos || end_b == std::string::npos) return "";
    start = end_a + 1;
  }
}

// Fresh, forced or resumed: the runs already done (resume) and when the sweep first started.
SweepResults prepare_folder(const SweepOptions& options, std::span<const SweepRun> plan,
                            std::string& started) {
  const std::string& dir = options.out_dir;
  const SweepSetup& setup = options.setup;
  SweepResults results;
  results.runs.resize(plan.size());
  results.violations.resize(plan.size());
  const std::vector<std::string> entries = folder_entries(dir);
  if (!entries.empty() && options.resume) {
    if (!fs::exists(fs::path(dir) / "manifest.json")) {
      throw UsageError("--resume: '" + dir + "' has no manifest.json: not a cobuild sweep folder");
    }
    SweepSetup before;
    SweepManifest manifest;
    read_manifest(dir, before, manifest);
    const std::string difference = first_difference(plan_text(before), plan_text(setup));
    if (!difference.empty()) {
      throw UsageError("--resume: '" + dir + "' holds another sweep: " + difference);
    }
    if (before.shard_index != setup.shard_index || before.shard_count != setup.shard_count) {
      throw UsageError("--resume: '" + dir + "' holds shard " + std::to_string(before.shard_index) +
                       "/" + std::to_string(before.shard_count));
    }
    if (manifest.version != version()) {
      throw UsageError("--resume: '" + dir + "' was started by cobuild " + manifest.version +
                       ", this is " + std::string(version()) + " (its runs could differ)");
    }
    read_results(setup.context(), plan, read_text_file((fs::path(dir) / "runs.csv").string()),
                 read_text_file((fs::path(dir) / "violations.csv").string()), dir, results);
    started = manifest.started;
    return results;
  }
  if (!entries.empty() && !options.force) {
    std::string shown;
    for (std::size_t i = 0; i < entries.size() && i < 3; ++i)
      shown += (i ? ", " : "") + entries[i];
    throw UsageError("--out: '" + dir + "' is not empty (" + shown +
                     (entries.size() > 3 ? ", ..." : "") +
                     "): give --resume to finish the sweep in it or --force to replace it");
  }
  if (options.force) remove_sweep_outputs(dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("--out: cannot create '" + dir + "': " + ec.message());
  started = utc_now();
  return results;
}

int render_videos(const SweepOptions& options, std::span<const SweepRun> plan,
                  const SweepResults& results, std::ostream& out, std::ostream& err) {
  std::error_code ec;
  fs::create_directories(options.videos_dir, ec);
  if (ec) {
    err << "cobuild sweep: error: --videos: cannot create '" << options.videos_dir
        << "': " << ec.message() << '\n';
    return kExitFailure;
  }
  int rendered = 0;
  for (const SweepRun& run : plan) {
    const std::optional<RunRecord>& record = results.runs[static_cast<std::size_t>(run.index)];
    if (!record || (options.videos_of == "failed" && record->completed)) continue;
    RecordOptions video = options.record;
    video.video_path = (fs::path(options.videos_dir) / (video_name(run) + ".mp4")).string();
    try {
      std::unique_ptr<RunObserver> recorder = make_recorder(video);
      run_mission(options.setup.scenes[run.point], run_config(options.setup.config, run),
                  recorder.get());
    } catch (const std::exception& e) {
      err << "cobuild sweep: error: recording " << video.video_path << ": " << e.what() << '\n';
      return kExitFailure;
    }
    ++rendered;
  }
  out << "  rendered " << rendered << " video(s) into " << options.videos_dir << '\n';
  return kExitOk;
}

}  // namespace

int run_sweep_command(SweepOptions& options, std::ostream& out, std::ostream& err) {
  SweepSetup& setup = options.setup;
  load_setup_scenes(setup);
  for (std::size_t point = 0; point < setup.config.point_base.size(); ++point) {
    for (int failures : setup.config.failures)
      check_failures(setup.scenes[point], setup.config.point_base[point], failures,
                     {setup.fail_step.has_value(), setup.max_steps.has_value()});
  }
  std::vector<SweepRun> plan = plan_sweep(setup.config);
  std::string started;
  SweepResults results = prepare_folder(options, plan, started);
  const SweepContext context = setup.context();

  std::vector<std::size_t> todo;
  long in_shard = 0;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    if (!setup.in_shard(i)) continue;
    ++in_shard;
    if (!results.runs[i]) todo.push_back(i);
  }
  SweepManifest manifest;
  manifest.command_line = options.command_line;
  manifest.version = std::string(version());
  manifest.host = host_name();
  manifest.started = started;
  manifest.scene_name = setup.scenes.front().name;
  manifest.runs_total = plan.size();
  manifest.runs_in_shard = static_cast<std::size_t>(in_shard);
  const std::string dir = options.out_dir;
  write_file_atomically((fs::path(dir) / "scene.toml").string(), setup.scene_text);
  write_file_atomically((fs::path(dir) / "manifest.json").string(), manifest_text(setup, manifest));

  const auto clock_start = std::chrono::steady_clock::now();
  auto seconds = [clock_start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  };
  ProgressOptions progress_options;
  progress_options.live = isatty(STDERR_FILENO) == 1;
  Progress progress(err, in_shard, in_shard - static_cast<long>(todo.size()), progress_options,
                    seconds);
  const StopSignals signals;
  {
    SweepAppender appender(dir, context, results);
    run_planned(
        setup.scenes, setup.config, plan, todo,
        [&](const SweepRun& run) {
          RunRecord record = run_record(context, run);
          std::vector<ViolationRecord> violations = violation_records(context, run);
          appender.append(record, violations);
          const auto slot = static_cast<std::size_t>(run.index);
          if (!options.quiet) progress.run_done(record.completed);
          results.runs[slot] = std::move(record);
          results.violations[slot] = std::move(violations);
        },
        signals.flag());
  }
  if (!options.quiet) progress.finish();
  if (signals.stopped()) {
    err << "cobuild sweep: interrupted by " << signals.signal_name() << ": " << results.present()
        << " of " << in_shard << " runs are in " << dir
        << "/runs.csv; the same command with --resume runs the rest\n";
    return signals.exit_code();
  }
  manifest.finished = utc_now();
  write_sweep_outputs(dir, context, plan, results, manifest_text(setup, manifest), "");

  std::vector<SweepRun> shard_plan;
  for (const SweepRun& run : plan) {
    if (setup.in_shard(static_cast<std::size_t>(run.index))) shard_plan.push_back(run);
  }
  const SweepConfig& c = setup.config;
  out << "cobuild sweep " << setup.scene_path << ": " << in_shard << " runs (";
  if (c.backends.size() > 1) out << c.backends.size() << " backends x ";
  if (c.variants.size() > 1) out << c.variants.size() << " variants x ";
  if (!c.grid.empty()) out << grid_points(c) << " grid points x ";
  out << c.losses.size() << " loss rates x " << c.failures.size() << " failure counts x " << c.runs
      << " seeds";
  if (setup.shard_count > 1) {
    out << ", shard " << setup.shard_index << "/" << setup.shard_count << " of " << plan.size();
  }
  if (todo.size() < static_cast<std::size_t>(in_shard)) {
    out << ", " << in_shard - static_cast<long>(todo.size()) << " resumed";
  }
  out << "), ";
  if (c.backends.size() == 1 && c.variants.size() == 1) {
    out << backend_name(c.backends.front()) << ", protocol "
        << variant_label(setup.scenes.front(), run_config(c, plan.front()));
  } else {
    std::string backends, variants;
    for (BackendKind backend : c.backends)
      append_joined(backends, ",", std::string(backend_name(backend)));
    for (const auto& variant : c.variants) {
      append_joined(variants, ",",
                    (variant ? std::string(coord::protocol_variant_name(*variant)) : "scene's"));
    }
    out << "backends " << backends << ", protocols " << variants;
  }
  out << ", " << c.jobs << " job(s), " << fixed(seconds(), 2) << " s\n";
  print_sweep_summary(out, setup, shard_plan, results, dir);
  if (options.videos_of != "none") {
    const int code = render_videos(options, shard_plan, results, out, err);
    if (code != kExitOk) return code;
  }
  long violations = 0;
  for (const auto& run : results.violations)
    violations += static_cast<long>(run.size());
  return options.strict && violations > 0 ? kExitViolations : kExitOk;
}

}  // namespace cobuild::sim::cli
