#pragma once
// A small JSON reader and writer for cobuild's own files (manifest.json): objects keep their
// keys' order, numbers keep their text (a 64-bit seed reads back exactly).
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace cobuild::sim::json {

struct Value {
  enum class Kind { null, boolean, number, string, array, object };
  Kind kind = Kind::null;
  bool boolean = false;
  std::string text;                                   // a number's or a string's text
  std::vector<Value> items;                           // array
  std::vector<std::pair<std::string, Value>> fields;  // object, in order

  static Value of(bool value);
  static Value of(const std::string& value);
  static Value of(const char* value) { return of(std::string(value)); }
  static Value number(std::string text);
  static Value array(std::vector<Value> items = {});
  static Value object();
  Value& add(const std::string& key, Value value);  // object: appends, returns *this

  const Value* find(const std::string& key) const;  // object field or nullptr
  bool is_null() const { return kind == Kind::null; }
};

// Throws std::runtime_error naming the offset and what was expected.
Value parse(const std::string& text);
// Two-space indented; arrays of plain values on one line.
std::string write(const Value& value);
std::string quoted(const std::string& text);

// Typed reads that throw std::runtime_error naming `key`.
const Value& field(const Value& object, const std::string& key, Value::Kind kind);
std::string string_field(const Value& object, const std::string& key);
std::int64_t integer_field(const Value& object, const std::string& key);
std::uint64_t unsigned_field(const Value& object, const std::string& key);

}  // namespace cobuild::sim::json
