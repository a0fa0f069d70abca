// Teams of a thousand (issue 21): a scene of 1000 robots with more objects, slots and tasks than
// the loader's old limits (64 robots, 256 tasks) loads whole.
#include <gtest/gtest.h>

#include <string>

#include "cobuild/sim/scene.hpp"

namespace cobuild::sim {
namespace {

// 1000 robots on a grid in the middle of a 200 m x 120 m arena, 300 A blocks to their right and
// three sites of 100 slots each to their left; a find and a push per block (600 tasks).
std::string thousand_robot_scene() {
  std::string text = R"(name = "thousand"

[arena]
width = 200.0
height = 120.0

[[robot_kind]]
name = "pioneer"

[block_kind.A]
half_extent = [0.3, 0.3]
robots_needed = 1
)";
  for (int s = 0; s < 3; ++s) {
    text += "\n[[site]]\narea = { center = [15.0, " + std::to_string(20 + 40 * s) +
            ".0], half_extent = [10.0, 10.0] }\n";
    for (int k = 0; k < 100; ++k) {
      text += "[[site.slot]]\nposition = [" + std::to_string(7 + 1.8 * (k % 10)) + ", " +
              std::to_string(12 + 40 * s + 1.8 * (k / 10)) + "]\n";
    }
  }
  for (int id = 0; id < 1000; ++id) {
    text += "\n[[robot]]\nid = " + std::to_string(id) +
            "\nkind = \"pioneer\"\ncapabilities = [\"blob_finder\", \"sonar\", \"prod_ac\"]\n" +
            "start = [" + std::to_string(60 + id % 40) + ".0, " + std::to_string(35 + id / 40) +
            ".0, 0.0]\n";
  }
  for (int id = 0; id < 300; ++id) {
    text += "\n[[object]]\nid = " + std::to_string(id) +
            "\nkind = \"A\"\nsite = " + std::to_string(id / 100) +
            "\nslot = " + std::to_string(id % 100) + "\nregion = { center = [" +
            std::to_string(120 + 2 * (id % 30)) + ".0, " + std::to_string(20 + 2 * (id / 30)) +
            ".0], half_extent = [0.0, 0.0] }\n";
  }
  for (int id = 0; id < 300; ++id) {
    text += "\n[[task]]\nid = " + std::to_string(2 * id) +
            "\nkind = \"find\"\nobject = " + std::to_string(id) +
            "\ncapabilities = [\"blob_finder\", \"sonar\"]\n";
    text += "\n[[task]]\nid = " + std::to_string(2 * id + 1) +
            "\nkind = \"push\"\nobject = " + std::to_string(id) + "\nhard = [" +
            std::to_string(2 * id) +
            "]\ncapabilities = [\"blob_finder\", \"sonar\", \"prod_ac\"]\n";
  }
  return text;
}

TEST(SceneScale, ThousandRobotSceneLoads) {
  const Scene scene = parse_scene(thousand_robot_scene(), "thousand.toml");
  ASSERT_EQ(scene.team.size(), 1000u);
  EXPECT_EQ(scene.team[999].id, 999);
  EXPECT_EQ(scene.world.robots.size(), 1000u);
  EXPECT_EQ(scene.world.objects.size(), 300u);
  EXPECT_EQ(scene.world.sites.size(), 3u);
  EXPECT_EQ(scene.mission.tasks.size(), 600u);
  EXPECT_EQ(scene.world.robots[999].start.x, 60.0 + 999 % 40);
}

}  // namespace
}  // namespace cobuild::sim
