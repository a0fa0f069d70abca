// Fuzz target: arbitrary bytes as the arguments (NUL-separated) of `cobuild run`, `sweep`,
// `merge`, `report`, `torture` and `generate`, and as the lists of --loss and --failures. Parsing
// never touches a file: each bad value must be one UsageError naming a flag, and every value
// accepted must be within its documented range (what the run and the recorder rely on).
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "cli_sweep.hpp"
#include "cobuild/sim/cli.hpp"
#include "cobuild/sim/scene_overrides.hpp"
#include "fuzz/fuzz_input.hpp"

namespace {

using namespace cobuild::sim;
using namespace cobuild::sim::cli;

void require(bool condition) {
  if (!condition) __builtin_trap();
}

// One line (cobuild's main prints a SceneOverrideError, a --set or --grid value's, through
// one_line too).
void check_usage_error(const std::exception& error) {
  const std::string text = one_line(error.what());
  require(!text.empty() && text.find('\n') == std::string::npos);
}

void check_common(const CommonFlags& c) {
  if (c.max_steps) require(*c.max_steps >= 1 && *c.max_steps <= kMaxSteps);
  if (c.fail_step) require(*c.fail_step >= 1 && *c.fail_step <= kMaxSteps);
  const RecordOptions& r = c.record;
  require(r.width >= kRecordMinWidth && r.width <= kRecordMaxSide && r.width % 2 == 0);
  require(r.height >= kRecordMinHeight && r.height <= kRecordMaxSide && r.height % 2 == 0);
  require(r.frames_per_sim_second > 0.0 && r.frames_per_sim_second <= kRecordMaxFramesPerSimSecond);
  require(std::isfinite(r.playback_speed) && r.playback_speed >= 0.0);
  require(r.codec.empty() || r.codec == "avc1" || r.codec == "mp4v");
}

void fuzz_run(const std::vector<std::string>& args) {
  try {
    const auto request = parse_run_request(args);
    if (!request) return;
    check_common(request->common);
    require(request->scene.path.has_value());
    if (request->common.loss) require(*request->common.loss >= 0.0 && *request->common.loss <= 1.0);
  } catch (const UsageError& error) {
    check_usage_error(error);
  } catch (const SceneOverrideError& error) {
    check_usage_error(error);
  }
}

void fuzz_sweep(const std::vector<std::string>& args) {
  try {
    const auto options = parse_sweep_request(args);
    if (!options) return;
    const SweepConfig& c = options->setup.config;
    require(c.runs >= 1 && c.runs <= kMaxRuns && c.jobs >= 1 && c.jobs <= kMaxJobs);
    require(c.seed_base <=
            std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(c.runs - 1));
    for (const double loss : c.losses)
      require(loss >= 0.0 && loss <= 1.0);
    require(!options->out_dir.empty());
  } catch (const UsageError& error) {
    check_usage_error(error);
  } catch (const SceneOverrideError& error) {
    check_usage_error(error);
  }
}

// Parses `args` with `parse`, checking what it accepts with `check`: anything else must be one
// UsageError line.
template <class Parse, class Check>
void fuzz_parser(const std::vector<std::string>& args, Parse parse, Check check) {
  try {
    const auto request = parse(args);
    if (request) check(*request);
  } catch (const UsageError& error) {
    check_usage_error(error);
  }
}

void fuzz_other_commands(const std::vector<std::string>& args) {
  fuzz_parser(args, parse_merge_request,
              [](const MergeRequest& r) { require(!r.dirs.empty() && !r.out_dir.empty()); });
  fuzz_parser(args, parse_report_request, [](const ReportRequest& r) { require(!r.dir.empty()); });
  fuzz_parser(args, parse_torture_request, [](const TortureRequest& r) {
    require(r.missions >= 1 && r.missions <= kMaxTortureMissions);
    require(r.box2d_every >= 0 && r.box2d_every <= kMaxTortureMissions);
    require(r.jobs >= 1 && r.jobs <= kMaxJobs && r.shrink >= 0 && r.keep >= 0);
    require(!r.out.empty());
    require(r.backend == BackendKind::kinematic || r.backend == BackendKind::box2d);
  });
  fuzz_parser(args, parse_generate_request, [](const GenerateRequest& r) {
    const GenerateParams& p = r.params;
    require(p.robots >= 1 && p.robots <= kGenerateMaxRobots);
    require(p.sites >= 1 && p.sites <= kGenerateMaxSites);
    require(p.obstacles >= 0 && p.obstacles <= kGenerateMaxObstacles);
    const int blocks = p.blocks[0] + p.blocks[1] + p.blocks[2];
    require(blocks >= 1 && blocks <= kGenerateMaxBlocks);
    require(p.mix[0] >= 0.0 && p.mix[1] >= 0.0 && p.mix[2] >= 0.0 &&
            p.mix[0] + p.mix[1] + p.mix[2] > 0.0);
    if (p.arena) {
      for (const double side : *p.arena)
        require(side > 0.0 && side <= kGenerateMaxSide);
    }
    if (p.range) require(*p.range >= kGenerateMinRange && *p.range <= kGenerateMaxRange);
    if (r.out) require(!r.out->empty());
  });
}

void fuzz_lists(const std::string& text) {
  try {
    for (const double loss : parse_loss_list(text))
      require(loss >= 0.0 && loss <= 1.0);
  } catch (const std::invalid_argument&) {
  }
  try {
    for (const int count : parse_count_list(text))
      require(count >= 0);
  } catch (const std::invalid_argument&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args = cobuild::fuzz::split_at_nul(data, size);
  if (args.size() > 64) return 0;  // the parsers are linear; long lists add nothing
  // A leading command word is main's, as on the command line: the parsers get the rest.
  for (const char* command : {"run", "sweep", "merge", "report", "torture", "generate"}) {
    if (!args.empty() && args.front() == command) {
      args.erase(args.begin());
      break;
    }
  }
  fuzz_run(args);
  fuzz_sweep(args);
  fuzz_other_commands(args);
  for (const std::string& arg : args)
    fuzz_lists(arg);
  return 0;
}
