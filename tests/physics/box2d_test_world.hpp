#pragma once
// Small hand-built worlds for the box2d backend tests: an open arena, Pioneer-like robots and the
// construction scene's block kinds (friction force about (k - 1/2) x one robot's drive force).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cobuild/coord/body.hpp"
#include "cobuild/coord/mission.hpp"
#include "cobuild/physics/backend.hpp"
#include "cobuild/physics/world_model.hpp"

namespace cobuild::physics {
// The construction scene's kinds, as indices into WorldModel::block_kinds (paper_block_kinds()).
inline constexpr int kBlockA = 0;
inline constexpr int kBlockB = 1;
inline constexpr int kBlockC = 2;
}  // namespace cobuild::physics

namespace cobuild::physics::testing {

inline RobotKind pioneer() {
  RobotKind kind;
  kind.name = "pioneer";
  kind.radius = 0.25;
  kind.mass = 9.0;
  kind.wheel_base = 0.33;
  kind.max_wheel_speed = 0.6;
  kind.max_wheel_force = 25.0;
  kind.lateral_grip = 60.0;
  return kind;
}

inline WorldModel open_world(double width = 16.0, double height = 12.0) {
  WorldModel world;
  world.width = width;
  world.height = height;
  world.robot_kinds.push_back(pioneer());
  world.block_kinds = physics::paper_block_kinds();
  world.block_kinds[0].half_extent = {0.3, 0.3};
  world.block_kinds[0].mass = 5.0;
  world.block_kinds[0].friction = 0.5;
  world.block_kinds[0].robots_needed = 1;
  world.block_kinds[1].half_extent = {0.4, 0.4};
  world.block_kinds[1].mass = 15.0;
  world.block_kinds[1].friction = 0.5;
  world.block_kinds[1].robots_needed = 2;
  world.block_kinds[2].half_extent = {0.4, 0.8};
  world.block_kinds[2].mass = 25.0;
  world.block_kinds[2].friction = 0.5;
  world.block_kinds[2].robots_needed = 3;
  // The site holds the tests' slots on the left; idle robots keep out of it (x < 4 m).
  world.sites.resize(1);
  world.sites[0].area = Rect{{2.0, height / 2}, {1.0, 2.0}};
  world.sites[0].tolerance = 0.25;
  return world;
}

inline void add_robot(WorldModel& world, Pose2 start) {
  RobotPlacement robot;
  robot.id = static_cast<RobotId>(world.robots.size());
  robot.kind = 0;
  robot.caps.add(coord::Capability::blob_finder);
  robot.caps.add(coord::Capability::sonar);
  robot.caps.add(coord::Capability::prod_ac);
  robot.caps.add(coord::Capability::prod_b);
  robot.start = start;
  world.robots.push_back(robot);
}

// A block pinned at `at` (region of zero size) with its own slot at `slot`.
inline void add_block(WorldModel& world, int kind, Vec2 at, Vec2 slot) {
  ObjectSpec object;
  object.id = static_cast<ObjectId>(world.objects.size());
  object.name = world.block_kinds[static_cast<std::size_t>(kind)].name + std::to_string(object.id);
  object.kind = kind;
  object.region = Rect{at, {0.0, 0.0}};
  object.slot = static_cast<int>(world.sites[0].slots.size());
  world.sites[0].slots.push_back(SlotSpec{slot, object.slot});
  world.objects.push_back(object);
}

// One find and one push task per object: find i = task 2i, push i = task 2i + 1.
inline coord::Mission find_and_push_mission(const WorldModel& world) {
  coord::Mission mission;
  for (const ObjectSpec& object : world.objects) {
    coord::Task find;
    find.id = static_cast<coord::TaskId>(mission.tasks.size());
    find.kind = coord::TaskKind::find;
    find.object = object.id;
    mission.tasks.push_back(find);
    coord::Task push;
    push.id = find.id + 1;
    push.kind = coord::TaskKind::push;
    push.object = object.id;
    push.hard_deps = {find.id};
    push.required_robots = world.block_kinds[object.kind].robots_needed;
    mission.tasks.push_back(push);
  }
  return mission;
}

inline coord::Command push_command(coord::TaskId task, int size, int rank, coord::ObjectId object,
                                   Vec2 believed) {
  coord::Command command;
  command.task = task;
  command.role = rank == 0 ? coord::ExecutionRole::leader : coord::ExecutionRole::member;
  command.push_enabled = true;
  command.coalition_size = size;
  command.coalition_rank = rank;
  command.known_objects.push_back(coord::ObjectSighting{object, believed});
  return command;
}

// What agents on a lossless radio would tell each body, from the bodies' own reports and one
// step late as by radio: which soft dependencies completed, the leader's formation (the rank-0
// robot of a task leads), re-grip requests to the leader, each partner's pose and status, and
// which block every coalition's leader says it moves, and who crashed (tell_crashed).
// What agents would tell each body of the crashed robots (`alive` by id): heard lately from every
// live robot, long silent from each crashed one where it lay (the test's radio tells at once what
// a real one tells after the member timeout).
inline void tell_crashed(std::vector<coord::Command>& commands, const std::vector<Pose2>& poses,
                         const std::vector<bool>& alive) {
  for (coord::Command& c : commands) {
    c.heard_ago.assign(alive.size(), 0);
    c.silent.clear();
    for (std::size_t j = 0; j < alive.size(); ++j) {
      if (alive[j]) continue;
      c.heard_ago[j] = 1000;
      c.silent.push_back(coord::SilentRobot{static_cast<RobotId>(j), 1000, poses[j]});
    }
  }
}
inline void tell_crashed(WorldBackend& backend, std::vector<coord::Command>& commands) {
  std::vector<Pose2> poses;
  std::vector<bool> alive;
  for (const RobotSnapshot& r : backend.snapshot().robots) {
    poses.push_back(r.pose);
    alive.push_back(r.alive);
  }
  tell_crashed(commands, poses, alive);
}

// Call before each act of a test that drives commands by hand.
inline void relay(WorldBackend& backend, const coord::Mission& mission,
                  std::vector<coord::Command>& commands, int step = 0) {
  std::vector<coord::BodyReport> reports;
  for (std::size_t i = 0; i < commands.size(); ++i)
    reports.push_back(backend.sense(static_cast<RobotId>(i), step));
  const std::vector<bool> done = backend.tasks_done();
  std::vector<bool> alive;
  for (const RobotSnapshot& r : backend.snapshot().robots)
    alive.push_back(r.alive);
  std::vector<coord::BlockClaim> claims;
  for (std::size_t j = 0; j < commands.size(); ++j) {
    const coord::Formation& f = reports[j].formation;
    if (commands[j].task == coord::kNone || !alive[j] ||
        commands[j].role != coord::ExecutionRole::leader || f.revision == 0 || f.block < 0 ||
        done[commands[j].task])
      continue;
    claims.push_back(coord::BlockClaim{commands[j].task, f.block, 1});
  }
  std::sort(claims.begin(), claims.end(),
            [](const coord::BlockClaim& a, const coord::BlockClaim& b) { return a.task < b.task; });
  tell_crashed(backend, commands);
  for (std::size_t i = 0; i < commands.size(); ++i) {
    coord::Command& c = commands[i];
    c.claims = claims;
    if (c.task == coord::kNone) continue;
    c.soft_deps_completed = true;
    for (coord::TaskId dep : mission.tasks[c.task].soft_deps)
      c.soft_deps_completed = c.soft_deps_completed && done[dep];
    c.partners.clear();
    c.partners_in_place = 0;
    c.partners_pressing = 0;
    c.regrip_requested = false;
    for (std::size_t j = 0; j < commands.size(); ++j) {
      if (j == i || commands[j].task != c.task || !alive[j]) continue;
      const coord::BodyStatus& status = reports[j].status;
      c.partners.push_back(coord::PartnerNews{static_cast<RobotId>(j), commands[j].coalition_rank,
                                              reports[j].pose, status, 0});
      c.partners_in_place += status.in_place ? 1 : 0;
      c.partners_pressing += status.pressing ? 1 : 0;
      const bool from_leader = commands[j].role == coord::ExecutionRole::leader;
      if (from_leader && reports[j].formation.revision > c.formation.revision)
        c.formation = reports[j].formation;
      if (c.role == coord::ExecutionRole::leader && reports[j].regrip_wanted)
        c.regrip_requested = true;
    }
  }
}

// Robot 0 of `world` crashed at its start; robots 1..`pushers` a synchronised coalition (rank =
// id - 1) on push task 1 (object 0, believed at `believed`), acting for `steps` steps.
// `completed`: the tasks the pushers' agents know completed (blocks built before).
inline std::unique_ptr<WorldBackend> push_past_crashed_robot(
    const WorldModel& world, int pushers, Vec2 believed, std::uint64_t seed, int steps,
    const std::vector<coord::TaskId>& completed = {}) {
  const coord::Mission mission = find_and_push_mission(world);
  auto backend = make_box2d_backend(world, mission, seed);
  backend->crash(0);
  std::vector<coord::Command> commands(1);
  for (int rank = 0; rank < pushers; ++rank) {
    commands.push_back(push_command(1, pushers, rank, 0, believed));
    commands.back().completed = completed;
  }
  for (int step = 0; step < steps; ++step) {
    relay(*backend, mission, commands);
    backend->act(commands, nullptr);
  }
  return backend;
}

inline double distance(Vec2 a, Pose2 b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}
inline double distance(Pose2 a, Pose2 b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

}  // namespace cobuild::physics::testing
