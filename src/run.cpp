// PLACEHOLDER (sim helper replaces): the run loop.
#include "cobuild/sim/run.hpp"

namespace cobuild::sim {
std::string_view backend_name(BackendKind kind) {
  return kind == BackendKind::kinematic ? "kinematic" : "box2d";
}
RunConfig default_config(const Scene& scene) {
  RunConfig c;
  c.loss = scene.radio.loss;
  c.failures = scene.faults.failures;
  c.fail_step = scene.faults.fail_step;
  c.max_steps = scene.limits.max_steps;
  return c;
}
RunMetrics run_mission(const Scene&, const RunConfig&, RunObserver*, std::vector<std::string>*) {
  return {};
}
}  // namespace cobuild::sim
