#include "scene_toml.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "cobuild/sim/scene.hpp"

namespace cobuild::sim::scene_detail {

bool Bounds::contains(double value) const {
  const bool above = lo_open ? value > lo : value >= lo;
  const bool below = hi_open ? value < hi : value <= hi;
  return above && below;
}

std::string Bounds::describe(bool integer) const {
  const bool has_lo = lo != -kInfinity;
  const bool has_hi = hi != kInfinity;
  if (has_lo && has_hi) {
    if (integer && !lo_open && !hi_open) {
      return "in " + format_number(lo) + ".." + format_number(hi);
    }
    return std::string("in ") + (lo_open ? "(" : "[") + format_number(lo) + ", " +
           format_number(hi) + (hi_open ? ")" : "]");
  }
  if (has_lo) return (lo_open ? "> " : ">= ") + format_number(lo);
  if (has_hi) return (hi_open ? "< " : "<= ") + format_number(hi);
  return "";
}

std::string format_number(double value) {
  char buffer[64];
  // Whole numbers print as integers ("100000", not "1e+05").
  if (value == std::trunc(value) && std::abs(value) < 1e15) {
    const auto result =
        std::to_chars(buffer, buffer + sizeof buffer, static_cast<long long>(value));
    return std::string(buffer, result.ptr);
  }
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

int line_of(const toml::node& node) {
  return std::max(1, static_cast<int>(node.source().begin.line));
}

int line_of(const toml::key& key) {
  return std::max(1, static_cast<int>(key.source().begin.line));
}

std::string type_phrase(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

void Source::fail(int line, const std::string& field, const std::string& message) const {
  throw SceneError(file_, line, field, message);
}

namespace {

std::string expected_with_bounds(std::string_view what, Bounds bounds, bool integer) {
  std::string text = "expected " + std::string(what);
  const std::string range = bounds.describe(integer);
  if (!range.empty()) text += " " + range;
  return text;
}

}  // namespace

double read_number(const Source& source, const toml::node& node, const std::string& field,
                   Bounds bounds) {
  double value = 0.0;
  if (const auto* integer = node.as_integer()) {
    value = static_cast<double>(integer->get());
  } else if (const auto* floating = node.as_floating_point()) {
    value = floating->get();
  } else {
    source.fail(line_of(node), field,
                expected_with_bounds("a number", bounds, false) + ", got " + type_phrase(node));
  }
  if (!std::isfinite(value)) {
    source.fail(
        line_of(node), field,
        expected_with_bounds("a finite number", bounds, false) + ", got " + format_number(value));
  }
  if (!bounds.contains(value)) {
    source.fail(line_of(node), field,
                expected_with_bounds("a number", bounds, false) + ", got " + format_number(value));
  }
  return value;
}

int read_integer(const Source& source, const toml::node& node, const std::string& field,
                 Bounds bounds) {
  const auto* integer = node.as_integer();
  if (integer == nullptr) {
    source.fail(line_of(node), field,
                expected_with_bounds("an integer", bounds, true) + ", got " + type_phrase(node));
  }
  const std::int64_t value = integer->get();
  // Every integer field fits an int; bounds beyond that range are clamped to it.
  const double lo = std::max(bounds.lo, static_cast<double>(std::numeric_limits<int>::min()));
  const double hi = std::min(bounds.hi, static_cast<double>(std::numeric_limits<int>::max()));
  const Bounds clamped{lo, hi, bounds.lo_open, bounds.hi_open};
  if (!clamped.contains(static_cast<double>(value))) {
    // Say the field's own bounds; an unbounded field says the int range.
    const bool unbounded = bounds.lo == -kInfinity && bounds.hi == kInfinity;
    source.fail(line_of(node), field,
                expected_with_bounds("an integer", unbounded ? clamped : bounds, true) + ", got " +
                    std::to_string(value));
  }
  return static_cast<int>(value);
}

std::string read_string(const Source& source, const toml::node& node, const std::string& field) {
  const auto* text = node.as_string();
  if (text == nullptr) {
    source.fail(line_of(node), field, "expected a string, got " + type_phrase(node));
  }
  return text->get();
}

bool read_bool(const Source& source, const toml::node& node, const std::string& field) {
  const auto* flag = node.as_boolean();
  if (flag == nullptr) {
    source.fail(line_of(node), field,
                "expected a boolean (true or false), got " + type_phrase(node));
  }
  return flag->get();
}

const toml::array& read_array(const Source& source, const toml::node& node,
                              const std::string& field, std::string_view what) {
  const auto* array = node.as_array();
  if (array == nullptr) {
    source.fail(line_of(node), field,
                "expected " + std::string(what) + ", got " + type_phrase(node));
  }
  return *array;
}

std::vector<double> read_numbers(const Source& source, const toml::node& node,
                                 const std::string& field, std::size_t count,
                                 std::string_view shape, Bounds bounds) {
  const std::string what =
      "an array of " + std::to_string(count) + " numbers " + std::string(shape);
  const toml::array& array = read_array(source, node, field, what);
  if (array.size() != count) {
    source.fail(line_of(node), field,
                "expected " + what + ", got " + std::to_string(array.size()) + " element" +
                    (array.size() == 1 ? "" : "s"));
  }
  std::vector<double> values;
  values.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    values.push_back(read_number(source, array[i], field + "[" + std::to_string(i) + "]", bounds));
  }
  return values;
}

coord::Vec2 read_vec2(const Source& source, const toml::node& node, const std::string& field,
                      Bounds bounds) {
  const auto values = read_numbers(source, node, field, 2, "[x, y]", bounds);
  return {values[0], values[1]};
}

Table::Table(const Source& source, const toml::table& table, std::string path,
             std::initializer_list<std::string_view> known_keys)
    : Table(source, table, std::move(path), std::vector<std::string_view>(known_keys)) {}

Table::Table(const Source& source, const toml::table& table, std::string path,
             const std::vector<std::string_view>& known_keys)
    : source_(&source), table_(&table), path_(std::move(path)) {
  reject_unknown_keys(known_keys);
}

void Table::reject_unknown_keys(const std::vector<std::string_view>& known_keys) const {
  // Report the unknown key that comes first in the file.
  const toml::key* first_unknown = nullptr;
  for (const auto& [key, node] : *table_) {
    if (std::find(known_keys.begin(), known_keys.end(), key.str()) != known_keys.end()) continue;
    if (first_unknown == nullptr ||
        scene_detail::line_of(key) < scene_detail::line_of(*first_unknown)) {
      first_unknown = &key;
    }
  }
  if (first_unknown == nullptr) return;
  std::string known;
  for (const auto name : known_keys) {
    if (!known.empty()) known += ", ";
    known += name;
  }
  const std::string where = path_.empty() ? "at the top level" : "in " + path_;
  source_->fail(scene_detail::line_of(*first_unknown), field(first_unknown->str()),
                "unknown key '" + std::string(first_unknown->str()) + "' " + where +
                    "; expected one of: " + known);
}

int Table::line_of(std::string_view key) const {
  const toml::node* node = find(key);
  return node != nullptr ? scene_detail::line_of(*node) : line();
}

std::string Table::field(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void Table::fail(std::string_view key, const std::string& message) const {
  source_->fail(line_of(key), field(key), message);
}

void Table::fail_missing(std::string_view key, std::string_view expected) const {
  const std::string where = path_.empty() ? "at the top level" : "in " + path_;
  source_->fail(line(), field(key),
                "missing required field '" + std::string(key) + "' " + where + " (expected " +
                    std::string(expected) + ")");
}

const toml::node& Table::required(std::string_view key, std::string_view expected) const {
  const toml::node* node = find(key);
  if (node == nullptr) fail_missing(key, expected);
  return *node;
}

double Table::number(std::string_view key, double fallback, Bounds bounds) const {
  const toml::node* node = find(key);
  return node == nullptr ? fallback : read_number(*source_, *node, field(key), bounds);
}

double Table::required_number(std::string_view key, Bounds bounds) const {
  return read_number(*source_, required(key, "a number"), field(key), bounds);
}

int Table::integer(std::string_view key, int fallback, Bounds bounds) const {
  const toml::node* node = find(key);
  return node == nullptr ? fallback : read_integer(*source_, *node, field(key), bounds);
}

int Table::required_integer(std::string_view key, Bounds bounds) const {
  return read_integer(*source_, required(key, "an integer"), field(key), bounds);
}

bool Table::boolean(std::string_view key, bool fallback) const {
  const toml::node* node = find(key);
  return node == nullptr ? fallback : read_bool(*source_, *node, field(key));
}

std::string Table::string(std::string_view key, std::string fallback) const {
  const toml::node* node = find(key);
  return node == nullptr ? fallback : read_string(*source_, *node, field(key));
}

std::string Table::required_string(std::string_view key) const {
  return read_string(*source_, required(key, "a string"), field(key));
}

coord::Vec2 Table::vec2(std::string_view key, coord::Vec2 fallback, Bounds bounds) const {
  const toml::node* node = find(key);
  return node == nullptr ? fallback : read_vec2(*source_, *node, field(key), bounds);
}

coord::Vec2 Table::required_vec2(std::string_view key, Bounds bounds) const {
  return read_vec2(*source_, required(key, "an array [x, y]"), field(key), bounds);
}

std::optional<Table> Table::table(std::string_view key,
                                  std::initializer_list<std::string_view> known_keys) const {
  const toml::node* node = find(key);
  if (node == nullptr) return std::nullopt;
  const auto* sub = node->as_table();
  if (sub == nullptr) fail(key, "expected a table, got " + type_phrase(*node));
  return Table(*source_, *sub, field(key), known_keys);
}

Table Table::required_table(std::string_view key,
                            std::initializer_list<std::string_view> known_keys) const {
  if (!has(key)) fail_missing(key, "a table");
  return *table(key, known_keys);
}

const toml::array* Table::array(std::string_view key, std::string_view what) const {
  const toml::node* node = find(key);
  return node == nullptr ? nullptr : &read_array(*source_, *node, field(key), what);
}

Table array_table(const Source& source, const toml::node& element, const std::string& path,
                  std::initializer_list<std::string_view> known_keys) {
  const auto* table = element.as_table();
  if (table == nullptr) {
    source.fail(line_of(element), path, "expected a table, got " + type_phrase(element));
  }
  return Table(source, *table, path, known_keys);
}

}  // namespace cobuild::sim::scene_detail
