// [box2d.behaviour]: the box2d controllers' tuning, settable per controller from the scene, with
// defaults when absent, and one clear error for a bad key or value.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scene_test_util.hpp"

namespace cobuild::sim {
namespace {

using namespace scene_test;

TEST(SceneBehaviour, AbsentTablesKeepTheControllersDefaults) {
  const Scene scene = parse_scene(kValidScene, "good.toml");
  const physics::BehaviourParams defaults;
  EXPECT_EQ(scene.world.behaviour.navigation.jam_time, defaults.navigation.jam_time);
  EXPECT_EQ(scene.world.behaviour.drive.travel_speed, defaults.drive.travel_speed);
  EXPECT_EQ(scene.world.behaviour.keep_clear.range, defaults.keep_clear.range);
}

TEST(SceneBehaviour, EachControllersTableSetsItsFields) {
  const std::string text = std::string(kValidScene) +
                           "\n[box2d.behaviour.navigation]\njam_time = 5.0\nwaypoint_reach = 0.2\n"
                           "[box2d.behaviour.drive]\ntravel_speed = 0.7\n"
                           "[box2d.behaviour.keep_clear]\nsite_keep_out = 2.0\n"
                           "[box2d.behaviour.perception]\nblock_memory = 12.5\n";
  const Scene scene = parse_scene(text, "tuned.toml");
  EXPECT_EQ(scene.world.behaviour.navigation.jam_time, 5.0);
  EXPECT_EQ(scene.world.behaviour.navigation.waypoint_reach, 0.2);
  EXPECT_EQ(scene.world.behaviour.navigation.avoid_range, 0.55)
      << "an omitted field keeps its default";
  EXPECT_EQ(scene.world.behaviour.drive.travel_speed, 0.7);
  EXPECT_EQ(scene.world.behaviour.keep_clear.site_keep_out, 2.0);
  EXPECT_EQ(scene.world.behaviour.perception.block_memory, 12.5);
}

TEST(SceneBehaviour, UnknownControllerOrKeyNamesItsTable) {
  const std::string controller = std::string(kValidScene) + "\n[box2d.behaviour.navigaton]\n";
  expect_scene_error(controller, line_containing(controller, "[box2d.behaviour.navigaton]"),
                     "box2d.behaviour.navigaton", {"unknown key 'navigaton'"});
  const std::string key = std::string(kValidScene) + "\n[box2d.behaviour.navigation]\njam = 2.0\n";
  expect_scene_error(key, line_containing(key, "jam = 2.0"), "box2d.behaviour.navigation.jam",
                     {"unknown key 'jam'", "jam_time"});
}

TEST(SceneBehaviour, OutOfRangeOrMistypedValueIsAnError) {
  const std::string speed =
      std::string(kValidScene) + "\n[box2d.behaviour.drive]\ntravel_speed = 1.5\n";
  expect_scene_error(speed, line_containing(speed, "travel_speed"),
                     "box2d.behaviour.drive.travel_speed", {"1.5"});
  const std::string type =
      std::string(kValidScene) + "\n[box2d.behaviour.keep_clear]\nrange = \"far\"\n";
  expect_scene_error(type, line_containing(type, "range = \"far\""),
                     "box2d.behaviour.keep_clear.range", {"expected a number"});
  const std::string not_table = std::string(kValidScene) + "\n[box2d]\nbehaviour = 3\n";
  expect_scene_error(not_table, line_containing(not_table, "behaviour = 3"), "box2d.behaviour",
                     {"expected a table"});
}

}  // namespace
}  // namespace cobuild::sim
