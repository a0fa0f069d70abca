#pragma once
// A sweep's folder on disk while it runs and when it ends: runs.csv and violations.csv grow by
// one flushed write per finished run (in the order runs finish, violation rows before the run's
// row, so a run is done exactly when its runs.csv row is there); at the end both are rewritten
// in plan order and table3.md, manifest.json and the scene's copy are written. Every rewrite
// goes through a temporary file and a rename: a kill at any moment leaves whole files.
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "cobuild/sim/sweep.hpp"

namespace cobuild::sim {

// The files cobuild writes into a sweep folder (plots/ included); --force removes these only.
void remove_sweep_outputs(const std::string& dir);
// The names of what is in `dir` (empty when it does not exist).
std::vector<std::string> folder_entries(const std::string& dir);
// Writes `text` to `path` through `path`.tmp and a rename; throws std::runtime_error.
void write_file_atomically(const std::string& path, const std::string& text);
std::string read_text_file(const std::string& path);  // "" when absent

class SweepAppender {
 public:
  // Rewrites DIR/runs.csv and DIR/violations.csv to hold `done` (header first), then keeps them
  // open for appending. Throws std::runtime_error.
  SweepAppender(const std::string& dir, const SweepContext& context, const SweepResults& done);
  ~SweepAppender();
  SweepAppender(const SweepAppender&) = delete;
  SweepAppender& operator=(const SweepAppender&) = delete;

  // One finished run, flushed to the kernel before returning (callers serialise). Throws
  // std::runtime_error when a write fails.
  void append(const RunRecord& run, const std::vector<ViolationRecord>& violations);

 private:
  std::FILE* runs_ = nullptr;
  std::FILE* violations_ = nullptr;
  std::string dir_;
};

// The end of a sweep (or a merge, or a report): runs.csv and violations.csv in plan order,
// table3.md, and (when not empty) manifest.json and scene.toml.
void write_sweep_outputs(const std::string& dir, const SweepContext& context,
                         std::span<const SweepRun> plan, const SweepResults& results,
                         const std::string& manifest, const std::string& scene_text);

}  // namespace cobuild::sim
