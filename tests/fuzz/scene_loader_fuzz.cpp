// Fuzz target: arbitrary bytes as a scene file. The loader must answer with one SceneError line
// (or a scene), never a crash, a hang or another exception; a scene it accepts must run a few
// steps on both backends without reaching an assertion (its values are float-safe).
#include <cstdint>
#include <string>

#include "cobuild/sim/run.hpp"
#include "cobuild/sim/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cobuild::sim;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Scene scene;
  try {
    scene = parse_scene(text, "fuzz.toml");
  } catch (const SceneError& error) {
    const std::string line = error.what();
    if (line.find('\n') != std::string::npos || line.rfind("fuzz.toml", 0) != 0) __builtin_trap();
    return 0;
  }
  for (const BackendKind backend : {BackendKind::kinematic, BackendKind::box2d}) {
    RunConfig config = default_config(scene);
    config.backend = backend;
    config.max_steps = 3;
    config.failures = 0;
    config.check_invariants = true;
    (void)run_mission(scene, config, nullptr, nullptr);
  }
  return 0;
}
