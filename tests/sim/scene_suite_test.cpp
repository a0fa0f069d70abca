// The public scene suite (scenes/suite/): every scene loads, its mission is one the coordination
// can do (the kinematic backend, which has no bodies in the way, completes it without loss), and
// the suite keeps the kinds of scene it promises. bench/suite.sh measures both backends on it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "cobuild/sim/run.hpp"
#include "cobuild/sim/scene.hpp"

namespace cobuild::sim {
namespace {

std::vector<std::string> suite_scenes() {
  std::vector<std::string> paths;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(COBUILD_SOURCE_DIR) + "/scenes/suite")) {
    if (entry.path().extension() == ".toml") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

// Construction levels: the distinct slot orders the pushes fill.
int construction_levels(const Scene& scene) {
  std::set<int> orders;
  for (const coord::Task& task : scene.mission.tasks) {
    if (task.kind != coord::TaskKind::push) continue;
    const physics::ObjectSpec& object = scene.world.objects[task.object];
    orders.insert(physics::slot_of(scene.world, object).order);
  }
  return static_cast<int>(orders.size());
}

int most_robots_needed(const Scene& scene) {
  int most = 0;
  for (const coord::Task& task : scene.mission.tasks)
    most = std::max(most, task.required_robots);
  return most;
}

bool has_push(const Scene& scene) {
  return std::any_of(scene.mission.tasks.begin(), scene.mission.tasks.end(),
                     [](const coord::Task& t) { return t.kind == coord::TaskKind::push; });
}

// An obstacle that touches no site's area: a wall or pillar in the robots' way.
bool has_interior_obstacle(const Scene& scene) {
  const auto away_from = [](const physics::Rect& r, const physics::Rect& area) {
    return std::abs(r.center.x - area.center.x) > r.half_extent.x + area.half_extent.x + 0.5 ||
           std::abs(r.center.y - area.center.y) > r.half_extent.y + area.half_extent.y + 0.5;
  };
  return std::any_of(
      scene.world.obstacles.begin(), scene.world.obstacles.end(), [&](const physics::Rect& r) {
        return std::all_of(scene.world.sites.begin(), scene.world.sites.end(),
                           [&](const physics::SiteSpec& site) { return away_from(r, site.area); });
      });
}

TEST(SceneSuite, EveryMissionCompletesOnTheKinematicBackendWithoutLossOrCrash) {
  const std::vector<std::string> paths = suite_scenes();
  ASSERT_GE(paths.size(), 10u);
  for (const std::string& path : paths) {
    const Scene scene = load_scene(path);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      RunConfig config = default_config(scene);
      config.loss = 0.0;
      config.failures = 0;
      config.seed = seed;
      const RunMetrics metrics = run_mission(scene, config);
      EXPECT_TRUE(metrics.completed) << path << " seed " << seed;
      EXPECT_TRUE(metrics.violations.empty())
          << path << " seed " << seed << ": " << metrics.violations.front().what;
    }
  }
}

TEST(SceneSuite, CoversTheKindsOfSceneItPromises) {
  int walls = 0, four_robot_blocks = 0, four_levels = 0, large_teams = 0, explore_only = 0;
  int several_sites = 0, turned_sites = 0;
  for (const std::string& path : suite_scenes()) {
    const Scene scene = load_scene(path);
    walls += has_interior_obstacle(scene);
    four_robot_blocks += most_robots_needed(scene) >= 4;
    four_levels += construction_levels(scene) >= 4;
    large_teams += scene.team.size() >= 40;
    explore_only += !has_push(scene);
    several_sites += scene.world.sites.size() >= 2;
    turned_sites += std::any_of(scene.world.sites.begin(), scene.world.sites.end(),
                                [](const physics::SiteSpec& site) { return site.angle != 0.0; });
  }
  EXPECT_GE(walls, 2);  // interior walls with doors, pillars
  EXPECT_GE(four_robot_blocks, 1);
  EXPECT_GE(four_levels, 1);
  EXPECT_GE(large_teams, 1);
  EXPECT_GE(explore_only, 1);
  EXPECT_GE(several_sites, 1);
  EXPECT_GE(turned_sites, 1);
}

}  // namespace
}  // namespace cobuild::sim
