// `cobuild merge` (shards into one sweep folder), `cobuild report` (table3.md and the plots from a
// folder's CSV files) and the summary both share with `cobuild sweep`.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include "cli_sweep.hpp"
#include "cobuild/sim/version.hpp"
#include "sweep_store.hpp"
#include "text_join.hpp"

namespace cobuild::sim::cli {
namespace {

namespace fs = std::filesystem;

const char* const kMergeHelp =
    "usage: cobuild merge DIR... --out DIR [--force]\n"
    "\n"
    "Joins the folders of one sweep's shards (`cobuild sweep --shard K/N`) into one folder, as "
    "the\n"
    "sweep run whole would have written it: runs.csv and violations.csv in plan order (byte for\n"
    "byte those of the whole sweep), table3.md, manifest.json (its sources: the folders) and\n"
    "scene.toml. Refused: folders of different sweeps (plan, scene, version or shard count), a\n"
    "run in two folders, a run of the plan in none.\n"
    "  --out DIR                  the merged folder (created; must be empty or absent)\n"
    "  --force                    replace the cobuild outputs in DIR\n";

const char* const kReportHelp =
    "usage: cobuild report DIR [--no-plots]\n"
    "\n"
    "Rebuilds DIR/table3.md from DIR/runs.csv and DIR/violations.csv (with DIR/manifest.json and\n"
    "DIR/scene.toml), then the plots into DIR/plots with bench/plot_sweep.py run by the system\n"
    "Python (/usr/bin/python3, whose matplotlib run.sh installs): completion against loss per\n"
    "failure count with 95 % Wilson intervals (Table 3 as a figure) and Figs. 8-10 (steps, active\n"
    "time, messages: mean with 95 % intervals), PNG and SVG, a line per backend, variant and grid\n"
    "point. The script is COBUILD_PLOT_SCRIPT, else share/cobuild/plot_sweep.py beside the\n"
    "program's folder, else the source tree's bench/plot_sweep.py.\n"
    "  --no-plots                 only table3.md\n";

// A folder's manifest, plan and scenes (from its scene.toml copy), checked against each other.
void load_folder(const std::string& dir, SweepSetup& setup, SweepManifest& manifest) {
  read_manifest(dir, setup, manifest);
  const std::string planned = setup.scene_hash;
  load_setup_scenes(setup);
  if (setup.scene_hash != planned) {
    throw std::runtime_error(setup.scene_path + ": not the plan's scene (hash " + setup.scene_hash +
                             ", the manifest says " + planned + ")");
  }
}

std::string describe(const SweepContext& context, const SweepRun& run) {
  char loss[32];
  std::snprintf(loss, sizeof loss, "%.6g", run.loss);
  return group_label(context, run) + ", loss " + loss + ", " + std::to_string(run.failures) +
         " failure(s), seed " + std::to_string(run.seed);
}

std::string plot_script() {
  if (const char* script = std::getenv("COBUILD_PLOT_SCRIPT")) return script;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share/cobuild/plot_sweep.py";
    if (fs::exists(installed, ec)) return installed.string();
  }
  return std::string(COBUILD_SOURCE_DIR) + "/bench/plot_sweep.py";
}

// Runs the plot script on DIR/runs.csv; the exit status (or -1 when it cannot start).
int run_plots(const std::string& dir) {
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string script = plot_script();
  const std::string csv = (fs::path(dir) / "runs.csv").string();
  const std::string plots = (fs::path(dir) / "plots").string();
  std::vector<std::string> args{python, script, csv, "--out", plots};
  std::vector<char*> argv;
  for (std::string& arg : args)
    argv.push_back(arg.data());
  argv.push_back(nullptr);
  std::cout.flush();
  const pid_t child = fork();
  if (child < 0) return -1;
  if (child == 0) {
    execvp(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(child, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int merge_command(const std::vector<std::string>& argv, std::ostream& out) {
  const std::optional<MergeRequest> request = parse_merge_request(argv);
  if (!request) {
    out << kMergeHelp;
    return kExitOk;
  }
  const std::vector<std::string>& dirs = request->dirs;
  const std::string& out_dir = request->out_dir;
  const bool force = request->force;
  const std::vector<std::string> entries = folder_entries(out_dir);
  if (!entries.empty() && !force) {
    throw UsageError("--out: '" + out_dir + "' is not empty: give --force to replace it");
  }

  SweepSetup setup;
  SweepManifest first;
  load_folder(dirs.front(), setup, first);
  const std::string plan_of_first = plan_text(setup);
  const std::vector<SweepRun> plan = plan_sweep(setup.config);
  const SweepContext context = setup.context();
  SweepResults results;
  results.runs.resize(plan.size());
  results.violations.resize(plan.size());
  SweepManifest merged;
  merged.started = first.started;
  std::map<std::string, int> hosts;
  std::string shards;
  for (const std::string& dir : dirs) {
    SweepSetup other;
    SweepManifest manifest;
    read_manifest(dir, other, manifest);
    if (plan_text(other) != plan_of_first) {
      throw std::runtime_error(dir + "/manifest.json: another sweep's plan than " + dirs.front() +
                               "'s");
    }
    if (manifest.version != first.version) {
      throw std::runtime_error(dir + "/manifest.json: made by cobuild " + manifest.version + ", " +
                               dirs.front() + " by " + first.version);
    }
    if (other.shard_count != setup.shard_count) {
      throw std::runtime_error(dir + "/manifest.json: shard " + std::to_string(other.shard_index) +
                               "/" + std::to_string(other.shard_count) + ", " + dirs.front() +
                               " is of " + std::to_string(setup.shard_count));
    }
    if (content_hash(read_text_file((fs::path(dir) / "scene.toml").string())) != setup.scene_hash) {
      throw std::runtime_error(dir + "/scene.toml: not the plan's scene");
    }
    read_results(context, plan, read_text_file((fs::path(dir) / "runs.csv").string()),
                 read_text_file((fs::path(dir) / "violations.csv").string()), dir, results);
    merged.started = std::min(merged.started, manifest.started);
    merged.finished = std::max(merged.finished, manifest.finished);
    ++hosts[manifest.host];
    append_joined(shards, ", ",
                  std::to_string(other.shard_index) + "/" + std::to_string(other.shard_count));
    merged.sources.push_back(dir);
  }
  const std::size_t missing = plan.size() - results.present();
  if (missing > 0) {
    std::size_t first_missing = 0;
    while (results.runs[first_missing])
      ++first_missing;
    throw std::runtime_error(std::to_string(missing) + " of the plan's " +
                             std::to_string(plan.size()) + " runs are in none of the folders " +
                             "(shards " + shards +
                             "); the first: " + describe(context, plan[first_missing]));
  }
  if (force) remove_sweep_outputs(out_dir);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error("--out: cannot create '" + out_dir + "': " + ec.message());
  merged.command_line = {"cobuild", "merge"};
  merged.command_line.insert(merged.command_line.end(), argv.begin(), argv.end());
  merged.version = first.version;
  for (const auto& [host, count] : hosts)
    append_joined(merged.host, ",", host);
  merged.scene_name = first.scene_name;
  merged.runs_total = plan.size();
  merged.runs_in_shard = plan.size();
  SweepSetup whole = setup;
  whole.shard_index = whole.shard_count = 1;
  write_sweep_outputs(out_dir, context, plan, results, manifest_text(whole, merged),
                      setup.scene_text);
  out << "cobuild merge: " << dirs.size() << " folder(s) (shards " << shards << "), " << plan.size()
      << " runs\n";
  print_sweep_summary(out, whole, plan, results, out_dir);
  return kExitOk;
}

int report_command(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  const std::optional<ReportRequest> request = parse_report_request(argv);
  if (!request) {
    out << kReportHelp;
    return kExitOk;
  }
  const std::optional<std::string> dir = request->dir;
  const bool plots = request->plots;
  SweepSetup setup;
  SweepManifest manifest;
  load_folder(*dir, setup, manifest);
  const std::vector<SweepRun> plan = plan_sweep(setup.config);
  SweepResults results;
  results.runs.resize(plan.size());
  results.violations.resize(plan.size());
  read_results(setup.context(), plan, read_text_file((fs::path(*dir) / "runs.csv").string()),
               read_text_file((fs::path(*dir) / "violations.csv").string()), *dir, results);
  std::ostringstream table;
  write_table3(table, setup.context(), plan, results);
  write_file_atomically((fs::path(*dir) / "table3.md").string(), table.str());
  out << "cobuild report " << *dir << ": " << results.present() << " of " << plan.size()
      << " runs; wrote " << (fs::path(*dir) / "table3.md").string() << '\n';
  if (!plots) return kExitOk;
  const int status = run_plots(*dir);
  if (status != 0) {
    err << "cobuild report: error: the plots: " << plot_script() << " exited with " << status
        << " (it needs /usr/bin/python3 with matplotlib: bash run.sh setup)\n";
    return kExitFailure;
  }
  out << "  wrote the plots into " << (fs::path(*dir) / "plots").string() << '\n';
  return kExitOk;
}

}  // namespace

std::optional<MergeRequest> parse_merge_request(const std::vector<std::string>& argv) {
  Args args("merge", argv);
  MergeRequest request;
  while (!args.done()) {
    const std::string flag = args.next();
    if (flag == "--help" || flag == "-h") {
      return std::nullopt;
    } else if (flag == "--out") {
      request.out_dir = args.value(flag);
    } else if (flag == "--force") {
      request.force = true;
    } else if (flag.rfind("-", 0) == 0) {
      throw UsageError("unknown flag '" + flag + "' (see cobuild merge --help)");
    } else {
      request.dirs.push_back(flag);
    }
  }
  if (request.dirs.empty()) {
    throw UsageError("missing DIR (usage: cobuild merge DIR... --out DIR)");
  }
  if (request.out_dir.empty()) {
    throw UsageError("--out: expected an output directory (it is required)");
  }
  return request;
}

std::optional<ReportRequest> parse_report_request(const std::vector<std::string>& argv) {
  Args args("report", argv);
  std::optional<std::string> dir;
  bool plots = true;
  while (!args.done()) {
    const std::string flag = args.next();
    if (flag == "--help" || flag == "-h") {
      return std::nullopt;
    } else if (flag == "--no-plots") {
      plots = false;
    } else if (flag.rfind("-", 0) == 0) {
      throw UsageError("unknown flag '" + flag + "' (see cobuild report --help)");
    } else if (dir) {
      throw UsageError("unexpected argument '" + flag + "' (report takes one DIR)");
    } else {
      dir = flag;
    }
  }
  if (!dir || dir->empty()) throw UsageError("missing DIR (usage: cobuild report DIR)");
  return ReportRequest{*dir, plots};
}

void print_sweep_summary(std::ostream& out, const SweepSetup& setup, std::span<const SweepRun> plan,
                         const SweepResults& results, const std::string& dir) {
  const SweepContext context = setup.context();
  const SweepConfig& c = setup.config;
  long completed = 0, present = 0, violations = 0;
  for (const SweepRun& run : plan) {
    const auto slot = static_cast<std::size_t>(run.index);
    if (!results.runs[slot]) continue;
    ++present;
    completed += results.runs[slot]->completed ? 1 : 0;
    violations += static_cast<long>(results.violations[slot].size());
  }
  constexpr long kShownViolations = 5;
  out << "  completed " << completed << " of " << present << "; invariant violations "
      << violation_totals(results) << (c.base.check_invariants ? "" : " (not checked)") << '\n';
  long shown = 0;
  for (const SweepRun& run : plan) {
    for (const ViolationRecord& v : results.violations[static_cast<std::size_t>(run.index)]) {
      if (shown++ < kShownViolations) out << "    " << v.summary << '\n';
    }
  }
  const std::string violations_path = (fs::path(dir) / "violations.csv").string();
  if (violations > kShownViolations) {
    out << "    ... " << violations - kShownViolations << " more in " << violations_path << '\n';
  }
  // Completed runs per (group, loss, failures) cell, in plan order.
  const std::size_t per_cell = static_cast<std::size_t>(std::max(1, c.runs));
  const std::size_t per_group = c.losses.size() * c.failures.size() * per_cell;
  const std::vector<SweepRun> whole = plan_sweep(c);
  std::map<std::size_t, std::vector<int>> cells;
  for (const SweepRun& run : plan) {
    const auto index = static_cast<std::size_t>(run.index);
    std::vector<int>& group = cells[index / per_group];
    group.resize(c.losses.size() * c.failures.size());
    const std::optional<RunRecord>& record = results.runs[index];
    if (record && record->completed) ++group[(index % per_group) / per_cell];
  }
  for (const auto& [group, counts] : cells) {
    if (cells.size() > 1 || plan.size() < whole.size()) {
      out << "  " << group_label(context, whole[group * per_group]) << ":\n";
    }
    for (std::size_t f = 0; f < c.failures.size(); ++f) {
      out << "  " << c.failures[f] << " failure(s), completed per loss rate:";
      for (std::size_t l = 0; l < c.losses.size(); ++l)
        out << ' ' << counts[l * c.failures.size() + f];
      out << '\n';
    }
  }
  out << "  wrote " << (fs::path(dir) / "runs.csv").string() << ", "
      << (fs::path(dir) / "table3.md").string() << ", " << violations_path << " and "
      << (fs::path(dir) / "manifest.json").string() << '\n';
}

int merge_or_report(const std::string& command, const std::vector<std::string>& argv,
                    std::ostream& out, std::ostream& err) {
  return command == "merge" ? merge_command(argv, out) : report_command(argv, out, err);
}

}  // namespace cobuild::sim::cli
