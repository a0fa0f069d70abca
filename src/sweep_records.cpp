// runs.csv and violations.csv rows: made from a finished run, read back from the files (resume,
// merge, report), written in plan order.
#include "cobuild/sim/sweep_records.hpp"

#include <cstdio>
#include <map>
#include <stdexcept>

#include "cobuild/sim/sweep.hpp"
#include "cobuild/sim/trace.hpp"
#include "text_join.hpp"

namespace cobuild::sim {
namespace {

constexpr char kKeySeparator = '\x1f';

template <typename T>
std::string joined(const std::vector<T>& values, char separator) {
  std::string out;
  for (const T& value : values) {
    if (!out.empty()) out += separator;
    out += std::to_string(value);
  }
  return out;
}

std::string variant_of(const SweepContext& context, const SweepRun& run) {
  return variant_label(context.scenes[run.point], run_config(*context.config, run));
}

// The key's cells of a run, as the CSVs write them (unquoted).
std::vector<std::string> key_cells(const SweepContext& context, const SweepRun& run) {
  std::vector<std::string> cells{std::string(backend_name(run.backend)), variant_of(context, run)};
  for (const std::string& value : grid_values(*context.config, run.point))
    cells.push_back(value);
  cells.push_back(format_general(run.loss));
  cells.push_back(std::to_string(run.failures));
  cells.push_back(std::to_string(run.seed));
  return cells;
}

std::string key_of(const std::vector<std::string>& cells) {
  std::string key;
  for (const std::string& cell : cells) {
    key += cell;
    key += kKeySeparator;
  }
  return key;
}

std::string csv_row(const std::vector<std::string>& cells) {
  std::string row;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i > 0) row += ',';
    row += csv_field(cells[i]);
  }
  row += '\n';
  return row;
}

std::vector<std::string> key_columns(const SweepContext& context) {
  std::vector<std::string> columns{"backend", "variant"};
  for (const GridAxis& axis : context.config->grid)
    columns.push_back(axis.key);
  columns.insert(columns.end(), {"loss", "failures", "seed"});
  return columns;
}

std::string violation_summary_text(const std::string& loss, const std::string& failures,
                                   const std::string& seed, const std::string& step,
                                   std::string robots, const std::string& invariant,
                                   const std::string& what) {
  for (char& c : robots)
    c = c == ';' ? ' ' : c;
  return "loss " + loss + ", " + failures + " failure(s), seed " + seed + ", step " + step +
         " robots [" + robots + "] " + invariant + ": " + what;
}

// The lines of a file's text; a last line without '\n' is dropped (cut by a kill).
std::vector<std::string> complete_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  for (std::size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1)
    lines.push_back(text.substr(start, end - start));
  return lines;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  throw std::runtime_error("no column '" + name + "'");
}

bool flag_cell(const std::string& cell) {
  return cell == "1";
}

double number_cell(const std::string& cell) {
  char* end = nullptr;
  const double value = std::strtod(cell.c_str(), &end);
  if (cell.empty() || end != cell.c_str() + cell.size()) {
    throw std::runtime_error("expected a number, got '" + cell + "'");
  }
  return value;
}

}  // namespace

std::size_t SweepResults::present() const {
  std::size_t count = 0;
  for (const std::optional<RunRecord>& run : runs)
    count += run.has_value() ? 1 : 0;
  return count;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c == '\n' ? ' ' : c;
  }
  out += '"';
  return out;
}

std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

std::string runs_csv_header(const SweepContext& context) {
  std::vector<std::string> columns{"scene", "scene_hash", "backend", "variant"};
  for (const GridAxis& axis : context.config->grid)
    columns.push_back(axis.key);
  columns.insert(columns.end(),
                 {"loss", "failures", "fail_step", "max_steps", "seed", "completed", "steps",
                  "active_time", "messages", "receptions", "delivered", "lost", "distance",
                  "feasible", "failed_leader", "crashed", "violations", "trace_hash"});
  return csv_row(columns);
}

std::string violations_csv_header(const SweepContext& context) {
  std::vector<std::string> columns = key_columns(context);
  columns.insert(columns.end(), {"step", "robots", "invariant", "detail"});
  return csv_row(columns);
}

std::string run_key(const SweepContext& context, const SweepRun& run) {
  return key_of(key_cells(context, run));
}

RunRecord run_record(const SweepContext& context, const SweepRun& run) {
  const RunMetrics& m = run.metrics;
  const RunConfig config = run_config(*context.config, run);
  std::vector<std::string> cells{context.scenes[run.point].name, context.scene_hash,
                                 std::string(backend_name(run.backend)), variant_of(context, run)};
  for (const std::string& value : grid_values(*context.config, run.point))
    cells.push_back(value);
  cells.insert(
      cells.end(),
      {format_general(run.loss), std::to_string(run.failures), std::to_string(config.fail_step),
       std::to_string(config.max_steps), std::to_string(run.seed), m.completed ? "1" : "0",
       std::to_string(m.steps), std::to_string(m.active_time), std::to_string(m.messages),
       std::to_string(m.receptions), std::to_string(m.delivered), std::to_string(m.lost),
       format_fixed(m.distance, 3), m.feasible ? "1" : "0", m.failed_leader ? "1" : "0",
       joined(m.crashed, ';'), std::to_string(m.violations.size()), hex64(m.trace_hash)});
  RunRecord record;
  record.row = csv_row(cells);
  record.completed = m.completed;
  record.feasible = m.feasible;
  record.failed_leader = m.failed_leader;
  record.steps = m.steps;
  record.active_time = static_cast<double>(m.active_time);
  record.messages = static_cast<double>(m.messages);
  return record;
}

std::vector<ViolationRecord> violation_records(const SweepContext& context, const SweepRun& run) {
  std::vector<ViolationRecord> records;
  const std::vector<std::string> key = key_cells(context, run);
  for (const InvariantViolation& v : run.metrics.violations) {
    std::vector<std::string> cells = key;
    const std::string robots = joined(v.robots, ';');
    cells.insert(cells.end(), {std::to_string(v.step), robots, v.invariant});
    std::string row = csv_row(cells);
    row.pop_back();
    // The detail is always quoted (a reader sees one text field, whatever it holds).
    std::string detail = "\"";
    for (char c : v.what) {
      if (c == '"') detail += '"';
      detail += c == '\n' ? ' ' : c;
    }
    row += ",";
    row += detail;
    row += "\"\n";
    records.push_back(
        {std::move(row), v.invariant,
         violation_summary_text(format_general(run.loss), std::to_string(run.failures),
                                std::to_string(run.seed), std::to_string(v.step), robots,
                                v.invariant, v.what)});
  }
  return records;
}

void read_results(const SweepContext& context, std::span<const SweepRun> plan,
                  const std::string& runs_text, const std::string& violations_text,
                  const std::string& where, SweepResults& results) {
  std::map<std::string, std::size_t> slot_of_key;
  for (const SweepRun& run : plan)
    slot_of_key.emplace(run_key(context, run), static_cast<std::size_t>(run.index));
  auto fail = [&](const std::string& file, std::size_t line, const std::string& what) {
    throw std::runtime_error(where + "/" + file + ":" + std::to_string(line + 1) + ": " + what);
  };
  auto key_indices = [&](const std::vector<std::string>& header) {
    std::vector<std::size_t> indices;
    for (const std::string& name : key_columns(context))
      indices.push_back(column(header, name));
    return indices;
  };
  auto key_from = [](const std::vector<std::string>& fields,
                     const std::vector<std::size_t>& indices) {
    std::vector<std::string> cells;
    for (std::size_t i : indices)
      cells.push_back(i < fields.size() ? fields[i] : "");
    return key_of(cells);
  };

  const std::vector<std::string> lines = complete_lines(runs_text);
  const std::string header = runs_csv_header(context);
  if (lines.empty() || lines[0] + "\n" != header) {
    fail("runs.csv", 0,
         "expected this sweep's header '" + header.substr(0, header.size() - 1) + "'");
  }
  const std::vector<std::string> columns = csv_fields(lines[0]);
  const std::vector<std::size_t> run_key_indices = key_indices(columns);
  const std::size_t completed = column(columns, "completed"),
                    feasible = column(columns, "feasible"),
                    leader = column(columns, "failed_leader"), steps = column(columns, "steps"),
                    active = column(columns, "active_time"), messages = column(columns, "messages");
  for (std::size_t l = 1; l < lines.size(); ++l) {
    const std::vector<std::string> fields = csv_fields(lines[l]);
    if (fields.size() != columns.size()) {
      fail("runs.csv", l,
           "expected " + std::to_string(columns.size()) + " fields, got " +
               std::to_string(fields.size()));
    }
    const auto slot = slot_of_key.find(key_from(fields, run_key_indices));
    if (slot == slot_of_key.end()) fail("runs.csv", l, "a run that is not in this sweep's plan");
    std::optional<RunRecord>& record = results.runs[slot->second];
    if (record) fail("runs.csv", l, "a run given twice");
    RunRecord parsed;
    parsed.row = lines[l] + "\n";
    try {
      parsed.completed = flag_cell(fields[completed]);
      parsed.feasible = flag_cell(fields[feasible]);
      parsed.failed_leader = flag_cell(fields[leader]);
      parsed.steps = number_cell(fields[steps]);
      parsed.active_time = number_cell(fields[active]);
      parsed.messages = number_cell(fields[messages]);
    } catch (const std::runtime_error& e) {
      fail("runs.csv", l, e.what());
    }
    record = std::move(parsed);
  }

  const std::vector<std::string> violation_lines = complete_lines(violations_text);
  if (violation_lines.empty()) return;  // no file yet: no violations
  const std::string violation_header = violations_csv_header(context);
  if (violation_lines[0] + "\n" != violation_header) {
    fail("violations.csv", 0, "expected this sweep's header");
  }
  const std::vector<std::string> vcolumns = csv_fields(violation_lines[0]);
  const std::vector<std::size_t> violation_key_indices = key_indices(vcolumns);
  std::vector<std::size_t> text_columns;
  for (const char* name : {"loss", "failures", "seed", "step", "robots", "invariant", "detail"})
    text_columns.push_back(column(vcolumns, name));
  for (std::size_t l = 1; l < violation_lines.size(); ++l) {
    const std::vector<std::string> fields = csv_fields(violation_lines[l]);
    if (fields.size() != vcolumns.size()) fail("violations.csv", l, "expected every column");
    const auto slot = slot_of_key.find(key_from(fields, violation_key_indices));
    if (slot == slot_of_key.end()) fail("violations.csv", l, "a run not in this sweep's plan");
    if (!results.runs[slot->second]) continue;  // its run did not finish: it runs again
    auto text = [&](std::size_t i) { return fields[text_columns[i]]; };
    results.violations[slot->second].push_back(
        {violation_lines[l] + "\n", text(5),
         violation_summary_text(text(0), text(1), text(2), text(3), text(4), text(5), text(6))});
  }
}

void write_runs_csv(std::ostream& out, const SweepContext& context, const SweepResults& results) {
  out << runs_csv_header(context);
  for (const std::optional<RunRecord>& run : results.runs) {
    if (run) out << run->row;
  }
}

void write_violations_csv(std::ostream& out, const SweepContext& context,
                          const SweepResults& results) {
  out << violations_csv_header(context);
  for (const std::vector<ViolationRecord>& run : results.violations) {
    for (const ViolationRecord& v : run)
      out << v.row;
  }
}

std::string violation_totals(const SweepResults& results) {
  std::map<std::string, long> counts;
  for (const std::vector<ViolationRecord>& run : results.violations) {
    for (const ViolationRecord& v : run)
      ++counts[v.invariant];
  }
  long total = 0;
  std::string parts;
  for (const auto& [name, count] : counts) {
    total += count;
    append_joined(parts, ", ", name + ' ' + std::to_string(count));
  }
  return std::to_string(total) + (parts.empty() ? "" : " (" + parts + ")");
}

SweepResults results_of(const SweepContext& context, std::span<const SweepRun> runs) {
  SweepResults results;
  results.runs.resize(runs.size());
  results.violations.resize(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    results.runs[i] = run_record(context, runs[i]);
    results.violations[i] = violation_records(context, runs[i]);
  }
  return results;
}

std::string content_hash(const std::string& bytes) {
  std::uint64_t hash = 0xCBF29CE484222325ull;
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 0x100000001B3ull;
  }
  return hex64(hash);
}

}  // namespace cobuild::sim
