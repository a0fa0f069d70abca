// PLACEHOLDER (scene helper replaces): scene loading.
#include "cobuild/sim/scene.hpp"

namespace cobuild::sim {
SceneError::SceneError(std::string file, int line, std::string field, std::string message)
    : std::runtime_error(file + ":" + std::to_string(line) + ": " + field + ": " + message),
      file_(std::move(file)), line_(line), field_(std::move(field)) {}
Scene load_scene(const std::string& path) { throw SceneError(path, 0, "", "not implemented"); }
Scene parse_scene(const std::string&, const std::string& path) {
  throw SceneError(path, 0, "", "not implemented");
}
}  // namespace cobuild::sim
