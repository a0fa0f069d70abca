#pragma once
// The paper's experiment built in code for tests (independent of the scene loader): Table 1's
// mission, Table 2's team and a compact 12 m x 12 m world: five 2 m x 2 m search areas 3-5 m
// from a site at the left, so that the mission's serial pushes fit the paper's 200 steps.
#include "cobuild/sim/scene.hpp"

namespace cobuild::sim::testing {

inline coord::CapabilitySet caps(std::initializer_list<int> list) {
  coord::CapabilitySet set;
  for (int c : list)
    set.add(static_cast<coord::Capability>(c));
  return set;
}

inline coord::Mission paper_mission() {
  using coord::TaskKind;
  coord::Mission mission;
  auto add = [&](const char* name, TaskKind kind, int object, std::vector<int> hard,
                 std::vector<int> soft, coord::CapabilitySet required, int robots) {
    coord::Task task;
    task.id = static_cast<int>(mission.tasks.size());
    task.name = name;
    task.kind = kind;
    task.object = object;
    task.hard_deps = std::move(hard);
    task.soft_deps = std::move(soft);
    task.required_caps = required;
    task.required_robots = robots;
    mission.tasks.push_back(task);
  };
  add("Find-object-A", TaskKind::find, 0, {}, {}, caps({0, 1}), 1);
  add("Find-object-B1", TaskKind::find, 1, {}, {}, caps({0, 1}), 1);
  add("Find-object-B2", TaskKind::find, 2, {}, {}, caps({0, 1}), 1);
  add("Find-object-B3", TaskKind::find, 3, {}, {}, caps({0, 1}), 1);
  add("Find-object-C", TaskKind::find, 4, {}, {}, caps({0, 1}), 1);
  add("Push-object-A", TaskKind::push, 0, {0}, {}, caps({0, 1, 2}), 1);
  add("Push-object-B1", TaskKind::push, 1, {1}, {5}, caps({0, 1, 3}), 2);
  add("Push-object-B2", TaskKind::push, 2, {2}, {5}, caps({0, 1, 3}), 2);
  add("Push-object-B3", TaskKind::push, 3, {3}, {5}, caps({0, 1, 3}), 2);
  add("Push-object-C", TaskKind::push, 4, {4}, {6, 7, 8}, caps({0, 1, 2}), 3);
  return mission;
}

inline Scene paper_scene() {
  constexpr int kBlockA = 0, kBlockB = 1, kBlockC = 2;  // physics::paper_block_kinds()
  Scene scene;
  scene.path = "paper_scene (built in code)";
  scene.name = "paper-test";
  physics::WorldModel& world = scene.world;
  world.robot_kinds.push_back({});
  world.robot_kinds[0].name = "pioneer";
  const coord::CapabilitySet robot_caps[9] = {caps({0, 1}),    caps({0, 1, 2}), caps({0, 1, 2}),
                                              caps({0, 1, 2}), caps({0, 1, 2}), caps({0, 1, 3}),
                                              caps({0, 1, 3}), caps({0, 1, 3}), caps({0, 1})};
  for (int i = 0; i < 9; ++i) {
    physics::RobotPlacement robot;
    robot.id = i;
    robot.kind = 0;
    robot.caps = robot_caps[i];
    robot.start = {9.0, 2.0 + 1.0 * i, 0.0};
    world.robots.push_back(robot);
    scene.team.push_back({i, robot_caps[i]});
  }
  world.block_kinds = physics::paper_block_kinds();
  world.block_kinds[0].half_extent = {0.3, 0.3};
  world.block_kinds[0].mass = 10.0;
  world.block_kinds[0].friction = 0.5;
  world.block_kinds[0].robots_needed = 1;
  world.block_kinds[1].half_extent = {0.4, 0.4};
  world.block_kinds[1].mass = 40.0;
  world.block_kinds[1].friction = 0.5;
  world.block_kinds[1].robots_needed = 2;
  world.block_kinds[2].half_extent = {0.5, 0.5};
  world.block_kinds[2].mass = 90.0;
  world.block_kinds[2].friction = 0.5;
  world.block_kinds[2].robots_needed = 3;
  const struct {
    const char* name;
    int kind;
    double x, y;
  } objects[5] = {{"A", kBlockA, 5.0, 9.0},
                  {"B1", kBlockB, 5.5, 7.0},
                  {"B2", kBlockB, 5.5, 5.0},
                  {"B3", kBlockB, 5.0, 3.0},
                  {"C", kBlockC, 7.0, 6.0}};
  for (int i = 0; i < 5; ++i) {
    physics::ObjectSpec object;
    object.id = i;
    object.name = objects[i].name;
    object.kind = objects[i].kind;
    object.region = {{objects[i].x, objects[i].y}, {1.0, 1.0}};
    object.slot = i;
    world.objects.push_back(object);
  }
  world.width = 12.0;
  world.height = 12.0;
  world.sites.resize(1);
  world.sites[0].area = {{1.5, 6.0}, {1.2, 2.5}};
  world.sites[0].slots = {
      {{0.8, 6.0}, 0}, {{1.6, 4.8}, 1}, {{1.6, 6.0}, 2}, {{1.6, 7.2}, 3}, {{2.4, 6.0}, 4}};
  world.params.robot_speed = 1.0;  // m/s
  world.params.push_speed = 0.5;   // m/s
  scene.mission = paper_mission();
  return scene;
}

}  // namespace cobuild::sim::testing
