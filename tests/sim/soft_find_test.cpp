// Soft dependencies hold for finds (the paper's III.A: a task "may start, cannot complete
// before" its soft dependencies), end to end: the agents' knowledge (Command::soft_deps_completed)
// holds a find that has found its object until its dependency is completed, on both backends, and
// the invariant checker sees no violation.
#include <gtest/gtest.h>

#include <string>

#include "cobuild/sim/run.hpp"
#include "cobuild/sim/scene.hpp"
#include "paper_scene.hpp"

namespace cobuild::sim {
namespace {

std::string violations_text(const RunMetrics& m) {
  std::string out;
  for (const InvariantViolation& v : m.violations)
    out += "step " + std::to_string(v.step) + " " + v.invariant + ": " + v.what + "\n";
  return out;
}

// Table 1's mission with find B1 (task 1) soft-dependent on find C (task 4).
Scene soft_find_scene(Scene scene) {
  scene.mission.tasks[1].soft_deps = {4};
  return scene;
}

TEST(SoftDependencies, AFindCompletesOnlyAfterItsSoftDependencyKinematic) {
  const Scene plain = testing::paper_scene();
  const Scene scene = soft_find_scene(plain);
  int held_back = 0;  // runs where B1 is found before C without the dependency
  for (const double loss : {0.0, 0.3}) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      RunConfig config = default_config(scene);
      config.loss = loss;
      config.seed = seed;
      const RunMetrics m = run_mission(scene, config);
      EXPECT_TRUE(m.violations.empty()) << "loss " << loss << " seed " << seed << "\n"
                                        << violations_text(m);
      if (loss == 0.0) {
        EXPECT_TRUE(m.completed) << "seed " << seed;
      }
      ASSERT_GT(m.task_completed_step[4], 0);
      EXPECT_GE(m.task_completed_step[1], m.task_completed_step[4]) << "seed " << seed;
      const RunMetrics free = run_mission(plain, config);
      if (free.task_completed_step[1] < free.task_completed_step[4]) ++held_back;
    }
  }
  EXPECT_GT(held_back, 0);  // the dependency did hold some find back
}

TEST(SoftDependencies, AFindCompletesOnlyAfterItsSoftDependencyBox2d) {
  const Scene plain = load_scene(std::string(COBUILD_SOURCE_DIR) + "/scenes/construction.toml");
  const Scene scene = soft_find_scene(plain);
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    RunConfig config = default_config(scene);
    config.backend = BackendKind::box2d;
    config.seed = seed;
    const RunMetrics m = run_mission(scene, config);
    EXPECT_TRUE(m.violations.empty()) << "seed " << seed << "\n" << violations_text(m);
    EXPECT_TRUE(m.completed) << "seed " << seed;
    ASSERT_GT(m.task_completed_step[4], 0) << "seed " << seed;
    EXPECT_GE(m.task_completed_step[1], m.task_completed_step[4]) << "seed " << seed;
    // Without the dependency B1 (nearer the start) is found first: the dependency held it back.
    const RunMetrics free = run_mission(plain, config);
    EXPECT_LT(free.task_completed_step[1], free.task_completed_step[4]) << "seed " << seed;
  }
}

}  // namespace
}  // namespace cobuild::sim
