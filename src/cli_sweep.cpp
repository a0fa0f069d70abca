// `cobuild sweep`: its flags, into a SweepSetup and the options of the run (cli_sweep_run.cpp).
#include "cli_sweep.hpp"

#include <limits>
#include <set>

#include "cobuild/sim/cli.hpp"

namespace cobuild::sim::cli {
namespace {

const char* const kSweepHelp =
    "usage: cobuild sweep SCENE --out DIR [options]\n"
    "\n"
    "Runs every backend x variant x grid point x loss x failures x seed of the plan (that order,\n"
    "seeds innermost) and writes into DIR: runs.csv (one row per run, appended and flushed as\n"
    "each run finishes, whatever --jobs; at the end sorted into plan order), violations.csv (one\n"
    "row per invariant violation), table3.md (the paper's Table 3 and the Figs. 8-10 data, one\n"
    "table per backend, variant and grid point), manifest.json (the command line, version,\n"
    "host, start and end times, the scene's path and hash, every --set and --grid, the whole\n"
    "plan) and scene.toml (a copy of the scene). Output does not depend on --jobs, --shard or\n"
    "interruptions: a sweep killed at any moment (Ctrl-C, SIGTERM, SIGKILL) keeps every finished\n"
    "run, and --resume runs only the missing ones, ending with the same runs.csv byte for byte.\n"
    "A non-empty DIR is refused unless --resume or --force. The safety invariants are checked\n"
    "every step of every run (two_leaders, two_coalitions, member_follows_crashed_leader,\n"
    "false_completion, execution_role, capability, hard_dependency, soft_dependency,\n"
    "completed_twice, push_without_sync) and liveness at the end of runs without loss and crash;\n"
    "the summary prints their count per invariant and the first few.\n"
    "runs.csv columns: scene, scene_hash, backend, variant, one per --grid key, loss, failures,\n"
    "fail_step, max_steps, seed, completed, steps, active_time, messages, receptions, delivered,\n"
    "lost, distance, feasible, failed_leader, crashed (ids joined by ';'), violations,\n"
    "trace_hash. violations.csv: backend, variant, the --grid keys, loss, failures, seed, step,\n"
    "robots (';'-joined), invariant, detail.\n"
    "  --loss SPEC                loss rates: START:STOP:STEP (inclusive), A,B,C or A (default 0)\n"
    "  --failures LIST            failure counts: A,B,C, FIRST:LAST or A (default 0)\n"
    "  --runs N                   seeds per cell (default 100)\n"
    "  --seed-base N              first seed (default 1); seeds are N..N+runs-1 in every cell\n"
    "  --jobs N                   worker threads (default 1)\n"
    "  --out DIR                  output directory (created; must be empty or absent)\n"
    "  --resume                   finish the sweep in DIR: run only the runs not in its runs.csv\n"
    "                             (the same flags and scene, else refused; an empty DIR starts)\n"
    "  --force                    replace the cobuild outputs in DIR (plots included)\n"
    "  --shard K/N                run only the plan's runs i with i mod N = K-1 (K in 1..N); join\n"
    "                             the N folders with `cobuild merge`\n"
    "  --backend LIST             world backends: kinematic, box2d or kinematic,box2d\n"
    "  --variant LIST             protocol variants: paper, robust or paper,robust (default: the\n"
    "                             scene's)\n"
    "  --radio-model M            independent|gilbert_elliott|distance for every run (docs/\n"
    "                             radio.md); --grid radio.model=independent,gilbert_elliott "
    "sweeps\n"
    "                             it, and --loss is the mean loss rate under any of them\n"
    "  --set KEY=VALUE            override a scene field by its TOML path (repeatable; as for\n"
    "                             `cobuild run`, see its --help)\n"
    "  --grid KEY=V1,V2,...       sweep a scene field over values (repeatable: every combination;\n"
    "                             commas inside [..], {..} or \"..\" do not split); runs.csv gets "
    "a\n"
    "                             column KEY. The loss and failure counts are --loss and "
    "--failures\n"
    "  --fail-step S --max-steps N   as for `cobuild run` (default: the scene's)\n"
    "  --quiet                    no progress on stderr (default: a live line on a terminal, else\n"
    "                             a line every 5 s: runs done, runs/s, time left, runs failed)\n"
    "  --no-invariants            skip the invariant checks (they are on in sweeps)\n"
    "  --strict                   exit 3 if any invariant is violated (after writing DIR)\n"
    "  --videos DIR               render chosen runs to DIR (with --videos-of)\n"
    "  --videos-of failed|all|none   which runs to render (default none; failed: not completed)\n"
    "  --width PX --height PX --fps F --speed S   video options as for `cobuild run`\n"
    "exit codes: as cobuild --help; 130 or 143 when interrupted by SIGINT or SIGTERM (the runs\n"
    "finished are in DIR: --resume finishes the sweep).\n";

std::vector<std::string> split_list(const std::string& flag, const std::string& text) {
  std::vector<std::string> parts;
  std::string part;
  int depth = 0;
  bool quoted = false;
  for (char c : text) {
    if (c == '"') quoted = !quoted;
    if (!quoted && (c == '[' || c == '{')) ++depth;
    if (!quoted && (c == ']' || c == '}')) --depth;
    if (c == ',' && depth == 0 && !quoted) {
      parts.push_back(part);
      part.clear();
    } else {
      part += c;
    }
  }
  parts.push_back(part);
  for (const std::string& p : parts) {
    if (p.empty()) throw UsageError(flag + " " + text + ": expected values joined by ','");
  }
  return parts;
}

GridAxis parse_grid(const std::string& text) {
  const std::size_t equals = text.find('=');
  if (equals == std::string::npos || equals == 0 || equals + 1 == text.size()) {
    throw UsageError("--grid " + text + ": expected KEY=V1,V2,... (agent.auction_timeout=2,6,12)");
  }
  GridAxis axis{text.substr(0, equals), split_list("--grid", text.substr(equals + 1))};
  (void)parse_scene_override("--grid", axis.key + "=" + axis.values.front());  // the key's form
  std::set<std::string> seen;
  for (const std::string& value : axis.values) {
    if (!seen.insert(value).second) {
      throw UsageError("--grid " + text + ": the value " + value + " is given twice");
    }
  }
  return axis;
}

// The sweep's own axes are flags: a scene value for them would be silently replaced.
void check_swept_key(const std::string& origin, const std::string& key) {
  if (key == "radio.loss" || key == "faults.failures") {
    throw UsageError(origin + ": sweeps take the loss rates and failure counts from --loss and " +
                     "--failures (the scene's " + key + " is not used)");
  }
}

}  // namespace

std::optional<SweepOptions> parse_sweep_request(const std::vector<std::string>& argv) {
  Args args("sweep", argv);
  SceneArg scene_arg;
  CommonFlags common;
  SweepOptions options;
  SweepSetup& setup = options.setup;
  SweepConfig& sweep = setup.config;
  std::optional<std::vector<BackendKind>> backends;
  std::optional<std::vector<std::optional<coord::ProtocolVariant>>> variants;
  bool invariants = true;
  while (!args.done()) {
    const std::string flag = args.next();
    if (flag == "--help" || flag == "-h") {
      return std::nullopt;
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
      options.out_dir = parse_output_folder(flag, args.value(flag));
    } else if (flag == "--resume") {
      options.resume = true;
    } else if (flag == "--force") {
      options.force = true;
    } else if (flag == "--quiet") {
      options.quiet = true;
    } else if (flag == "--shard") {
      const std::string text = args.value(flag);
      const std::size_t slash = text.find('/');
      const auto k = parse_number<int>(text.substr(0, slash));
      const auto n =
          slash == std::string::npos ? std::nullopt : parse_number<int>(text.substr(slash + 1));
      if (!k || !n || *n < 1 || *n > kMaxRuns || *k < 1 || *k > *n) {
        throw UsageError("--shard: expected K/N with 1 <= K <= N, got '" + text + "'");
      }
      setup.shard_index = *k;
      setup.shard_count = *n;
    } else if (flag == "--backend") {
      const std::string text = args.value(flag);
      backends.emplace();
      for (const std::string& name : split_list(flag, text))
        backends->push_back(parse_backend(name));
    } else if (flag == "--variant") {
      const std::string text = args.value(flag);
      variants.emplace();
      for (const std::string& name : split_list(flag, text))
        variants->emplace_back(parse_variant(name));
    } else if (flag == "--grid") {
      sweep.grid.push_back(parse_grid(args.repeated_value(flag)));
    } else if (flag == "--videos") {
      options.videos_dir = parse_output_folder(flag, args.value(flag));
    } else if (flag == "--videos-of") {
      options.videos_of = args.value(flag);
      if (options.videos_of != "failed" && options.videos_of != "all" &&
          options.videos_of != "none") {
        throw UsageError("--videos-of: expected failed, all or none, got '" + options.videos_of +
                         "'");
      }
    } else if (flag == "--no-invariants") {
      invariants = false;
    } else if (flag == "--strict") {
      options.strict = true;
    } else if (parse_common_flag(flag, args, common)) {
    } else if (flag.rfind("-", 0) == 0) {
      throw UsageError("unknown flag '" + flag + "' (see cobuild sweep --help)");
    } else {
      scene_arg.set("sweep", flag);
    }
  }
  if (!scene_arg.path) throw UsageError("missing SCENE (usage: cobuild sweep SCENE --out DIR)");
  if (options.out_dir.empty()) {
    throw UsageError("--out: expected an output directory (it is required)");
  }
  if (options.videos_of != "none" && options.videos_dir.empty()) {
    throw UsageError("--videos: expected a directory when --videos-of is " + options.videos_of);
  }
  if (!options.videos_dir.empty() && options.videos_of == "none") options.videos_of = "failed";
  if (options.strict && !invariants) {
    throw UsageError(
        "--strict: expected the invariant checks on (it cannot go with --no-invariants)");
  }
  // Seeds are seed_base..seed_base+runs-1: none may wrap past 2^64-1 to 0.
  if (sweep.seed_base >
      std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(sweep.runs - 1)) {
    throw UsageError("--seed-base: expected at most " +
                     std::to_string(std::numeric_limits<std::uint64_t>::max() -
                                    static_cast<std::uint64_t>(sweep.runs - 1)) +
                     " so that the " + std::to_string(sweep.runs) +
                     " seeds of --runs fit in 64 bits, got " + std::to_string(sweep.seed_base));
  }
  if (options.resume && options.force) {
    throw UsageError("--force: expected either --resume or --force, not both");
  }
  std::set<std::string> keys;
  for (const SceneOverride& o : common.overrides) {
    check_swept_key(o.origin, o.key);
    keys.insert(o.key);
  }
  for (const GridAxis& axis : sweep.grid) {
    check_swept_key("--grid " + axis.key, axis.key);
    if (!keys.insert(axis.key).second) {
      throw UsageError("--grid " + axis.key + ": the key is given twice (by --grid or --set)");
    }
  }
  setup.scene_path = *scene_arg.path;
  setup.sets = common.overrides;
  setup.fail_step = common.fail_step;
  setup.max_steps = common.max_steps;
  sweep.base.check_invariants = invariants;
  sweep.backends = backends.value_or(std::vector<BackendKind>{BackendKind::kinematic});
  sweep.variants = variants.value_or(std::vector<std::optional<coord::ProtocolVariant>>{{}});
  options.record = common.record;
  options.command_line = {"cobuild", "sweep"};
  options.command_line.insert(options.command_line.end(), argv.begin(), argv.end());
  return options;
}

int sweep_command(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  std::optional<SweepOptions> options = parse_sweep_request(argv);
  if (!options) {
    out << kSweepHelp;
    return kExitOk;
  }
  return run_sweep_command(*options, out, err);
}

}  // namespace cobuild::sim::cli
