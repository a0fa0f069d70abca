#pragma once
// What the cobuild subcommands share: exit codes, usage errors, strict flag and number parsing,
// the flags common to run and sweep.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "cobuild/sim/recording.hpp"
#include "cobuild/sim/run.hpp"
#include "cobuild/sim/scene.hpp"
#include "cobuild/sim/scene_generate.hpp"
#include "cobuild/sim/scene_overrides.hpp"

namespace cobuild::sim::cli {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr int kExitViolations = 3;
constexpr int kMaxRuns = 1'000'000;
constexpr int kMaxJobs = 256;
constexpr int kMaxSteps = 100'000;  // as a scene's run.max_steps

// The text on one line: newlines, carriage returns and other control characters of an argument
// echoed in an error are written as escapes (\n, \r, \xNN).
inline std::string one_line(std::string_view text) {
  std::string out;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (byte < 0x20 || byte == 0x7F) {
      const char* const digits = "0123456789abcdef";
      out += "\\x";
      out += digits[byte >> 4];
      out += digits[byte & 0xF];
    } else {
      out += c;
    }
  }
  return out;
}

// A bad flag or value: one line, naming the flag (exit code 2).
struct UsageError : std::runtime_error {
  explicit UsageError(const std::string& what) : std::runtime_error(one_line(what)) {}
};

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
  // A flag that may be given again and again (--set, --grid).
  std::string repeated_value(const std::string& flag) {
    if (done()) throw UsageError(flag + ": expected a value after it");
    return next();
  }

 private:
  std::string command_;
  std::vector<std::string> args_;
  std::size_t index_ = 0;
  std::set<std::string> given_;
};

double parse_probability(const std::string& flag, const std::string& text);
long long parse_integer(const std::string& flag, const std::string& text, long long min,
                        long long max);
std::uint64_t parse_seed(const std::string& flag, const std::string& text);
double parse_positive(const std::string& flag, const std::string& text, bool allow_zero);
BackendKind parse_backend(const std::string& text);
coord::ProtocolVariant parse_variant(const std::string& text);

// Flags shared by run and sweep; returns false when `flag` is not one of them.
struct CommonFlags {
  std::optional<BackendKind> backend;
  std::optional<double> loss;   // run only
  std::optional<int> failures;  // run only
  std::optional<int> fail_step;
  std::optional<int> max_steps;
  std::optional<coord::ProtocolVariant> variant;
  std::vector<SceneOverride> overrides;  // --set, in order
  RecordOptions record;
};

// An output file's name from `flag`: not empty, not a folder's, ending in `extension` (any case)
// when one is given; `what` says why in the error ("an MP4 video"). A folder's: not empty.
std::string parse_output_file(const std::string& flag, const std::string& text,
                              std::string_view extension, std::string_view what);
std::string parse_output_folder(const std::string& flag, const std::string& text);
bool parse_record_flag(const std::string& flag, Args& args, RecordOptions& record);
bool parse_common_flag(const std::string& flag, Args& args, CommonFlags& common);
// Failure counts beyond the team, or a crash scheduled after the run's last step, would silently
// give a run with fewer failures than asked for.
// Which of the run-setup values came from flags (the error blames the flag, else the scene's line).
struct SetupFlags {
  bool fail_step = false;
  bool max_steps = false;
};
void check_failures(const Scene& scene, const RunConfig& config, int failures,
                    const SetupFlags& given);
void apply_common(const CommonFlags& common, RunConfig& config);

std::string json_escape(const std::string& text);
std::string fixed(double value, int digits);

// The scene with the --set overrides; a problem they bring is a UsageError naming the flag.
Scene load_scene_or_throw(const std::string& path, std::span<const SceneOverride> overrides);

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

// `cobuild run`'s flags, every value checked; nullopt for --help. Throws UsageError.
struct RunRequest {
  SceneArg scene;
  CommonFlags common;
  std::optional<std::uint64_t> seed;
  std::string trace_path;
  std::string log_path;
  bool json = false;
  bool quiet = false;
  bool check = false;
  bool strict = false;
};
std::optional<RunRequest> parse_run_request(const std::vector<std::string>& argv);

// `cobuild merge`'s flags (nullopt for --help): the shard folders and the merged one.
struct MergeRequest {
  std::vector<std::string> dirs;  // at least one
  std::string out_dir;            // not empty
  bool force = false;
};
std::optional<MergeRequest> parse_merge_request(const std::vector<std::string>& argv);

// `cobuild report`'s flags (nullopt for --help).
struct ReportRequest {
  std::string dir;  // not empty
  bool plots = true;
};
std::optional<ReportRequest> parse_report_request(const std::vector<std::string>& argv);

// `cobuild torture`'s flags (nullopt for --help), each within its range.
struct TortureRequest {
  int missions = 1000;
  std::uint64_t seed = 1;
  BackendKind backend = BackendKind::kinematic;
  int box2d_every = 0;
  int jobs = 1;
  std::string out = "torture-failures";
  int shrink = 5;
  int keep = 50;
};
inline constexpr int kMaxTortureMissions = 100'000'000;
std::optional<TortureRequest> parse_torture_request(const std::vector<std::string>& argv);

// `cobuild generate`'s flags (nullopt for --help): the generator's parameters, each within its
// range, and the file to write (none: the scene goes to the standard output).
struct GenerateRequest {
  GenerateParams params;
  std::optional<std::string> out;
};
std::optional<GenerateRequest> parse_generate_request(const std::vector<std::string>& argv);

int run_command(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err);
int generate_command(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err);
int sweep_command(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err);
int torture_command(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err);
// `merge` or `report`.
int merge_or_report(const std::string& command, const std::vector<std::string>& argv,
                    std::ostream& out, std::ostream& err);

}  // namespace cobuild::sim::cli
