// The scene's capability names: the top-level `capabilities = [...]` declaration (the paper's
// four when a scene has none) and the capability lists of robots and tasks, checked against it.
#include <algorithm>
#include <string>

#include "scene_internal.hpp"
#include "scene_toml.hpp"

namespace cobuild::sim::scene_detail {

CapabilityNames read_capability_names(const Table& top) {
  CapabilityNames declaration;
  const toml::array* array =
      top.array("capabilities", "an array of capability names like [\"blob_finder\", \"gripper\"]");
  if (array == nullptr) {
    declaration.names = coord::paper_capability_names();
    return declaration;
  }
  declaration.declared = true;
  if (array->size() > static_cast<std::size_t>(kMaxCapabilities)) {
    top.source().fail(
        line_of((*array)[static_cast<std::size_t>(kMaxCapabilities)]),
        element_field(top, "capabilities", static_cast<std::size_t>(kMaxCapabilities)),
        "too many capabilities: " + std::to_string(array->size()) + ", cobuild's limit is " +
            std::to_string(kMaxCapabilities));
  }
  for (std::size_t i = 0; i < array->size(); ++i) {
    const std::string field = element_field(top, "capabilities", i);
    const int line = line_of((*array)[i]);
    std::string name = read_string(top.source(), (*array)[i], field);
    if (!valid_scene_name(name)) {
      top.source().fail(line, field,
                        "expected a capability name of 1 to " +
                            std::to_string(kMaxCapabilityNameLength) +
                            " letters, digits, '_' or '-', got '" + name + "'");
    }
    const auto first = std::find(declaration.names.begin(), declaration.names.end(), name);
    if (first != declaration.names.end()) {
      const auto at = static_cast<std::size_t>(first - declaration.names.begin());
      top.source().fail(line, field,
                        "capability '" + name + "' is declared twice (" +
                            element_field(top, "capabilities", at) + " at line " +
                            std::to_string(line_of((*array)[at])) + " has it too)");
    }
    declaration.names.push_back(std::move(name));
  }
  return declaration;
}

coord::CapabilitySet read_capabilities(const Table& table, std::string_view key,
                                       const CapabilityNames& declaration) {
  const std::string what = "an array of capability names";
  const toml::array* array = table.array(key, what);
  if (array == nullptr) table.fail_missing(key, what + " like [\"blob_finder\", \"sonar\"]");
  coord::CapabilitySet caps;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const std::string field = element_field(table, key, i);
    const std::string name = read_string(table.source(), (*array)[i], field);
    const auto capability = coord::find_capability(declaration.names, name);
    if (!capability) {
      std::string known;
      for (const std::string& declared : declaration.names) {
        if (!known.empty()) known += ", ";
        known += declared;
      }
      if (known.empty()) known = "none";
      const std::string where =
          declaration.declared
              ? "the scene's capabilities = [...] declares: " + known
              : "known capabilities: " + known +
                    " (the paper's four, implied: the scene has no top-level capabilities = "
                    "[...]; declare every name it uses there)";
      table.source().fail(line_of((*array)[i]), field,
                          "unknown capability '" + name + "'; " + where);
    }
    if (caps.has(*capability)) {
      table.source().fail(line_of((*array)[i]), field, "capability '" + name + "' is listed twice");
    }
    caps.add(*capability);
  }
  return caps;
}

}  // namespace cobuild::sim::scene_detail
