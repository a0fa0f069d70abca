#pragma once
// A sweep's outputs as rows: runs.csv (one row per run), violations.csv (one row per invariant
// violation), table3.md. Rows are text made once, when the run finishes, and kept by plan index,
// so a sweep written as it goes, resumed, sharded and merged, or rebuilt from its CSV files,
// gives the same bytes.
//
// runs.csv columns: scene (the scene's name), scene_hash (FNV-1a 64 of the scene file's bytes),
// backend, variant, one column per --grid key (its value as given), loss, failures, fail_step,
// max_steps, seed, completed (0/1), steps, active_time, messages, receptions, delivered, lost,
// distance (m), feasible (0/1), failed_leader (0/1), crashed (the crashed robots' ids joined by
// ';', empty for none), violations (count), trace_hash. Fields holding ',' or '"' are quoted
// (RFC 4180). violations.csv: backend, variant, the --grid columns, loss, failures, seed, step,
// robots (';'-joined), invariant, detail (quoted).
#include <cstdint>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "cobuild/sim/scene.hpp"

namespace cobuild::sim {

struct SweepConfig;
struct SweepRun;

// What the rows say beyond a run's own results.
struct SweepContext {
  const SweepConfig* config = nullptr;
  std::span<const Scene> scenes;  // per grid point
  std::string scene_hash;         // of the scene file; "" when not known
};

struct RunRecord {
  std::string row;  // the runs.csv line, '\n' included
  bool completed = false;
  bool feasible = false;
  bool failed_leader = false;
  double steps = 0.0;
  double active_time = 0.0;  // robot-steps
  double messages = 0.0;
};

struct ViolationRecord {
  std::string row;        // the violations.csv line, '\n' included
  std::string invariant;  // "two_leaders"
  std::string summary;    // "loss 0.3, 1 failure(s), seed 7, step 12 robots [2 5] two_leaders: ..."
};

// By plan index; a run not (yet) done has no record.
struct SweepResults {
  std::vector<std::optional<RunRecord>> runs;
  std::vector<std::vector<ViolationRecord>> violations;
  std::size_t present() const;
};

std::string runs_csv_header(const SweepContext& context);
std::string violations_csv_header(const SweepContext& context);
RunRecord run_record(const SweepContext& context, const SweepRun& run);
std::vector<ViolationRecord> violation_records(const SweepContext& context, const SweepRun& run);
// The cells naming a run (backend, variant, grid values, loss, failures, seed), joined; the same
// from the plan and from either CSV's row.
std::string run_key(const SweepContext& context, const SweepRun& run);

// One CSV line's fields (RFC 4180 quoting); `line` without its '\n'.
std::vector<std::string> csv_fields(const std::string& line);
std::string csv_field(const std::string& text);  // quoted when it must be

// Reads the rows of a runs.csv (`text`) and its violations.csv into `results`, matching rows to
// `plan` (SweepRun::index is the slot) by key. Throws std::runtime_error naming `where` and the
// line for a header that is not this sweep's, a row of a run not in `plan`, or a run given twice.
// A last line without its '\n' (a write cut by a kill) is dropped, and so are violation rows of
// runs without a runs.csv row (the run is not done until its row is written).
void read_results(const SweepContext& context, std::span<const SweepRun> plan,
                  const std::string& runs_text, const std::string& violations_text,
                  const std::string& where, SweepResults& results);

// Rows in plan order, header first.
void write_runs_csv(std::ostream& out, const SweepContext& context, const SweepResults& results);
void write_violations_csv(std::ostream& out, const SweepContext& context,
                          const SweepResults& results);
// Table 3 and the Figs. 8-10 data, one table per (backend, variant, grid point).
void write_table3(std::ostream& out, const SweepContext& context, std::span<const SweepRun> plan,
                  const SweepResults& results);
// "3 (false_completion 1, two_leaders 2)", or "0".
std::string violation_totals(const SweepResults& results);
// "kinematic, robust, agent.auction_timeout=8": the group a run belongs to.
std::string group_label(const SweepContext& context, const SweepRun& run);

// A sweep's runs with their metrics (plan order) as results.
SweepResults results_of(const SweepContext& context, std::span<const SweepRun> runs);

// The same for a sweep without grid axes, run in memory (tests, benchmarks).
void write_runs_csv(std::ostream& out, const Scene& scene, const SweepConfig& config,
                    const std::vector<SweepRun>& runs);
void write_table3(std::ostream& out, const Scene& scene, const SweepConfig& config,
                  const std::vector<SweepRun>& runs);
void write_violations_csv(std::ostream& out, const Scene& scene, const SweepConfig& config,
                          const std::vector<SweepRun>& runs);
std::string violation_summary(const std::vector<SweepRun>& runs);

// FNV-1a 64 of `bytes`, as 16 hex digits.
std::string content_hash(const std::string& bytes);

}  // namespace cobuild::sim
