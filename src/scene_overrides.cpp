// Command-line overrides of scene fields (see cobuild/sim/scene_overrides.hpp): the key's path
// is followed through the parsed TOML tree and the value put in place before the tree becomes
// a Scene, so the loader validates it as it would the file's own value.
#include "cobuild/sim/scene_overrides.hpp"

#include <charconv>
#include <cstdint>
#include <optional>
#include <string_view>

#include "scene_overrides.hpp"
#include "scene_toml.hpp"
#include "text_join.hpp"

namespace cobuild::sim {
namespace {

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> segments;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = key.find('.', start);
    segments.push_back(key.substr(start, dot == std::string::npos ? dot : dot - start));
    if (dot == std::string::npos) return segments;
    start = dot + 1;
  }
}

std::optional<std::size_t> whole_number(const std::string& text) {
  std::size_t value = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || result.ec != std::errc() || result.ptr != text.data() + text.size()) {
    return std::nullopt;
  }
  return value;
}

// A word TOML cannot read as a value (paper, kinematic) is a string; anything that looks like
// TOML's own syntax and fails is an error, not a silently different string.
bool bare_word(const std::string& value) {
  if (value.empty()) return false;
  for (char c : value) {
    if (c == '"' || c == '\'' || c == '[' || c == ']' || c == '{' || c == '}' || c == '=' ||
        c == '#' || c == '\n' || c == '\r') {
      return false;
    }
  }
  return true;
}

toml::table parse_value(const SceneOverride& o) {
  if (const auto problem = scene_detail::find_unsafe_toml("value = " + o.value)) {
    throw SceneOverrideError(o.origin + ": " + problem->message);
  }
  try {
    toml::table parsed = toml::parse("value = " + o.value, o.origin);
    if (parsed.get("value") != nullptr && parsed.size() == 1) return parsed;
  } catch (const toml::parse_error&) {
  }
  if (bare_word(o.value)) {
    toml::table parsed;
    parsed.insert("value", o.value);
    return parsed;
  }
  throw SceneOverrideError(o.origin +
                           ": expected a TOML value after '=' (a number, true or false, a "
                           "\"string\", an [array] or an {inline table}; a bare word is a string)");
}

// The position of the element of an array of tables that `segment` names: by id, by position
// (elements without ids) or by name.
std::size_t element_position(const toml::array& array, const std::string& segment,
                             const std::string& path, const SceneOverride& o) {
  const std::optional<std::size_t> number = whole_number(segment);
  bool any_id = false;
  for (std::size_t i = 0; i < array.size(); ++i) {
    const toml::table* element = array[i].as_table();
    if (element == nullptr) continue;
    const toml::node* id = element->get("id");
    const toml::node* name = element->get("name");
    any_id = any_id || id != nullptr;
    const bool by_id = number && id != nullptr && id->as_integer() != nullptr &&
                       id->as_integer()->get() == static_cast<std::int64_t>(*number);
    const bool by_name = !number && name != nullptr && name->as_string() != nullptr &&
                         name->as_string()->get() == segment;
    if (by_id || by_name) return i;
  }
  if (number && !any_id && *number < array.size()) return *number;
  throw SceneOverrideError(
      o.origin + ": " + path + " has no element " +
      (number ? (any_id ? "with id " : "at position ") + segment : "named '" + segment + "'") +
      " (it has " + std::to_string(array.size()) + ")");
}

void apply_one(toml::table& root, const SceneOverride& o) {
  const std::vector<std::string> segments = split_key(o.key);
  toml::table value = parse_value(o);
  toml::node* current = &root;
  std::string path;  // the key so far
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const std::string& segment = segments[s];
    const bool last = s + 1 == segments.size();
    const std::string here = path;
    append_joined(path, ".", segment);
    if (toml::table* table = current->as_table()) {
      if (last) {
        table->insert_or_assign(segment, std::move(*value.get("value")));
        return;
      }
      toml::node* next = table->get(segment);
      if (next == nullptr) next = &table->insert_or_assign(segment, toml::table{}).first->second;
      current = next;
    } else if (toml::array* array = current->as_array()) {
      const bool of_tables = !array->empty() && array->is_array_of_tables();
      if (of_tables) {
        const std::size_t position = element_position(*array, segment, here, o);
        if (last) {
          array->replace(array->cbegin() + static_cast<std::ptrdiff_t>(position),
                         std::move(*value.get("value")));
          return;
        }
        current = &(*array)[position];
      } else {
        const std::optional<std::size_t> position = whole_number(segment);
        if (!position || *position >= array->size() || !last) {
          throw SceneOverrideError(o.origin + ": " + here + " is an array of " +
                                   std::to_string(array->size()) +
                                   " values: expected a position 0.." +
                                   std::to_string(array->size() == 0 ? 0 : array->size() - 1) +
                                   " as the key's last segment, got '" + segment + "'");
        }
        array->replace(array->cbegin() + static_cast<std::ptrdiff_t>(*position),
                       std::move(*value.get("value")));
        return;
      }
    } else {
      throw SceneOverrideError(o.origin + ": " + here + " is a value, not a table: no field '" +
                               segment + "' in it");
    }
  }
}

// The loader's name for the key's field ("robot[2].start"), "" when the path cannot be followed.
std::string field_of(const toml::table& root, const SceneOverride& o) {
  std::string field;
  const toml::node* current = &root;
  for (const std::string& segment : split_key(o.key)) {
    const toml::array* array = current != nullptr ? current->as_array() : nullptr;
    if (array != nullptr && array->is_array_of_tables()) {
      try {
        const std::size_t position = element_position(*array, segment, "", o);
        field += '[';
        field += std::to_string(position);
        field += ']';
        current = &(*array)[position];
      } catch (const SceneOverrideError&) {
        return "";
      }
    } else if (array != nullptr) {
      field += '[';
      field += segment;
      field += ']';
      current = nullptr;
    } else {
      append_joined(field, ".", segment);
      const toml::table* table = current != nullptr ? current->as_table() : nullptr;
      current = table != nullptr ? table->get(segment) : nullptr;
    }
  }
  return field;
}

// Whether an error at `error_field` is about the field `field` (or inside it, or its table).
bool concerns(const std::string& error_field, const std::string& field) {
  auto within = [](const std::string& inner, const std::string& outer) {
    return inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 &&
           (inner[outer.size()] == '.' || inner[outer.size()] == '[');
  };
  return !field.empty() &&
         (error_field == field || within(error_field, field) || within(field, error_field));
}

// The loader's message without its "FILE:LINE: FIELD: " prefix.
std::string bare_message(const SceneError& error) {
  std::string prefix = error.file();
  if (error.line() > 0) {
    prefix += ':';
    prefix += std::to_string(error.line());
  }
  if (!error.field().empty()) prefix += ": " + error.field();
  prefix += ": ";
  const std::string text = error.what();
  return text.rfind(prefix, 0) == 0 ? text.substr(prefix.size()) : text;
}

}  // namespace

SceneOverride parse_scene_override(const std::string& flag, const std::string& text) {
  const std::size_t equals = text.find('=');
  const std::string origin = flag + " " + text;
  if (equals == std::string::npos || equals == 0) {
    throw SceneOverrideError(origin + ": expected KEY=VALUE, KEY a scene field's TOML path " +
                             "(agent.auction_timeout=8)");
  }
  SceneOverride o{origin, text.substr(0, equals), text.substr(equals + 1)};
  for (const std::string& segment : split_key(o.key)) {
    if (segment.empty()) {
      throw SceneOverrideError(
          origin + ": expected a key of non-empty segments joined by '.', got '" + o.key + "'");
    }
  }
  return o;
}

namespace scene_detail {

void apply_overrides(toml::table& root, std::span<const SceneOverride> overrides) {
  for (const SceneOverride& o : overrides)
    apply_one(root, o);
}

}  // namespace scene_detail

Scene load_scene_with(const std::string& path, std::span<const SceneOverride> overrides) {
  Scene plain = load_scene(path);
  if (overrides.empty()) return plain;
  try {
    return load_scene(path, overrides);
  } catch (const SceneError& error) {
    // Blame the override whose field the error is about; else all of them, with the loader's
    // whole message (the error is elsewhere, caused by their values).
    const toml::table root = toml::parse_file(path);
    for (const SceneOverride& o : overrides) {
      if (concerns(error.field(), field_of(root, o))) {
        throw SceneOverrideError(o.origin + ": " + error.field() + ": " + bare_message(error));
      }
    }
    std::string origins;
    for (const SceneOverride& o : overrides)
      append_joined(origins, " ", o.origin);
    throw SceneOverrideError(origins + ": " + error.what());
  }
}

}  // namespace cobuild::sim
