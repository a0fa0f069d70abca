#include "sweep_store.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cobuild::sim {
namespace {

namespace fs = std::filesystem;

const char* const kOutputs[] = {"runs.csv", "violations.csv", "table3.md", "manifest.json",
                                "scene.toml"};

std::string in(const std::string& dir, const std::string& name) {
  return (fs::path(dir) / name).string();
}

// Plots an older plot_sweep.py left beside the data: fig8_steps.png and the like.
bool old_plot(const std::string& name) {
  const bool image = name.ends_with(".png") || name.ends_with(".svg");
  return image && (name.starts_with("fig") || name.starts_with("completion"));
}

std::FILE* open_append(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "ab");
  if (file == nullptr) {
    throw std::runtime_error("cannot append to '" + path + "': " + std::strerror(errno));
  }
  return file;
}

void put(std::FILE* file, const std::string& text, const std::string& what) {
  if (std::fwrite(text.data(), 1, text.size(), file) != text.size() || std::fflush(file) != 0) {
    throw std::runtime_error("cannot write " + what + ": " + std::strerror(errno));
  }
}

}  // namespace

void remove_sweep_outputs(const std::string& dir) {
  std::error_code ec;
  for (const char* name : kOutputs) {
    fs::remove(in(dir, name), ec);
    fs::remove(in(dir, std::string(name) + ".tmp"), ec);
  }
  fs::remove_all(in(dir, "plots"), ec);
  for (const std::string& name : folder_entries(dir)) {
    if (old_plot(name)) fs::remove(in(dir, name), ec);
  }
}

std::vector<std::string> folder_entries(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
    file << text;
    file.flush();
    if (!file) throw std::runtime_error("cannot write '" + temporary + "'");
  }
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) throw std::runtime_error("cannot rename '" + temporary + "': " + ec.message());
}

std::string read_text_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return "";
  std::ostringstream text;
  text << file.rdbuf();
  return std::move(text).str();
}

SweepAppender::SweepAppender(const std::string& dir, const SweepContext& context,
                             const SweepResults& done)
    : dir_(dir) {
  std::ostringstream runs, violations;
  write_runs_csv(runs, context, done);
  write_violations_csv(violations, context, done);
  // Violations first: a violation row without its run's row is dropped on resume.
  write_file_atomically(in(dir, "violations.csv"), violations.str());
  write_file_atomically(in(dir, "runs.csv"), runs.str());
  violations_ = open_append(in(dir, "violations.csv"));
  runs_ = open_append(in(dir, "runs.csv"));
}

SweepAppender::~SweepAppender() {
  if (runs_ != nullptr) std::fclose(runs_);
  if (violations_ != nullptr) std::fclose(violations_);
}

void SweepAppender::append(const RunRecord& run, const std::vector<ViolationRecord>& violations) {
  std::string rows;
  for (const ViolationRecord& v : violations)
    rows += v.row;
  if (!rows.empty()) put(violations_, rows, in(dir_, "violations.csv"));
  put(runs_, run.row, in(dir_, "runs.csv"));
}

void write_sweep_outputs(const std::string& dir, const SweepContext& context,
                         std::span<const SweepRun> plan, const SweepResults& results,
                         const std::string& manifest, const std::string& scene_text) {
  std::ostringstream runs, violations, table;
  write_runs_csv(runs, context, results);
  write_violations_csv(violations, context, results);
  write_table3(table, context, plan, results);
  if (!scene_text.empty()) write_file_atomically(in(dir, "scene.toml"), scene_text);
  write_file_atomically(in(dir, "violations.csv"), violations.str());
  write_file_atomically(in(dir, "runs.csv"), runs.str());
  write_file_atomically(in(dir, "table3.md"), table.str());
  if (!manifest.empty()) write_file_atomically(in(dir, "manifest.json"), manifest);
}

}  // namespace cobuild::sim
