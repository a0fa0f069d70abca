// scenes/construction.toml is exactly the paper's Table 1 (tasks) and Table 2 (robots), and the
// shipped scenes load cleanly with the documented layout and defaults.
#include <gmock/gmock.h>
#include <algorithm>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cobuild/sim/scene.hpp"

namespace cobuild::sim {
namespace {

using coord::Capability;
using coord::CapabilitySet;
using coord::TaskKind;
using ::testing::ElementsAre;
using ::testing::ElementsAreArray;
using ::testing::IsEmpty;

std::string scene_path(const std::string& name) {
  return std::string(COBUILD_SOURCE_DIR) + "/scenes/" + name;
}

// The paper's capability numbers 0-3.
CapabilitySet caps(std::initializer_list<int> numbers) {
  CapabilitySet set;
  for (const int n : numbers)
    set.add(static_cast<Capability>(n));
  return set;
}

struct TableOneRow {
  int id;
  const char* description;
  TaskKind kind;
  std::vector<int> hard;
  std::vector<int> soft;
  CapabilitySet caps;
  int robots;
  int object;
};

TEST(SceneConstruction, TasksAreExactlyThePapersTableOne) {
  const Scene scene = load_scene(scene_path("construction.toml"));
  const std::vector<TableOneRow> table_one = {
      {0, "Find-object-A", TaskKind::find, {}, {}, caps({0, 1}), 1, 0},
      {1, "Find-object-B", TaskKind::find, {}, {}, caps({0, 1}), 1, 1},
      {2, "Find-object-B", TaskKind::find, {}, {}, caps({0, 1}), 1, 2},
      {3, "Find-object-B", TaskKind::find, {}, {}, caps({0, 1}), 1, 3},
      {4, "Find-object-C", TaskKind::find, {}, {}, caps({0, 1}), 1, 4},
      {5, "Push-object-A-to-destination", TaskKind::push, {0}, {}, caps({0, 1, 2}), 1, 0},
      {6, "Push-object-B-to-destination", TaskKind::push, {1}, {5}, caps({0, 1, 3}), 2, 1},
      {7, "Push-object-B-to-destination", TaskKind::push, {2}, {5}, caps({0, 1, 3}), 2, 2},
      {8, "Push-object-B-to-destination", TaskKind::push, {3}, {5}, caps({0, 1, 3}), 2, 3},
      {9, "Push-object-C-to-destination", TaskKind::push, {4}, {6, 7, 8}, caps({0, 1, 2}), 3, 4},
  };
  ASSERT_EQ(scene.mission.tasks.size(), table_one.size());
  for (const auto& row : table_one) {
    SCOPED_TRACE("task " + std::to_string(row.id));
    const auto& task = scene.mission.tasks[static_cast<std::size_t>(row.id)];
    EXPECT_EQ(task.id, row.id);
    EXPECT_EQ(task.name, row.description);
    EXPECT_EQ(task.kind, row.kind);
    EXPECT_THAT(task.hard_deps, ElementsAreArray(row.hard));
    EXPECT_THAT(task.soft_deps, ElementsAreArray(row.soft));
    EXPECT_EQ(task.required_caps, row.caps) << scene.mission.capability_list(task.required_caps);
    EXPECT_EQ(task.required_robots, row.robots);
    EXPECT_EQ(task.object, row.object);
  }
}

TEST(SceneConstruction, DeclaresThePapersFourCapabilitiesInTableOneOrder) {
  const Scene scene = load_scene(scene_path("construction.toml"));
  EXPECT_THAT(scene.mission.capability_names,
              ElementsAre("blob_finder", "sonar", "prod_ac", "prod_b"));
}

TEST(SceneConstruction, RobotsAreExactlyThePapersTableTwo) {
  const Scene scene = load_scene(scene_path("construction.toml"));
  // Table 2: robots 0 and 8 have 0,1; robots 1-4 have 0,1,2; robots 5-7 have 0,1,3.
  const std::vector<CapabilitySet> table_two = {caps({0, 1}),    caps({0, 1, 2}), caps({0, 1, 2}),
                                                caps({0, 1, 2}), caps({0, 1, 2}), caps({0, 1, 3}),
                                                caps({0, 1, 3}), caps({0, 1, 3}), caps({0, 1})};
  ASSERT_EQ(scene.team.size(), table_two.size());
  ASSERT_EQ(scene.world.robots.size(), table_two.size());
  for (std::size_t i = 0; i < table_two.size(); ++i) {
    SCOPED_TRACE("robot " + std::to_string(i));
    EXPECT_EQ(scene.team[i].id, static_cast<int>(i));
    EXPECT_EQ(scene.team[i].caps, table_two[i])
        << scene.mission.capability_list(scene.team[i].caps);
    EXPECT_EQ(scene.world.robots[i].id, static_cast<int>(i));
    EXPECT_EQ(scene.world.robots[i].caps, table_two[i]);
    // A column facing +x.
    EXPECT_EQ(scene.world.robots[i].start.theta, 0.0);
  }
}

TEST(SceneConstruction, RunSetupIsThePapersExperiment) {
  const Scene scene = load_scene(scene_path("construction.toml"));
  EXPECT_EQ(scene.name, "construction");
  EXPECT_EQ(scene.path, scene_path("construction.toml"));
  EXPECT_EQ(scene.limits.max_steps, 200);
  EXPECT_EQ(scene.faults.fail_step, 25);
  EXPECT_EQ(scene.faults.failures, 0);
  EXPECT_EQ(scene.radio.loss, 0.0);
  EXPECT_EQ(scene.world.params.step_duration, 1.0);
  EXPECT_NEAR(scene.world.params.physics_dt, 1.0 / 60.0, 1e-15);
  EXPECT_EQ(scene.agent.variant, coord::ProtocolVariant::robust);
}

TEST(SceneConstruction, WorldLayoutMatchesTheSiteOrder) {
  const Scene scene = load_scene(scene_path("construction.toml"));
  const auto& world = scene.world;
  EXPECT_EQ(world.width, 13.0);
  EXPECT_EQ(world.height, 10.0);
  double start_column = 0.0;
  for (const auto& robot : world.robots)
    start_column = std::max(start_column, robot.start.x);
  ASSERT_EQ(world.objects.size(), 5u);
  const std::vector<std::string> names = {"A", "B1", "B2", "B3", "C"};
  // [block_kind.A], .B, .C in file order: indices 0, 1, 2.
  const std::vector<int> kinds = {0, 1, 1, 1, 2};
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(world.objects[i].id, static_cast<int>(i));
    EXPECT_EQ(world.objects[i].name, names[i]);
    EXPECT_EQ(world.objects[i].kind, kinds[i]);
    EXPECT_GT(world.objects[i].region.center.x, start_column)
        << "object regions lie beyond the robots' start column, away from the site";
  }
  // Slots deepen from the mouth: A behind the B row, the B row behind C.
  const auto slot_x = [&](int object) {
    return world.sites[0].slots[static_cast<std::size_t>(world.objects[object].slot)].position.x;
  };
  EXPECT_LT(slot_x(0), slot_x(1));
  EXPECT_EQ(slot_x(1), slot_x(2));
  EXPECT_EQ(slot_x(2), slot_x(3));
  EXPECT_LT(slot_x(3), slot_x(4));
  // k - 1 robots at full wheel force cannot overcome a block's ground friction, k can.
  const auto& pioneer = world.robot_kinds.at(0);
  const double robot_force = 2 * pioneer.max_wheel_force;  // N, two wheels
  for (const auto& spec : world.block_kinds) {
    const double friction_force = spec.friction * spec.mass * 9.81;  // N
    EXPECT_LT((spec.robots_needed - 1) * robot_force, friction_force);
    EXPECT_GT(spec.robots_needed * robot_force, friction_force);
  }
  // A crashed Pioneer: one live robot rolls it along its heading (back-driving the gearboxes)
  // but cannot drag it sideways against its tyres' grip.
  EXPECT_EQ(pioneer.backdrive_force, 8.0);
  EXPECT_GT(robot_force, 2 * pioneer.backdrive_force);
  EXPECT_LT(robot_force, pioneer.lateral_grip);
  EXPECT_EQ(pioneer.sonar.transducers, 16);
  EXPECT_EQ(pioneer.camera.image_width, 320);
  EXPECT_NEAR(pioneer.camera.field_of_view, M_PI / 3, 1e-12);
}

TEST(SceneSmall, LoadsWithStructDefaultsForOmittedFields) {
  const Scene scene = load_scene(scene_path("small.toml"));
  EXPECT_EQ(scene.name, "small");
  ASSERT_EQ(scene.team.size(), 3u);
  ASSERT_EQ(scene.mission.tasks.size(), 2u);
  EXPECT_EQ(scene.mission.tasks[0].kind, TaskKind::find);
  EXPECT_EQ(scene.mission.tasks[0].required_robots, 1);  // `robots` omitted: Task's default
  EXPECT_EQ(scene.mission.tasks[1].kind, TaskKind::push);
  EXPECT_EQ(scene.mission.tasks[1].required_robots, 2);
  EXPECT_THAT(scene.mission.tasks[1].hard_deps, ElementsAre(0));
  EXPECT_THAT(scene.mission.tasks[1].soft_deps, IsEmpty());
  // No capabilities = [...]: the paper's four are implied.
  EXPECT_THAT(scene.mission.capability_names,
              ElementsAre("blob_finder", "sonar", "prod_ac", "prod_b"));
  // Omitted sections and keys keep the C++ structs' defaults.
  const physics::RobotKind default_kind;
  const auto& kind = scene.world.robot_kinds.at(0);
  EXPECT_EQ(kind.lateral_grip, default_kind.lateral_grip);
  EXPECT_EQ(kind.sonar.transducers, default_kind.sonar.transducers);
  EXPECT_EQ(kind.sonar.max_range, default_kind.sonar.max_range);
  EXPECT_EQ(kind.camera.field_of_view, default_kind.camera.field_of_view);
  // The one kind declared (B) is kind 0, on blob channel 0, in the paper's gray.
  ASSERT_EQ(scene.world.block_kinds.size(), 1u);
  EXPECT_EQ(scene.world.block_kinds[0].name, "B");
  EXPECT_EQ(scene.world.block_kinds[0].channel, 0);
  EXPECT_EQ(scene.world.block_kinds[0].color, (physics::Rgb{128, 128, 128}));
  EXPECT_EQ(scene.world.params.step_duration, physics::WorldParams{}.step_duration);
  EXPECT_EQ(scene.radio.loss, RadioParams{}.loss);
  EXPECT_EQ(scene.faults.fail_step, FaultParams{}.fail_step);
  EXPECT_EQ(scene.agent.auction_duration, coord::AgentParams{}.auction_duration);
  EXPECT_EQ(scene.agent.variant, coord::AgentParams{}.variant);
  EXPECT_EQ(scene.limits.max_steps, 100);
}

}  // namespace
}  // namespace cobuild::sim
