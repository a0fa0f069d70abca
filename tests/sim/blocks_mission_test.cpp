// Missions on small synthetic worlds that use blocks and sites as scene data: a fourth block kind
// of a custom name, a slot turned a quarter for a long block, a turned site, two sites. Each
// completes on both backends with every block resting in its slot (at the slot's orientation).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "cobuild/sim/run.hpp"
#include "cobuild/sim/scene.hpp"

namespace cobuild::sim {
namespace {

// A 12 m x 8 m open arena, three Pioneers that may do anything, `parts` (kinds, sites, objects,
// tasks) in between.
std::string scene_text(const std::string& parts) {
  std::string text = R"(name = "blocks-mission"
[arena]
width = 12.0
height = 8.0

[[robot_kind]]
name = "pioneer"
max_wheel_speed = 0.6
max_wheel_force = 25.0

[run]
max_steps = 200
)";
  for (int id = 0; id < 3; ++id) {
    text += "[[robot]]\nid = " + std::to_string(id) +
            "\nkind = \"pioneer\"\ncapabilities = [\"blob_finder\", \"sonar\", \"prod_ac\", "
            "\"prod_b\"]\nstart = " +
            (id == 0   ? "[5.0, 1.5, 0.0]"
             : id == 1 ? "[5.0, 6.5, 0.0]"
                       : "[6.0, 1.5, 0.0]") +
            "\n\n";
  }
  return text + parts;
}

// A find and a one-robot push of object `object` (tasks 2 object, 2 object + 1).
std::string find_and_push(int object) {
  const std::string o = std::to_string(object);
  return "[[task]]\nid = " + std::to_string(2 * object) + "\nkind = \"find\"\nobject = " + o +
         "\ncapabilities = [\"blob_finder\", \"sonar\"]\n\n[[task]]\nid = " +
         std::to_string(2 * object + 1) + "\nkind = \"push\"\nobject = " + o + "\nhard = [" +
         std::to_string(2 * object) +
         "]\ncapabilities = [\"blob_finder\", \"sonar\", \"prod_ac\"]\n\n";
}

const std::string kLeftSite = R"([site]
area = { center = [2.0, 4.0], half_extent = [1.0, 1.0] }
[[site.slot]]
position = [1.8, 4.0]
)";

std::string object_at(int id, const std::string& kind, const std::string& center,
                      const std::string& extra = "") {
  return "[[object]]\nid = " + std::to_string(id) + "\nkind = \"" + kind +
         "\"\nregion = { center = " + center + ", half_extent = [0.2, 0.2] }\nslot = 0\n" + extra +
         "\n";
}

const std::string kFourthKind = scene_text(R"([block_kind.A]
half_extent = [0.3, 0.3]
mass = 5.0
[block_kind.B]
mass = 15.0
robots_needed = 2
[block_kind.C]
half_extent = [0.4, 0.8]
[block_kind.plank]
half_extent = [0.3, 0.3]
mass = 5.0
color = [200, 40, 90]
)" + kLeftSite + object_at(0, "plank", "[8.5, 4.0]") +
                                           find_and_push(0));

// A beam lying along y, to rest along x: `start_angle` is its orientation at its start.
std::string turned_slot(const std::string& start_angle) {
  return scene_text("[block_kind.beam]\nhalf_extent = [0.3, 0.6]\nmass = 5.0\n" +
                    std::string(kLeftSite) + "angle = 1.5707963267948966\n" +
                    object_at(0, "beam", "[8.5, 4.0]", "angle = " + start_angle) +
                    find_and_push(0));
}

const std::string kTurnedSite = scene_text(R"([block_kind.A]
half_extent = [0.3, 0.3]
mass = 5.0
[site]
area = { center = [2.5, 4.0], half_extent = [1.0, 1.0], angle = 0.7853981633974483 }
[[site.slot]]
position = [2.5, 4.0]
)" + object_at(0, "A", "[8.5, 4.0]") + find_and_push(0));

const std::string kTwoSites = scene_text(R"([block_kind.A]
half_extent = [0.3, 0.3]
mass = 5.0
[[site]]
area = { center = [1.5, 4.0], half_extent = [1.0, 1.0] }
[[site.slot]]
position = [1.3, 4.0]
[[site]]
area = { center = [10.5, 4.0], half_extent = [1.0, 1.0] }
[[site.slot]]
position = [10.7, 4.0]
)" + object_at(0, "A", "[4.5, 4.0]") + object_at(1, "A", "[7.5, 4.0]", "site = 1") +
                                         find_and_push(0) + find_and_push(1));

// The last snapshot of a run.
class LastSnapshot final : public RunObserver {
 public:
  void on_start(const Scene&, const RunConfig&, const physics::WorldSnapshot& initial) override {
    last = initial;
  }
  void on_step(const StepView& view) override { last = *view.world; }
  void on_end(const RunMetrics&) override {}
  physics::WorldSnapshot last;
};

void expect_completed_and_placed(const std::string& text, BackendKind backend) {
  const Scene scene = parse_scene(text, "blocks_mission.toml");
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    RunConfig config = default_config(scene);
    config.backend = backend;
    config.seed = seed;
    LastSnapshot observer;
    const RunMetrics metrics = run_mission(scene, config, &observer);
    const std::string run = std::string(backend_name(backend)) + " seed " + std::to_string(seed);
    EXPECT_TRUE(metrics.completed) << run;
    EXPECT_TRUE(metrics.violations.empty()) << run << ": " << metrics.violations.front().what;
    ASSERT_EQ(observer.last.blocks.size(), scene.world.objects.size()) << run;
    for (const physics::BlockSnapshot& block : observer.last.blocks) {
      const physics::ObjectSpec& object = scene.world.objects[static_cast<std::size_t>(block.id)];
      EXPECT_TRUE(block.placed) << run << " object " << block.id;
      EXPECT_TRUE(physics::pose_in_slot(
          physics::site_of(scene.world, object), physics::slot_of(scene.world, object),
          physics::kind_of(scene.world, object).half_extent, block.pose))
          << run << " object " << block.id << " at (" << block.pose.x << ", " << block.pose.y
          << ", " << block.pose.theta << ")";
    }
  }
}

TEST(BlocksMission, AFourthKindOfACustomNameIsBuiltOnBothBackends) {
  expect_completed_and_placed(kFourthKind, BackendKind::kinematic);
  expect_completed_and_placed(kFourthKind, BackendKind::box2d);
}

TEST(BlocksMission, KinematicPushersTurnALongBlockIntoASlotTurnedAQuarter) {
  expect_completed_and_placed(turned_slot("0.0"), BackendKind::kinematic);
}

// box2d's pushers do not turn blocks on purpose yet: the beam starts lying as its slot wants it.
TEST(BlocksMission, Box2dBuildsALongBlockIntoASlotTurnedAQuarter) {
  expect_completed_and_placed(turned_slot("1.5707963267948966"), BackendKind::box2d);
}

TEST(BlocksMission, ATurnedSiteIsBuiltOnBothBackends) {
  expect_completed_and_placed(kTurnedSite, BackendKind::kinematic);
  expect_completed_and_placed(kTurnedSite, BackendKind::box2d);
}

TEST(BlocksMission, TwoSitesAreBuiltOnBothBackends) {
  expect_completed_and_placed(kTwoSites, BackendKind::kinematic);
  expect_completed_and_placed(kTwoSites, BackendKind::box2d);
}

}  // namespace
}  // namespace cobuild::sim
