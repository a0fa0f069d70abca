#pragma once
// Scene fields overridden from the command line (`--set KEY=VALUE`, each value of `--grid`):
// edits to the parsed TOML tree before it becomes a Scene, so an overridden value is validated
// exactly as the same value in the file would be.
//
// KEY is the field's TOML path, segments joined by '.': `agent.auction_timeout`, `radio.loss`,
// `block_kind.B.mass`. In an array of tables (`[[robot]]`, `[[task]]`, ...) a whole-number segment
// picks the element whose `id` is that number (`robot.3.start`), else (elements without ids) the
// element at that 0-based position; another segment picks the element whose `name` it is
// (`robot_kind.pioneer.mass`). In an array of values a segment is a 0-based position
// (`robot.3.start.2`). Missing tables on the way are created, as writing them in the file would.
// VALUE is a TOML value (8, 0.3, true, "text", [1.5, 2.0, 0.0], {center = [1, 2]}); a bare word
// that is not one (paper) is taken as a string.
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "cobuild/sim/scene.hpp"

namespace cobuild::sim {

struct SceneOverride {
  std::string origin;  // the flag as given, "--set agent.auction_timeout=8": every error names it
  std::string key;     // "agent.auction_timeout"
  std::string value;   // "8"
};

// A bad override: one line beginning with the flag's origin (a command-line error, exit 2).
class SceneOverrideError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "KEY=VALUE" given to `flag` ("--set") into an override; throws SceneOverrideError.
SceneOverride parse_scene_override(const std::string& flag, const std::string& text);

// The scene at `path` with `overrides` applied in order. A problem of the file itself is its
// SceneError, as load_scene gives it; one the overrides bring is a SceneOverrideError naming
// the override(s) to blame.
Scene load_scene_with(const std::string& path, std::span<const SceneOverride> overrides);

}  // namespace cobuild::sim
