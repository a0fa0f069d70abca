#pragma once
// A small hand-built world for render tests and the render benchmark: no scene file, no backend.
#include <cmath>
#include <string>
#include <vector>

#include "cobuild/coord/agent.hpp"
#include "cobuild/physics/backend.hpp"
#include "cobuild/physics/world_model.hpp"
#include "cobuild/render/frame.hpp"
#include "cobuild/sim/scene.hpp"

namespace cobuild::render_test {

using coord::Capability;
using coord::CapabilitySet;

inline CapabilitySet caps_of(std::initializer_list<Capability> list) {
  CapabilitySet set;
  for (const Capability c : list)
    set.add(c);
  return set;
}

// 12 m x 8 m arena, one obstacle, a site with one slot per block, `robots` robots in a row.
inline physics::WorldModel small_world(int robots = 3, int blocks = 3) {
  physics::WorldModel world;
  world.width = 12.0;
  world.height = 8.0;
  world.obstacles.push_back({{6.0, 6.5}, {0.8, 0.3}});
  physics::RobotKind kind;
  kind.name = "pioneer";
  world.robot_kinds.push_back(kind);
  for (int i = 0; i < robots; ++i) {
    physics::RobotPlacement placement;
    placement.id = i;
    placement.kind = 0;
    placement.caps =
        i % 2 == 0 ? caps_of({Capability::blob_finder, Capability::sonar, Capability::prod_ac})
                   : caps_of({Capability::sonar, Capability::prod_b});
    placement.start = {1.0 + 1.0 * (i % 10), 1.0 + 1.2 * (i / 10), 0.0};
    world.robots.push_back(placement);
  }
  world.block_kinds = physics::paper_block_kinds();
  world.sites.resize(1);
  world.sites[0].area = {{10.0, 4.0}, {1.5, 2.5}};
  for (int b = 0; b < blocks; ++b) {
    physics::ObjectSpec object;
    object.id = b;
    object.kind = b % 3;  // paper_block_kinds(): A, B, C
    object.name = std::string(1, static_cast<char>('A' + b % 3)) + std::to_string(b / 3 + 1);
    object.region = {{3.0 + 0.9 * b, 6.0}, {0.5, 0.5}};
    object.slot = b;
    world.objects.push_back(object);
    world.sites[0].slots.push_back({{9.2 + 0.8 * (b % 3), 2.0 + 0.8 * (b / 3)}, b + 1});
  }
  return world;
}

inline physics::WorldSnapshot initial_snapshot(const physics::WorldModel& world) {
  physics::WorldSnapshot snapshot;
  for (const auto& robot : world.robots) {
    physics::RobotSnapshot r;
    r.id = robot.id;
    r.pose = robot.start;
    snapshot.robots.push_back(r);
  }
  for (const auto& object : world.objects) {
    physics::BlockSnapshot b;
    b.id = object.id;
    b.pose = {object.region.center.x, object.region.center.y, 0.0};
    snapshot.blocks.push_back(b);
  }
  return snapshot;
}

// One find and one push task per block.
inline coord::Mission small_mission(const physics::WorldModel& world) {
  coord::Mission mission;
  for (const auto& object : world.objects) {
    coord::Task find;
    find.id = static_cast<coord::TaskId>(mission.tasks.size());
    find.name = "find_" + object.name;
    find.kind = coord::TaskKind::find;
    find.object = object.id;
    mission.tasks.push_back(find);
    coord::Task push;
    push.id = static_cast<coord::TaskId>(mission.tasks.size());
    push.name = "push_" + object.name;
    push.kind = coord::TaskKind::push;
    push.object = object.id;
    push.hard_deps = {find.id};
    mission.tasks.push_back(push);
  }
  return mission;
}

inline sim::Scene small_scene(int robots = 3, int blocks = 3) {
  sim::Scene scene;
  scene.path = "synthetic";
  scene.name = "synthetic";
  scene.world = small_world(robots, blocks);
  scene.mission = small_mission(scene.world);
  for (const auto& robot : scene.world.robots)
    scene.team.push_back({robot.id, robot.caps});
  return scene;
}

// A busy frame: sonar rings, blob detections, a coalition, delivered and lost messages.
inline render::FrameInput busy_frame(const physics::WorldModel& world,
                                     const coord::Mission& mission) {
  render::FrameInput input;
  input.world = &world;
  input.snapshot = initial_snapshot(world);
  const int n = static_cast<int>(world.robots.size());
  for (int i = 0; i < n; ++i) {
    auto& robot = input.snapshot.robots[static_cast<std::size_t>(i)];
    robot.pose.theta = 0.3 * i;
    const auto& sonar = world.robot_kinds[0].sonar;
    for (int s = 0; s < sonar.transducers; ++s) {
      physics::SonarReading reading;
      reading.angle = 2.0 * 3.14159265358979 * s / sonar.transducers;
      reading.range = 0.6 + 0.25 * ((s * 7 + i) % 11);
      reading.hit = reading.range < sonar.max_range - 0.5;
      robot.sonar.push_back(reading);
    }
    physics::BlobDetection blob;
    blob.channel = i % 4 == 3 ? physics::kRobotBlobChannel : i % 4;
    blob.range = 2.0;
    blob.bearing = 0.2;
    robot.blobs.push_back(blob);

    render::RobotView view;
    view.id = i;
    view.caps = world.robots[static_cast<std::size_t>(i)].caps;
    view.role = static_cast<coord::Role>(i % 4);
    view.role_task = i % 4 == 0 ? coord::kNone : i % static_cast<int>(mission.tasks.size());
    view.executing = view.role == coord::Role::leader || view.role == coord::Role::member
                         ? view.role_task
                         : coord::kNone;
    input.robots.push_back(view);
  }
  if (n >= 4) {
    input.robots[2].coalition = {2, 3};
    input.robots[3].leader = 2;
  }
  if (n >= 2) input.robots[static_cast<std::size_t>(n - 1)].alive = false;
  if (n >= 2) input.snapshot.robots[static_cast<std::size_t>(n - 1)].alive = false;
  if (!input.snapshot.blocks.empty()) input.snapshot.blocks[0].placed = true;
  for (const auto& task : mission.tasks) {
    render::TaskView view;
    view.id = task.id;
    view.name = task.name;
    view.truth = static_cast<coord::TaskStatus>(task.id % coord::kTaskStatusCount);
    view.believers = {n / 2, n / 4, n / 4, 0};
    input.tasks.push_back(view);
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; j += 3) {
      if (i == j) continue;
      input.messages.push_back({i, j, coord::MessageType::execution, (i + j) % 3 != 0});
    }
  }
  input.hud = {"synthetic / test", 37, 200, 37.0, 0.3, 1, 1, 1234, 900, 334, 2, 6};
  return input;
}

}  // namespace cobuild::render_test
