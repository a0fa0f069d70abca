// The cobuild command line. Every bad flag or value gets one line naming the flag and what was
// expected, and exit code 2; a bad scene gets the loader's one line and exit code 1.
#include "cobuild/sim/cli.hpp"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "cli_common.hpp"
#include "cobuild/sim/version.hpp"
#include "json.hpp"

namespace cobuild::sim {
namespace cli {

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

namespace {

// A frame side: even (the video codecs need it) and within the recorder's limits.
int parse_frame_side(const std::string& flag, const std::string& text, int min) {
  const auto value = parse_number<int>(text);
  if (!value || *value < min || *value > kRecordMaxSide || *value % 2 != 0) {
    throw UsageError(flag + ": expected an even number of pixels in [" + std::to_string(min) +
                     ", " + std::to_string(kRecordMaxSide) + "], got '" + text + "'");
  }
  return *value;
}

bool ends_with_ignoring_case(const std::string& text, std::string_view suffix) {
  if (text.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i) {
    const char c = text[text.size() - suffix.size() + i];
    if (std::tolower(static_cast<unsigned char>(c)) != suffix[i]) return false;
  }
  return true;
}

}  // namespace

std::string parse_output_file(const std::string& flag, const std::string& text,
                              std::string_view extension, std::string_view what) {
  if (text.empty()) throw UsageError(flag + ": expected a file name, got ''");
  const std::string name = std::filesystem::path(text).filename().string();
  if (name.empty() || name == "." || name == "..") {
    throw UsageError(flag + ": expected a file name, got the folder '" + text + "'");
  }
  if (!extension.empty() && (!ends_with_ignoring_case(name, extension) || name == extension)) {
    throw UsageError(flag + ": expected a file name ending in " + std::string(extension) + " (" +
                     std::string(what) + "), got '" + text + "'");
  }
  return text;
}

std::string parse_output_folder(const std::string& flag, const std::string& text) {
  if (text.empty()) throw UsageError(flag + ": expected a folder name, got ''");
  return text;
}

bool parse_record_flag(const std::string& flag, Args& args, RecordOptions& record) {
  if (flag == "--width") {
    record.width = parse_frame_side(flag, args.value(flag), kRecordMinWidth);
  } else if (flag == "--height") {
    record.height = parse_frame_side(flag, args.value(flag), kRecordMinHeight);
  } else if (flag == "--fps") {
    const std::string text = args.value(flag);
    const auto value = parse_number<double>(text);
    if (!value || *value <= 0.0 || *value > kRecordMaxFramesPerSimSecond) {
      throw UsageError(flag + ": expected frames per simulated second in (0, " +
                       fixed(kRecordMaxFramesPerSimSecond, 0) + "], got '" + text + "'");
    }
    record.frames_per_sim_second = *value;
  } else if (flag == "--speed") {
    record.playback_speed = parse_positive(flag, args.value(flag), true);
  } else if (flag == "--codec") {
    record.codec = args.value(flag);
    if (record.codec != "avc1" && record.codec != "mp4v") {
      throw UsageError(flag + ": expected avc1 (H.264) or mp4v (MPEG-4 part 2), got '" +
                       record.codec + "'");
    }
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
  } else if (flag == "--radio-model") {
    // Shorthand for --set radio.model=NAME, checked here so the flag is named in the error.
    const std::string name = args.value(flag);
    bool known = false;
    for (const RadioModel model :
         {RadioModel::independent, RadioModel::gilbert_elliott, RadioModel::distance}) {
      known = known || name == radio_model_name(model);
    }
    if (!known) {
      throw UsageError(flag + ": expected independent, gilbert_elliott or distance, got '" + name +
                       "'");
    }
    common.overrides.push_back({flag + " " + name, "radio.model", name});
  } else if (flag == "--set") {
    try {
      common.overrides.push_back(parse_scene_override(flag, args.repeated_value(flag)));
    } catch (const SceneOverrideError& e) {
      throw UsageError(e.what());
    }
  } else {
    return parse_record_flag(flag, args, common.record);
  }
  return true;
}

namespace {

// The crash step `config.fail_step` lies beyond the run: blame what was given last (a flag over
// the scene, the crash step over the run's length), naming the scene's line when it is the scene.
[[noreturn]] void reject_crash_step(const Scene& scene, const RunConfig& config, int failures,
                                    const SetupFlags& given) {
  const std::string steps = std::to_string(config.max_steps);
  const std::string step = std::to_string(config.fail_step);
  if (given.fail_step) {
    throw UsageError("--fail-step: expected a step within the run's " + steps +
                     " steps when robots are to fail, got " + step);
  }
  const SetupLines& lines = scene.lines;
  const std::string fail_step_source = !lines.fail_step_flag.empty() ? lines.fail_step_flag
                                       : lines.fail_step > 0
                                           ? scene.path + ":" + std::to_string(lines.fail_step)
                                           : std::string("its default");
  const std::string crash_step =
      "the crash step " + step + " (faults.fail_step, " + fail_step_source + ")";
  const std::string fail_count = std::to_string(failures) + " robot(s) are to fail, got ";
  if (!lines.fail_step_flag.empty()) {
    throw UsageError(lines.fail_step_flag +
                     ": faults.fail_step: expected a step within the run's " + steps +
                     " steps when " + fail_count + step);
  }
  if (given.max_steps) {
    throw UsageError("--max-steps: expected at least " + crash_step +
                     " when robots are to fail, got " + steps);
  }
  if (!lines.max_steps_flag.empty()) {
    throw UsageError(lines.max_steps_flag + ": run.max_steps: expected at least " + crash_step +
                     " when " + fail_count + steps);
  }
  if (scene.lines.fail_step > 0) {
    throw SceneError(scene.path, scene.lines.fail_step, "faults.fail_step",
                     "expected a step within the run's " + steps + " steps (run.max_steps) when " +
                         std::to_string(failures) + " robot(s) are to fail, got " + step);
  }
  throw SceneError(scene.path, scene.lines.max_steps, "run.max_steps",
                   "expected at least " + crash_step + " when " + std::to_string(failures) +
                       " robot(s) are to fail, got " + steps);
}

}  // namespace

void check_failures(const Scene& scene, const RunConfig& config, int failures,
                    const SetupFlags& given) {
  if (failures > static_cast<int>(scene.team.size())) {
    throw UsageError("--failures: expected at most " + std::to_string(scene.team.size()) +
                     " (the team's size), got " + std::to_string(failures));
  }
  if (failures > 0 && config.fail_step > config.max_steps) {
    reject_crash_step(scene, config, failures, given);
  }
  FaultParams plan = config.faults;
  plan.failures = failures;
  plan.fail_step = config.fail_step;
  const int team = static_cast<int>(scene.team.size());
  if (const int total = scheduled_crashes(plan); total > team) {
    throw UsageError("--failures: the fault schedule crashes " + std::to_string(total) +
                     " robots (" + std::to_string(failures) + " per wave x " +
                     std::to_string(plan.waves) + " waves + " +
                     std::to_string(plan.crashes.size()) + " given in [faults] crash); expected " +
                     "at most the team's " + std::to_string(team));
  }
  if (const int last = last_crash_step(plan); last > config.max_steps) {
    throw UsageError("the fault schedule crashes robots up to step " + std::to_string(last) +
                     " ([faults] fail_step, waves, wave_interval, spread, crash), beyond the " +
                     "run's " + std::to_string(config.max_steps) + " steps (--max-steps)");
  }
}

void apply_common(const CommonFlags& common, RunConfig& config) {
  if (common.backend) config.backend = *common.backend;
  if (common.fail_step) config.fail_step = *common.fail_step;
  if (common.max_steps) config.max_steps = *common.max_steps;
  if (common.variant) config.variant = *common.variant;
}

std::string json_escape(const std::string& text) {
  const std::string quoted = json::quoted(text);
  return quoted.substr(1, quoted.size() - 2);
}

std::string fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

Scene load_scene_or_throw(const std::string& path, std::span<const SceneOverride> overrides) {
  try {
    return load_scene_with(path, overrides);
  } catch (const SceneOverrideError& e) {
    throw UsageError(e.what());
  }
}

}  // namespace cli

namespace {

using namespace cli;

const char* const kMainHelp =
    "cobuild: multi-robot construction simulator (the paper's coordination framework).\n"
    "\n"
    "usage: cobuild run SCENE [options]     one run, readable summary or --json\n"
    "       cobuild sweep SCENE [options]   a grid of runs (backends, variants, any scene field,\n"
    "                                       loss, failures, seeds): runs.csv, table3.md, manifest\n"
    "       cobuild merge DIR... --out DIR  join the folders of a sweep's shards (--shard K/N)\n"
    "       cobuild report DIR              rebuild table3.md and the plots from DIR/runs.csv\n"
    "       cobuild torture [options]       random missions, radio and faults, safety checked\n"
    "       cobuild generate [options]      a scene of any size: robots, capability mix, blocks,\n"
    "                                       sites, arena, obstacles, seed (a scale series)\n"
    "       cobuild COMMAND --help          the options of a command\n"
    "       cobuild --version               the version (git describe at build time)\n"
    "\n"
    "exit codes: 0 ok; 1 a bad scene file or an output that cannot be written; 2 a bad flag or\n"
    "value; 3 --strict and an invariant was violated.\n";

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
  if (args[0] == "--version") {
    out << "cobuild " << version() << '\n';
    return kExitOk;
  }
  const std::string command = one_line(args[0]);
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  try {
    if (command == "run") return run_command(rest, out, err);
    if (command == "sweep") return sweep_command(rest, out, err);
    if (command == "torture") return torture_command(rest, out, err);
    if (command == "generate") return generate_command(rest, out, err);
    if (command == "merge" || command == "report") return merge_or_report(command, rest, out, err);
    err << "cobuild: error: unknown command '" << command
        << "' (expected run, sweep, torture, generate, merge or report; see "
        << "cobuild --help)\n";
    return kExitUsage;
  } catch (const UsageError& e) {
    err << "cobuild " << command << ": error: " << e.what() << '\n';
    return kExitUsage;
  } catch (const SceneOverrideError& e) {
    err << "cobuild " << command << ": error: " << one_line(e.what()) << '\n';
    return kExitUsage;
  } catch (const SceneError& e) {
    err << "cobuild " << command << ": error: " << e.what() << '\n';
    return kExitFailure;
  } catch (const std::exception& e) {
    err << "cobuild " << command << ": error: " << one_line(e.what()) << '\n';
    return kExitFailure;
  }
}

}  // namespace cobuild::sim
