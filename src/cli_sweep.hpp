#pragma once
// Between `cobuild sweep`'s flags (cli_sweep.cpp) and its run (cli_sweep_run.cpp).
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "sweep_setup.hpp"

namespace cobuild::sim::cli {

struct SweepOptions {
  SweepSetup setup;  // the plan: scene path, sets, config (scenes loaded by the run)
  std::string out_dir;
  bool resume = false;
  bool force = false;
  bool quiet = false;
  bool strict = false;
  std::string videos_dir;
  std::string videos_of = "none";
  RecordOptions record;
  std::vector<std::string> command_line;
};

// `cobuild sweep`'s flags, every value checked; nullopt for --help. Throws UsageError.
std::optional<SweepOptions> parse_sweep_request(const std::vector<std::string>& argv);
int run_sweep_command(SweepOptions& options, std::ostream& out, std::ostream& err);

// What the summary of a finished sweep (or a merge) prints.
void print_sweep_summary(std::ostream& out, const SweepSetup& setup, std::span<const SweepRun> plan,
                         const SweepResults& results, const std::string& dir);

}  // namespace cobuild::sim::cli
