// The step profile (RunConfig::profile, for bench/scaling_bench): a profiled run is the same run,
// and its parts are disjoint pieces of its steps' time.
#include <gtest/gtest.h>

#include <string>

#include "cobuild/physics/step_profile.hpp"
#include "cobuild/sim/run.hpp"
#include "cobuild/sim/scene.hpp"

namespace cobuild::sim {
namespace {

TEST(StepProfile, AProfiledRunIsTheSameRunAndItsPartsFitInItsSteps) {
  const Scene scene = load_scene(std::string(COBUILD_SOURCE_DIR) + "/scenes/construction.toml");
  for (const BackendKind backend : {BackendKind::kinematic, BackendKind::box2d}) {
    RunConfig config = default_config(scene);
    config.backend = backend;
    config.loss = 0.3;
    config.failures = 1;
    config.max_steps = 40;
    const RunMetrics plain = run_mission(scene, config);
    physics::StepProfile profile;
    config.profile = &profile;
    const RunMetrics profiled = run_mission(scene, config);
    SCOPED_TRACE(std::string(backend_name(backend)));
    EXPECT_EQ(profiled.trace_hash, plain.trace_hash);
    EXPECT_EQ(profiled.steps, plain.steps);
    EXPECT_EQ(profile.steps, static_cast<long>(plain.steps));
    for (const double part :
         {profile.medium, profile.agents, profile.sensing, profile.behaviours, profile.physics})
      EXPECT_GT(part, 0.0);
    EXPECT_LE(
        profile.medium + profile.agents + profile.sensing + profile.behaviours + profile.physics,
        profile.total);
  }
}

}  // namespace
}  // namespace cobuild::sim
