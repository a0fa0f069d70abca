#pragma once
// Internal to the scene loader: typed, range-checked reads from a toml++ tree. Every failure throws
// one SceneError naming the file, the line of the offending key or value (the enclosing table's
// line when a field is missing), the field path ("task[3].hard[1]") and what was expected.
#include <array>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "cobuild/coord/types.hpp"

namespace cobuild::sim::scene_detail {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// An interval of allowed values; open or closed at either end.
struct Bounds {
  double lo = -kInfinity;
  double hi = kInfinity;
  bool lo_open = false;
  bool hi_open = false;

  static Bounds any() { return {}; }
  static Bounds positive() { return {0.0, kInfinity, true, false}; }
  static Bounds non_negative() { return {0.0, kInfinity, false, false}; }
  static Bounds at_least(double lo) { return {lo, kInfinity, false, false}; }
  static Bounds closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Bounds open_closed(double lo, double hi) { return {lo, hi, true, false}; }
  static Bounds open(double lo, double hi) { return {lo, hi, true, true}; }

  bool contains(double value) const;
  // "> 0", "in [0, 1]", "in 1..64" (integers), ...
  std::string describe(bool integer) const;
};

std::string format_number(double value);
int line_of(const toml::node& node);
int line_of(const toml::key& key);
// "a string", "an integer", "a floating-point number", ...
std::string type_phrase(const toml::node& node);

// Before toml++ sees a scene's text (toml++ 3.3.0 recurses once per nesting level, so 30,000
// dotted parts overflow the stack, and it has undefined behaviour on some non-ASCII characters
// outside strings): valid UTF-8, ASCII outside strings and comments, at most kMaxTomlNesting
// levels of tables, dotted keys, arrays and inline tables. The first problem and its line.
inline constexpr int kMaxTomlNesting = 32;
struct TextProblem {
  int line = 0;
  std::string message;
};
std::optional<TextProblem> find_unsafe_toml(std::string_view text);

// The file every error names.
class Source {
 public:
  explicit Source(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }
  [[noreturn]] void fail(int line, const std::string& field, const std::string& message) const;

 private:
  std::string file_;
};

// Single values, checked at `field` (the full path used in errors).
double read_number(const Source& source, const toml::node& node, const std::string& field,
                   Bounds bounds);
int read_integer(const Source& source, const toml::node& node, const std::string& field,
                 Bounds bounds);
std::string read_string(const Source& source, const toml::node& node, const std::string& field);
bool read_bool(const Source& source, const toml::node& node, const std::string& field);
const toml::array& read_array(const Source& source, const toml::node& node,
                              const std::string& field, std::string_view what);
coord::Vec2 read_vec2(const Source& source, const toml::node& node, const std::string& field,
                      Bounds bounds);
std::vector<double> read_numbers(const Source& source, const toml::node& node,
                                 const std::string& field, std::size_t count,
                                 std::string_view shape, Bounds bounds);

// One TOML table whose keys are all known: constructing it rejects any key not in `known_keys`
// (so a typo is an error, never silently ignored).
class Table {
 public:
  Table(const Source& source, const toml::table& table, std::string path,
        std::initializer_list<std::string_view> known_keys);
  Table(const Source& source, const toml::table& table, std::string path,
        const std::vector<std::string_view>& known_keys);

  const Source& source() const { return *source_; }
  const toml::table& raw() const { return *table_; }
  const std::string& path() const { return path_; }
  int line() const { return scene_detail::line_of(*table_); }
  // Line of the key's value, or of the table when the key is absent.
  int line_of(std::string_view key) const;
  std::string field(std::string_view key) const;
  const toml::node* find(std::string_view key) const { return table_->get(key); }
  bool has(std::string_view key) const { return find(key) != nullptr; }

  [[noreturn]] void fail(std::string_view key, const std::string& message) const;
  [[noreturn]] void fail_missing(std::string_view key, std::string_view expected) const;
  const toml::node& required(std::string_view key, std::string_view expected) const;

  double number(std::string_view key, double fallback, Bounds bounds = {}) const;
  double required_number(std::string_view key, Bounds bounds = {}) const;
  int integer(std::string_view key, int fallback, Bounds bounds = {}) const;
  int required_integer(std::string_view key, Bounds bounds = {}) const;
  bool boolean(std::string_view key, bool fallback) const;
  std::string string(std::string_view key, std::string fallback) const;
  std::string required_string(std::string_view key) const;
  coord::Vec2 vec2(std::string_view key, coord::Vec2 fallback, Bounds bounds = {}) const;
  coord::Vec2 required_vec2(std::string_view key, Bounds bounds = {}) const;

  // A sub-table (`[a.b]` or an inline `b = {...}`); nullopt when absent.
  std::optional<Table> table(std::string_view key,
                             std::initializer_list<std::string_view> known_keys) const;
  Table required_table(std::string_view key,
                       std::initializer_list<std::string_view> known_keys) const;
  // An array value; nullptr when absent.
  const toml::array* array(std::string_view key, std::string_view what) const;

 private:
  void reject_unknown_keys(const std::vector<std::string_view>& known_keys) const;

  const Source* source_;
  const toml::table* table_;
  std::string path_;
};

// Element `index` of an array of tables (`[[robot]]`) at `path` ("robot[2]").
Table array_table(const Source& source, const toml::node& element, const std::string& path,
                  std::initializer_list<std::string_view> known_keys);

}  // namespace cobuild::sim::scene_detail
