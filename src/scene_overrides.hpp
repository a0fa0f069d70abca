#pragma once
// Internal to the scene loader: applying command-line overrides to the parsed TOML tree.
#include <span>

#include <toml++/toml.h>

#include "cobuild/sim/scene_overrides.hpp"

namespace cobuild::sim::scene_detail {

// Throws SceneOverrideError when a key's path cannot be followed (a segment through a value,
// an index or name that matches no element) or a value is not TOML.
void apply_overrides(toml::table& root, std::span<const SceneOverride> overrides);

}  // namespace cobuild::sim::scene_detail
