// `cobuild run`: one run, a readable summary or one JSON object, naming every file it wrote.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "cli_common.hpp"
#include "cobuild/sim/run_progress.hpp"
#include "cobuild/sim/step_log.hpp"
#include "cobuild/sim/sweep.hpp"
#include "cobuild/sim/trace.hpp"
#include "stop_signals.hpp"
#include "sweep_store.hpp"

namespace cobuild::sim::cli {
namespace {

const char* const kRunHelp =
    "usage: cobuild run SCENE [options]\n"
    "\n"
    "One run of SCENE (a TOML scene file). Defaults come from the scene.\n"
    "  --backend kinematic|box2d  world backend (default kinematic)\n"
    "  --loss P                   mean probability each receiver loses each message, in [0, 1],\n"
    "                             under any radio model\n"
    "  --radio-model M            independent|gilbert_elliott|distance (--set radio.model=M; its\n"
    "                             parameters and delay, duplication, reordering: docs/radio.md)\n"
    "  --failures K               robots crashed, picked at random from the seed\n"
    "  --fail-step S              step the crashes happen at (steps count from 1)\n"
    "  --seed N                   master seed (default 1)\n"
    "  --max-steps N              stop after N steps\n"
    "  --variant paper|robust     protocol variant (default: the scene's)\n"
    "  --set KEY=VALUE            override a scene field by its TOML path (repeatable), validated\n"
    "                             as in the file: agent.auction_timeout=8, radio.loss=0.3,\n"
    "                             block_kind.B.mass=20, robot.3.start=[1.0,2.0,0.0] (in an array "
    "of\n"
    "                             tables a number picks the element with that id, else that\n"
    "                             position; a word the element of that name); VALUE is TOML, a "
    "bare\n"
    "                             word a string\n"
    "  --trace FILE               write the event trace (messages, roles, beliefs) to FILE\n"
    "  --log FILE                 write the per-step record to FILE: CSV, one row per robot per\n"
    "                             step (pose, role, task beliefs, messages sent and lost;\n"
    "                             columns in docs/step_log.md)\n"
    "  --json                     print one JSON object instead of the summary\n"
    "  --quiet                    no progress on stderr (shown only for runs longer than 2 s:\n"
    "                             a live line on a terminal, else a line every 5 s)\n"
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
    "  --codec avc1|mp4v          force one codec (default: avc1, H.264, else mp4v)\n"
    "  --no-sonar --no-camera --no-messages --no-coalitions   leave layers out\n"
    "Missing folders above every output are created; the summary names each file written.\n";

// What a run wrote, in the order the summary lists them: {what, path}.
using Files = std::vector<std::pair<std::string, std::string>>;

Files files_written(const RecordOptions& record, const std::string& trace_path,
                    const std::string& log_path) {
  Files files;
  if (!record.video_path.empty()) files.emplace_back("video", record.video_path);
  if (!record.frames_dir.empty()) files.emplace_back("frames", record.frames_dir);
  if (const std::string timeline = timeline_path_of(record); !timeline.empty()) {
    files.emplace_back("timeline", timeline);
  }
  if (!trace_path.empty()) files.emplace_back("trace", trace_path);
  if (!log_path.empty()) files.emplace_back("log", log_path);
  return files;
}

// Creates the folders above `path`; returns why it cannot, or empty.
std::string make_parent_dirs(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) return "";
  std::error_code error;
  std::filesystem::create_directories(parent, error);
  if (!error && std::filesystem::is_directory(parent)) return "";
  return "cannot create directory '" + parent.string() + "'" +
         (error ? " (" + error.message() + ")" : "");
}

void print_json(std::ostream& out, const Scene& scene, const RunConfig& config, const RunMetrics& m,
                const Files& files) {
  out << "{\"scene\":\"" << json_escape(scene.path) << "\",\"backend\":\""
      << backend_name(config.backend) << "\",\"variant\":\"" << variant_label(scene, config)
      << "\",\"step_duration_s\":" << scene.world.params.step_duration
      << ",\"loss\":" << config.loss << ",\"failures\":" << config.failures
      << ",\"fail_step\":" << config.fail_step << ",\"seed\":" << config.seed
      << ",\"max_steps\":" << config.max_steps
      << ",\"completed\":" << (m.completed ? "true" : "false")
      << ",\"interrupted\":" << (m.interrupted ? "true" : "false") << ",\"steps\":" << m.steps
      << ",\"active_time\":" << m.active_time << ",\"messages\":" << m.messages
      << ",\"receptions\":" << m.receptions << ",\"delivered\":" << m.delivered
      << ",\"lost\":" << m.lost << ",\"radio\":{\"model\":\""
      << radio_model_name(config.radio.model) << "\",\"delayed\":" << m.delayed
      << ",\"duplicated\":" << m.duplicated << ",\"reordered\":" << m.reordered
      << ",\"expired\":" << m.expired << "}"
      << ",\"faults\":{\"target\":\"" << fault_target_name(config.faults.target)
      << "\",\"waves\":" << config.faults.waves
      << ",\"wave_interval\":" << config.faults.wave_interval
      << ",\"spread\":" << config.faults.spread << ",\"given\":" << config.faults.crashes.size()
      << ",\"aimed\":" << m.aimed_crashes << "}"
      << ",\"distance_m\":" << fixed(m.distance, 3) << ",\"crashed\":[";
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
  out << "],\"files\":{";
  for (std::size_t i = 0; i < files.size(); ++i)
    out << (i ? "," : "") << '"' << files[i].first << "\":\"" << json_escape(files[i].second)
        << '"';
  out << "},\"trace_hash\":\"" << hex64(m.trace_hash) << "\"}\n";
}

// The fault schedule beyond "K random robots at one step", in words; empty for that.
std::string faults_text(const FaultParams& faults) {
  std::string text;
  auto add = [&text](const std::string& part) { text += (text.empty() ? "" : ", ") + part; };
  if (faults.target != FaultTarget::random) {
    add("aimed at " + std::string(fault_target_name(faults.target)));
  }
  if (faults.waves > 1) {
    add(std::to_string(faults.waves) + " waves " + std::to_string(faults.wave_interval) +
        " steps apart");
  }
  if (faults.spread > 0) add("each crash 0.." + std::to_string(faults.spread) + " steps late");
  if (!faults.crashes.empty()) add(std::to_string(faults.crashes.size()) + " given crash(es)");
  return text;
}

// The radio model and impairments in words; empty for today's plain independent loss.
std::string radio_text(const RadioParams& radio) {
  std::string text;
  if (radio.model == RadioModel::gilbert_elliott) {
    text = "gilbert_elliott, mean burst " + fixed(radio.burst_length, 1) + " steps per " +
           std::string(burst_scope_name(radio.burst_scope));
  } else if (radio.model == RadioModel::distance) {
    text = "distance, range " + fixed(radio.range, 1) + " m";
  }
  auto add = [&text](const std::string& part) { text += (text.empty() ? "" : ", ") + part; };
  if (radio.range_limited) add("heard within " + fixed(radio.range, 1) + " m only");
  if (radio.max_delay > 1) add("delay 1.." + std::to_string(radio.max_delay) + " steps");
  if (radio.duplicate > 0.0) add("duplicate " + fixed(radio.duplicate, 3));
  if (radio.reorder > 0.0) add("reorder " + fixed(radio.reorder, 3));
  return text;
}

void print_summary(std::ostream& out, const Scene& scene, const RunConfig& config,
                   const RunMetrics& m, const Files& files) {
  const double step_s = scene.world.params.step_duration;
  out << "cobuild run " << scene.path << '\n';
  out << "  backend      " << backend_name(config.backend) << " (one step = " << fixed(step_s, 3)
      << " s simulated), protocol " << variant_label(scene, config) << '\n';
  out << "  setup        loss " << config.loss << ", " << config.failures << " failure(s) at step "
      << config.fail_step << ", seed " << config.seed << ", at most " << config.max_steps
      << " steps\n";
  FaultParams plan = config.faults;
  plan.failures = config.failures;
  if (const std::string faults = faults_text(config.faults);
      !faults.empty() && scheduled_crashes(plan) > 0) {
    out << "  faults       " << faults << " (" << m.aimed_crashes
        << " crash(es) hit their target)\n";
  }
  if (const std::string radio = radio_text(config.radio); !radio.empty()) {
    out << "  radio        " << radio << '\n';
  }
  if (m.interrupted) {
    out << "  result       INTERRUPTED after " << m.steps << " steps ("
        << fixed(m.steps * step_s, 1) << " s simulated)\n";
  } else if (m.completed) {
    out << "  result       completed in " << m.steps << " steps (" << fixed(m.steps * step_s, 1)
        << " s simulated)\n";
  } else {
    out << "  result       NOT completed after " << m.steps << " steps ("
        << fixed(m.steps * step_s, 1) << " s simulated)\n";
  }
  out << "  active time  " << m.active_time << " robot-steps\n";
  out << "  messages     " << m.messages << " sent, " << m.receptions
      << " receptions: " << m.delivered << " delivered, " << m.lost << " lost";
  if (m.delayed + m.duplicated + m.reordered + m.expired > 0) {
    out << " (" << m.delayed << " delayed, " << m.duplicated << " duplicated, " << m.reordered
        << " reordered, " << m.expired << " expired)";
  }
  out << '\n';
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
  for (std::size_t i = 0; i < files.size(); ++i) {
    out << (i == 0 ? "  written      " : "               ") << files[i].first
        << std::string(9 - files[i].first.size(), ' ') << files[i].second << '\n';
  }
}

}  // namespace

std::optional<RunRequest> parse_run_request(const std::vector<std::string>& argv) {
  Args args("run", argv);
  RunRequest request;
  SceneArg& scene_arg = request.scene;
  CommonFlags& common = request.common;
  while (!args.done()) {
    const std::string flag = args.next();
    if (flag == "--help" || flag == "-h") {
      return std::nullopt;
    } else if (flag == "--loss") {
      common.loss = parse_probability(flag, args.value(flag));
    } else if (flag == "--failures") {
      common.failures = static_cast<int>(parse_integer(flag, args.value(flag), 0, 1'000'000));
    } else if (flag == "--seed") {
      request.seed = parse_seed(flag, args.value(flag));
    } else if (flag == "--trace") {
      request.trace_path = parse_output_file(flag, args.value(flag), "", "trace file");
    } else if (flag == "--log") {
      request.log_path = parse_output_file(flag, args.value(flag), "", "log file");
    } else if (flag == "--json") {
      request.json = true;
    } else if (flag == "--quiet") {
      request.quiet = true;
    } else if (flag == "--check-invariants") {
      request.check = true;
    } else if (flag == "--strict") {
      request.strict = true;
    } else if (flag == "--video") {
      common.record.video_path = parse_output_file(flag, args.value(flag), ".mp4", "an MP4 video");
    } else if (flag == "--frames") {
      common.record.frames_dir = parse_output_folder(flag, args.value(flag));
    } else if (flag == "--timeline") {
      common.record.timeline_path =
          parse_output_file(flag, args.value(flag), ".png", "a PNG image");
    } else if (parse_common_flag(flag, args, common)) {
    } else if (flag.rfind("-", 0) == 0) {
      throw UsageError("unknown flag '" + flag + "' (see cobuild run --help)");
    } else {
      scene_arg.set("run", flag);
    }
  }
  if (!scene_arg.path) throw UsageError("missing SCENE (usage: cobuild run SCENE [options])");
  return request;
}

int run_command(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  const std::optional<RunRequest> request = parse_run_request(argv);
  if (!request) {
    out << kRunHelp;
    return kExitOk;
  }
  const auto& [scene_arg, common, seed, trace_path, log_path, json, quiet, check, strict] =
      *request;
  const Scene scene = load_scene_or_throw(*scene_arg.path, common.overrides);
  RunConfig config = default_config(scene);
  apply_common(common, config);
  if (common.loss) config.loss = *common.loss;
  if (common.failures) config.failures = *common.failures;
  if (seed) config.seed = *seed;
  config.check_invariants = check || strict;
  check_failures(scene, config, config.failures,
                 {common.fail_step.has_value(), common.max_steps.has_value()});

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
  // A file that cannot be opened fails here, before the run, naming the flag and the file.
  const std::unique_ptr<RunObserver> log = log_path.empty() ? nullptr : make_step_log(log_path);
  if (!trace_path.empty()) {
    if (const std::string why = make_parent_dirs(trace_path); !why.empty()) {
      err << "cobuild run: error: --trace: " << why << '\n';
      return kExitFailure;
    }
  }
  const auto clock_start = std::chrono::steady_clock::now();
  ProgressOptions progress_options;
  progress_options.live = isatty(STDERR_FILENO) == 1;
  RunProgress progress(err, progress_options, [clock_start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  });
  ObserverFanOut observers;
  observers.add(recorder.get());
  observers.add(log.get());
  if (!quiet) observers.add(&progress);
  std::vector<std::string> trace;
  const StopSignals signals;
  config.stop = signals.flag();
  const RunMetrics metrics = run_mission(scene, config, observers.empty() ? nullptr : &observers,
                                         trace_path.empty() ? nullptr : &trace);
  recorder.reset();  // finishes the video before the summary says it is there
  if (!trace_path.empty()) {
    std::string text;
    for (const std::string& line : trace)
      text += line + '\n';
    try {
      write_file_atomically(trace_path, text);  // never half a trace under its name
    } catch (const std::exception& e) {
      err << "cobuild run: error: --trace: " << e.what() << '\n';
      return kExitFailure;
    }
  }
  const Files files = files_written(common.record, trace_path, log_path);
  if (json) {
    print_json(out, scene, config, metrics, files);
  } else {
    print_summary(out, scene, config, metrics, files);
  }
  if (metrics.interrupted) {
    err << "cobuild run: interrupted by " << signals.signal_name() << " after step "
        << metrics.steps << "; the files above are complete up to it\n";
    return signals.exit_code();
  }
  return strict && !metrics.violations.empty() ? kExitViolations : kExitOk;
}

}  // namespace cobuild::sim::cli
