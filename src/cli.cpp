// The cobuild command line. Every bad flag or value gets one line naming the flag and what was
// expected, and exit code 2; a bad scene gets the loader's one line and exit code 1.
#include "cobuild/sim/cli.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "cobuild/sim/recording.hpp"
#include "cobuild/sim/run.hpp"
#include "cobuild/sim/scene.hpp"
#include "cobuild/sim/sweep.hpp"
#include "cobuild/sim/trace.hpp"

namespace cobuild::sim {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr int kExitViolations = 3;
constexpr int kMaxRuns = 1'000'000;
constexpr int kMaxJobs = 256;
constexpr int kMaxSteps = 10'000'000;
constexpr int kMaxPixels = 8192;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const char* const kMainHelp =
    "cobuild: multi-robot construction simulator (the paper's coordination framework).\n"
    "\n"
    "usage: cobuild run SCENE [options]     one run, readable summary or --json\n"
    "       cobuild sweep SCENE [options]   loss x failures x seeds, runs.csv and table3.md\n"
    "       cobuild COMMAND --help          the options of a command\n"
    "\n"
    "exit codes: 0 ok; 1 a bad scene file or an output that cannot be written; 2 a bad flag or\n"
    "value; 3 --strict and an invariant was violated.\n";

const char* const kRunHelp =
    "usage: cobuild run SCENE [options]\n"
    "\n"
    "One run of SCENE (a TOML scene file). Defaults come from the scene.\n"
    "  --backend kinematic|box2d  world backend (default kinematic)\n"
    "  --loss P                   probability each receiver loses each message, in [0, 1]\n"
    "  --failures K               robots crashed, picked at random from the seed\n"
    "  --fail-step S              step the crashes happen at (steps count from 1)\n"
    "  --seed N                   master seed (default 1)\n"
    "  --max-steps N              stop after N steps\n"
    "  --variant paper|robust     protocol variant (default: the scene's)\n"
    "  --trace FILE               write the event trace (messages, roles, beliefs) to FILE\n"
    "  --json                     print one JSON object instead of the summary\n"
    "  --check-invariants         check the safety invariants every step and liveness at the\n"
    "                             end; violations are listed in the summary (and --json)\n"
    "  --strict                   as --check-invariants, and exit 3 if any is violated\n"
    "recording:\n"
    "  --video FILE.mp4           write a video of the run\n"
    "  --frames DIR               write one PNG per frame to DIR\n"
    "  --timeline FILE.png        timeline image (default beside the video)\n"
    "  --width PX --height PX     frame size (default 1280x720)\n"
    "  --fps F                    frames per simulated second (default 2)\n"
    "  --speed S                  simulated seconds per video second (default: video <= 60 s)\n"
    "  --codec FOURCC             force one codec, e.g. mp4v (default: avc1, else mp4v)\n"
    "  --no-sonar --no-camera --no-messages --no-coalitions   leave layers out\n";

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

// Strict number parsing: the whole text must be the number.
template <typename T>
std::optional<T> parse_number(const std::string& text) {
  T value{};
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (text.empty()) return std::nullopt;
  if constexpr (std::is_floating_point_v<T>) {
    // from_chars for double is available in GCC 12; reject "inf"/"nan" explicitly.
    const auto result = std::from_chars(first, last, value);
    if (result.ec != std::errc() || result.ptr != last || !std::isfinite(value)) {
      return std::nullopt;
    }
  } else {
    if (*first == '+') ++first;
    const auto result = std::from_chars(first, last, value);
    if (result.ec != std::errc() || result.ptr != last) return std::nullopt;
  }
  return value;
}

class Args {
 public:
  Args(std::string command, std::vector<std::string> args)
      : command_(std::move(command)), args_(std::move(args)) {}

  bool done() const { return index_ >= args_.size(); }
  const std::string& next() { return args_[index_++]; }
  std::string value(const std::string& flag) {
    if (done() || (args_[index_].rfind("--", 0) == 0 && args_[index_].size() > 2 &&
                   !std::isdigit(static_cast<unsigned char>(args_[index_][2])))) {
      throw UsageError(flag + ": expected a value after it");
    }
    // A repeated flag would silently override the first value.
    if (!given_.insert(flag).second) throw UsageError(flag + ": expected once, given twice");
    return next();
  }

 private:
  std::string command_;
  std::vector<std::string> args_;
  std::size_t index_ = 0;
  std::set<std::string> given_;
};

double parse_probability(const std::string& flag, const std::string& text) {
  const auto value = parse_number<double>(text);
  if (!value || *value < 0.0 || *value > 1.0) {
    throw UsageError(flag + ": expected a probability in [0, 1], got '" + text + "'");
  }
  return *value;
}

long long parse_integer(const std::string& flag, const std::string& text, long long min,
                        long long max) {
  const auto value = parse_number<long long>(text);
  if (!value || *value < min || *value > max) {
    throw UsageError(flag + ": expected a whole number in [" + std::to_string(min) + ", " +
                     std::to_string(max) + "], got '" + text + "'");
  }
  return *value;
}

std::uint64_t parse_seed(const std::string& flag, const std::string& text) {
  const auto value = parse_number<std::uint64_t>(text);
  if (!value || text[0] == '-') {
    throw UsageError(flag + ": expected a non-negative whole number (64-bit), got '" + text + "'");
  }
  return *value;
}

double parse_positive(const std::string& flag, const std::string& text, bool allow_zero) {
  const auto value = parse_number<double>(text);
  if (!value || *value < 0.0 || (!allow_zero && *value == 0.0)) {
    throw UsageError(flag + ": expected a " + (allow_zero ? "non-negative" : "positive") +
                     " number, got '" + text + "'");
  }
  return *value;
}

BackendKind parse_backend(const std::string& text) {
  if (text == "kinematic") return BackendKind::kinematic;
  if (text == "box2d") return BackendKind::box2d;
  throw UsageError("--backend: expected kinematic or box2d, got '" + text + "'");
}

coord::ProtocolVariant parse_variant(const std::string& text) {
  if (text == "paper") return coord::ProtocolVariant::paper;
  if (text == "robust") return coord::ProtocolVariant::robust;
  throw UsageError("--variant: expected paper or robust, got '" + text + "'");
}

// Flags shared by run and sweep; returns false when `flag` is not one of them.
struct CommonFlags {
  std::optional<BackendKind> backend;
  std::optional<double> loss;   // run only
  std::optional<int> failures;  // run only
  std::optional<int> fail_step;
  std::optional<int> max_steps;
  std::optional<coord::ProtocolVariant> variant;
  RecordOptions record;
};

bool parse_record_flag(const std::string& flag, Args& args, RecordOptions& record) {
  if (flag == "--width") {
    record.width = static_cast<int>(parse_integer(flag, args.value(flag), 16, kMaxPixels));
  } else if (flag == "--height") {
    record.height = static_cast<int>(parse_integer(flag, args.value(flag), 16, kMaxPixels));
  } else if (flag == "--fps") {
    record.frames_per_sim_second = parse_positive(flag, args.value(flag), false);
  } else if (flag == "--speed") {
    record.playback_speed = parse_positive(flag, args.value(flag), true);
  } else if (flag == "--codec") {
    record.codec = args.value(flag);
  } else if (flag == "--no-sonar") {
    record.draw_sonar = false;
  } else if (flag == "--no-camera") {
    record.draw_camera = false;
  } else if (flag == "--no-messages") {
    record.draw_messages = false;
  } else if (flag == "--no-coalitions") {
    record.draw_coalitions = false;
  } else {
    return false;
  }
  return true;
}

bool parse_common_flag(const std::string& flag, Args& args, CommonFlags& common) {
  if (flag == "--backend") {
    common.backend = parse_backend(args.value(flag));
  } else if (flag == "--fail-step") {
    common.fail_step = static_cast<int>(parse_integer(flag, args.value(flag), 1, kMaxSteps));
  } else if (flag == "--max-steps") {
    common.max_steps = static_cast<int>(parse_integer(flag, args.value(flag), 1, kMaxSteps));
  } else if (flag == "--variant") {
    common.variant = parse_variant(args.value(flag));
  } else {
    return parse_record_flag(flag, args, common.record);
  }
  return true;
}

// Failure counts beyond the team, or a crash scheduled after the run's last step, would silently
// give a run with fewer failures than asked for.
void check_failures(const Scene& scene, const RunConfig& config, int failures) {
  if (failures > static_cast<int>(scene.team.size())) {
    throw UsageError("--failures: expected at most " + std::to_string(scene.team.size()) +
                     " (the team's size), got " + std::to_string(failures));
  }
  if (failures > 0 && config.fail_step > config.max_steps) {
    throw UsageError("--fail-step: expected a step within the run's " +
                     std::to_string(config.max_steps) + " steps when robots are to fail, got " +
                     std::to_string(config.fail_step));
  }
}

void apply_common(const CommonFlags& common, RunConfig& config) {
  if (common.backend) config.backend = *common.backend;
  if (common.fail_step) config.fail_step = *common.fail_step;
  if (common.max_steps) config.max_steps = *common.max_steps;
  if (common.variant) config.variant = *common.variant;
}

std::string json_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof buffer, "\\u%04x", static_cast<unsigned>(c));
          out += buffer;
        } else {
          out += c;
        }
    }
  }
  return out;
}

std::string fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

void print_json(std::ostream& out, const Scene& scene, const RunConfig& config,
                const RunMetrics& m) {
  out << "{\"scene\":\"" << json_escape(scene.path) << "\",\"backend\":\""
      << backend_name(config.backend) << "\",\"variant\":\"" << variant_label(scene, config)
      << "\",\"step_duration_s\":" << scene.world.params.step_duration
      << ",\"loss\":" << config.loss << ",\"failures\":" << config.failures
      << ",\"fail_step\":" << config.fail_step << ",\"seed\":" << config.seed
      << ",\"max_steps\":" << config.max_steps
      << ",\"completed\":" << (m.completed ? "true" : "false") << ",\"steps\":" << m.steps
      << ",\"active_time\":" << m.active_time << ",\"messages\":" << m.messages
      << ",\"receptions\":" << m.receptions << ",\"delivered\":" << m.delivered
      << ",\"lost\":" << m.lost << ",\"distance_m\":" << fixed(m.distance, 3) << ",\"crashed\":[";
  for (std::size_t i = 0; i < m.crashed.size(); ++i)
    out << (i ? "," : "") << m.crashed[i];
  out << "],\"failed_leader\":" << (m.failed_leader ? "true" : "false")
      << ",\"feasible\":" << (m.feasible ? "true" : "false") << ",\"tasks\":[";
  for (std::size_t t = 0; t < scene.mission.tasks.size(); ++t) {
    out << (t ? "," : "") << "{\"id\":" << t << ",\"name\":\""
        << json_escape(scene.mission.tasks[t].name) << "\",\"completed_step\":"
        << (t < m.task_completed_step.size() ? m.task_completed_step[t] : -1) << '}';
  }
  out << "],\"invariants_checked\":" << (config.check_invariants ? "true" : "false")
      << ",\"violations\":[";
  for (std::size_t i = 0; i < m.violations.size(); ++i) {
    const InvariantViolation& v = m.violations[i];
    out << (i ? "," : "") << "{\"step\":" << v.step << ",\"robots\":[";
    for (std::size_t r = 0; r < v.robots.size(); ++r)
      out << (r ? "," : "") << v.robots[r];
    out << "],\"invariant\":\"" << json_escape(v.invariant) << "\",\"what\":\""
        << json_escape(v.what) << "\"}";
  }
  out << "],\"trace_hash\":\"" << hex64(m.trace_hash) << "\"}\n";
}

void print_summary(std::ostream& out, const Scene& scene, const RunConfig& config,
                   const RunMetrics& m) {
  const double step_s = scene.world.params.step_duration;
  out << "cobuild run " << scene.path << '\n';
  out << "  backend      " << backend_name(config.backend) << " (one step = " << fixed(step_s, 3)
      << " s simulated), protocol " << variant_label(scene, config) << '\n';
  out << "  setup        loss " << config.loss << ", " << config.failures << " failure(s) at step "
      << config.fail_step << ", seed " << config.seed << ", at most " << config.max_steps
      << " steps\n";
  if (m.completed) {
    out << "  result       completed in " << m.steps << " steps (" << fixed(m.steps * step_s, 1)
        << " s simulated)\n";
  } else {
    out << "  result       NOT completed after " << m.steps << " steps ("
        << fixed(m.steps * step_s, 1) << " s simulated)\n";
  }
  out << "  active time  " << m.active_time << " robot-steps\n";
  out << "  messages     " << m.messages << " sent, " << m.receptions
      << " receptions: " << m.delivered << " delivered, " << m.lost << " lost\n";
  out << "  distance     " << fixed(m.distance, 1) << " m\n";
  out << "  crashed      ";
  if (m.crashed.empty()) out << "none";
  for (std::size_t i = 0; i < m.crashed.size(); ++i)
    out << (i ? ", " : "") << m.crashed[i];
  out << " (a leader among them: " << (m.failed_leader ? "yes" : "no")
      << "; mission still feasible: " << (m.feasible ? "yes" : "no") << ")\n";
  out << "  tasks        (step each completed, - never)\n";
  for (std::size_t t = 0; t < scene.mission.tasks.size(); ++t) {
    const int at = t < m.task_completed_step.size() ? m.task_completed_step[t] : -1;
    out << "    " << t << ' ' << scene.mission.tasks[t].name << ": "
        << (at < 0 ? std::string("-") : std::to_string(at)) << '\n';
  }
  if (config.check_invariants) {
    out << "  invariants   " << m.violations.size() << " violation(s)\n";
    for (const InvariantViolation& v : m.violations) {
      out << "    step " << v.step << " robots [";
      for (std::size_t r = 0; r < v.robots.size(); ++r)
        out << (r ? " " : "") << v.robots[r];
      out << "] " << v.invariant << ": " << v.what << '\n';
    }
  }
  out << "  trace hash   " << hex64(m.trace_hash) << '\n';
}

Scene load_scene_or_throw(const std::string& path) {
  return load_scene(path);
}

struct SceneArg {
  std::optional<std::string> path;
  void set(const std::string& command, const std::string& text) {
    if (path) {
      throw UsageError("unexpected argument '" + text + "' (" + command +
                       " takes one SCENE; flags start with --)");
    }
    path = text;
  }
};

int run_command(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  Args args("run", argv);
  SceneArg scene_arg;
  CommonFlags common;
  std::optional<std::uint64_t> seed;
  std::string trace_path;
  bool json = false;
  bool check = false;
  bool strict = false;
  while (!args.done()) {
    const std::string flag = args.next();
    if (flag == "--help" || flag == "-h") {
      out << kRunHelp;
      return kExitOk;
    } else if (flag == "--loss") {
      common.loss = parse_probability(flag, args.value(flag));
    } else if (flag == "--failures") {
      common.failures = static_cast<int>(parse_integer(flag, args.value(flag), 0, 1'000'000));
    } else if (flag == "--seed") {
      seed = parse_seed(flag, args.value(flag));
    } else if (flag == "--trace") {
      trace_path = args.value(flag);
    } else if (flag == "--json") {
      json = true;
    } else if (flag == "--check-invariants") {
      check = true;
    } else if (flag == "--strict") {
      strict = true;
    } else if (flag == "--video") {
      common.record.video_path = args.value(flag);
    } else if (flag == "--frames") {
      common.record.frames_dir = args.value(flag);
    } else if (flag == "--timeline") {
      common.record.timeline_path = args.value(flag);
    } else if (parse_common_flag(flag, args, common)) {
    } else if (flag.rfind("-", 0) == 0) {
      throw UsageError("unknown flag '" + flag + "' (see cobuild run --help)");
    } else {
      scene_arg.set("run", flag);
    }
  }
  if (!scene_arg.path) throw UsageError("missing SCENE (usage: cobuild run SCENE [options])");
  const Scene scene = load_scene_or_throw(*scene_arg.path);
  RunConfig config = default_config(scene);
  apply_common(common, config);
  if (common.loss) config.loss = *common.loss;
  if (common.failures) config.failures = *common.failures;
  if (seed) config.seed = *seed;
  config.check_invariants = check || strict;
  check_failures(scene, config, config.failures);

  std::unique_ptr<RunObserver> recorder;
  const bool wants_recording = !common.record.video_path.empty() ||
                               !common.record.frames_dir.empty() ||
                               !common.record.timeline_path.empty();
  if (wants_recording) {
    try {
      recorder = make_recorder(common.record);
    } catch (const std::exception& e) {
      err << "cobuild run: error: " << e.what() << '\n';
      return kExitFailure;
    }
  }
  std::vector<std::string> trace;
  const RunMetrics metrics =
      run_mission(scene, config, recorder.get(), trace_path.empty() ? nullptr : &trace);
  recorder.reset();  // finishes the video before the summary says it is there
  if (!trace_path.empty()) {
    std::ofstream file(trace_path);
    for (const std::string& line : trace)
      file << line << '\n';
    if (!file) {
      err << "cobuild run: error: --trace: cannot write '" << trace_path << "'\n";
      return kExitFailure;
    }
  }
  if (json) {
    print_json(out, scene, config, metrics);
  } else {
    print_summary(out, scene, config, metrics);
  }
  return strict && !metrics.violations.empty() ? kExitViolations : kExitOk;
}

std::string video_name(const SweepRun& run) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "loss%.2f_fail%d_seed%llu", run.loss, run.failures,
                static_cast<unsigned long long>(run.seed));
  return buffer;
}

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

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream stream(text);
  while (std::getline(stream, part, separator))
    parts.push_back(trim(part));
  if (!text.empty() && text.back() == separator) parts.push_back("");
  return parts;
}

}  // namespace

std::vector<double> parse_loss_list(const std::string& text) {
  constexpr std::size_t kMaxValues = 10'000;
  auto probability = [&](const std::string& part) {
    const auto value = parse_number<double>(part);
    if (!value || *value < 0.0 || *value > 1.0) {
      throw std::invalid_argument(
          "expected START:STOP:STEP, A,B,C or A with loss rates in [0, 1], "
          "got '" +
          text + "'");
    }
    return *value;
  };
  std::vector<double> out;
  if (text.find(':') != std::string::npos) {
    const std::vector<std::string> parts = split(text, ':');
    if (parts.size() != 3) {
      throw std::invalid_argument("expected START:STOP:STEP, got '" + text + "'");
    }
    const double start = probability(parts[0]);
    const double stop = probability(parts[1]);
    const auto step = parse_number<double>(parts[2]);
    if (!step || *step <= 0.0) {
      throw std::invalid_argument("expected a positive STEP in START:STOP:STEP, got '" + text +
                                  "'");
    }
    if (stop < start) throw std::invalid_argument("expected START <= STOP, got '" + text + "'");
    const double count = std::floor((stop - start) / *step + 1e-9) + 1.0;
    if (count > static_cast<double>(kMaxValues)) {
      throw std::invalid_argument("at most " + std::to_string(kMaxValues) + " loss rates, got '" +
                                  text + "'");
    }
    for (int i = 0; i < static_cast<int>(count); ++i) {
      // Rounded to 1e-9 so 0:1:0.1 gives 0.3, not 0.30000000000000004.
      const double value = std::round((start + i * *step) * 1e9) / 1e9;
      out.push_back(std::min(value, 1.0));
    }
    return out;
  }
  for (const std::string& part : split(text, ','))
    out.push_back(probability(part));
  if (out.empty()) throw std::invalid_argument("expected at least one loss rate");
  return out;
}

std::vector<int> parse_count_list(const std::string& text) {
  auto count = [&](const std::string& part) {
    const auto value = parse_number<int>(part);
    if (!value || *value < 0 || part[0] == '-') {
      throw std::invalid_argument(
          "expected non-negative whole numbers as A,B,C, FIRST:LAST or A, "
          "got '" +
          text + "'");
    }
    return *value;
  };
  std::vector<int> out;
  if (text.find(':') != std::string::npos) {
    const std::vector<std::string> parts = split(text, ':');
    if (parts.size() != 2) throw std::invalid_argument("expected FIRST:LAST, got '" + text + "'");
    const int first = count(parts[0]);
    const int last = count(parts[1]);
    if (last < first || last - first > 10'000) {
      throw std::invalid_argument("expected FIRST <= LAST (at most 10000 values), got '" + text +
                                  "'");
    }
    for (int v = first; v <= last; ++v)
      out.push_back(v);
    return out;
  }
  for (const std::string& part : split(text, ','))
    out.push_back(count(part));
  if (out.empty()) throw std::invalid_argument("expected at least one count");
  return out;
}

int cli_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    (args.empty() ? err : out) << kMainHelp;
    return args.empty() ? kExitUsage : kExitOk;
  }
  const std::string command = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  try {
    if (command == "run") return run_command(rest, out, err);
    if (command == "sweep") return sweep_command(rest, out, err);
    err << "cobuild: error: unknown command '" << command << "' (expected run or sweep; see "
        << "cobuild --help)\n";
    return kExitUsage;
  } catch (const UsageError& e) {
    err << "cobuild " << command << ": error: " << e.what() << '\n';
    return kExitUsage;
  } catch (const SceneError& e) {
    err << "cobuild " << command << ": error: " << e.what() << '\n';
    return kExitFailure;
  } catch (const std::exception& e) {
    err << "cobuild " << command << ": error: " << e.what() << '\n';
    return kExitFailure;
  }
}

}  // namespace cobuild::sim
