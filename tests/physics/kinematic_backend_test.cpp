// The kinematic backend driven with hand-made commands (no agents): motion, find, push,
// coalition thresholds, soft-dependency hold, crashes, estimates and sub-step samples.
#include <gtest/gtest.h>

#include <cmath>

#include "cobuild/physics/backend.hpp"

namespace cobuild::physics {
namespace {

using coord::BodyTaskState;
using coord::Command;

CapabilitySet caps(std::initializer_list<int> list) {
  CapabilitySet set;
  for (int c : list)
    set.add(static_cast<coord::Capability>(c));
  return set;
}

// Two robots at the left, object 0 (find + push by one) and object 1 (push by two, soft dep 1).
struct Fixture {
  WorldModel world;
  coord::Mission mission;

  Fixture() {
    world.robot_kinds.push_back({});
    world.block_kinds = paper_block_kinds();
    world.sites.resize(1);
    for (int i = 0; i < 3; ++i) {
      RobotPlacement robot;
      robot.id = i;
      robot.caps = caps({0, 1, 2});
      robot.start = {1.0, 1.0 + i, 0.0};
      world.robots.push_back(robot);
    }
    world.robots[2].caps = caps({0, 1});  // no prod: cannot push
    for (int i = 0; i < 2; ++i) {
      ObjectSpec object;
      object.id = i;
      object.name.assign(1, static_cast<char>('A' + i));
      object.kind = i;  // paper_block_kinds(): A, then B
      object.region = {{5.0 + 5.0 * i, 10.0}, {2.0, 2.0}};
      object.slot = i;
      world.objects.push_back(object);
      world.sites[0].slots.push_back({{17.0, 12.0 - 4.0 * i}, i});
    }
    auto add = [&](const char* name, coord::TaskKind kind, int object, std::vector<int> soft,
                   int robots) {
      coord::Task task;
      task.id = static_cast<int>(mission.tasks.size());
      task.name = name;
      task.kind = kind;
      task.object = object;
      task.soft_deps = std::move(soft);
      task.required_caps = kind == coord::TaskKind::find ? caps({0, 1}) : caps({0, 1, 2});
      task.required_robots = robots;
      mission.tasks.push_back(task);
    };
    add("find A", coord::TaskKind::find, 0, {}, 1);   // 0
    add("push A", coord::TaskKind::push, 0, {}, 1);   // 1
    add("push B", coord::TaskKind::push, 1, {1}, 2);  // 2
  }

  std::unique_ptr<WorldBackend> make(std::uint64_t seed = 7) const {
    return make_kinematic_backend(world, mission, seed);
  }
};

Command task_command(int task, std::vector<coord::ObjectSighting> known = {}, bool push = false,
                     int size = 1, int rank = 0) {
  Command command;
  command.task = task;
  command.push_enabled = push;
  command.coalition_size = size;
  command.coalition_rank = rank;
  command.known_objects = std::move(known);
  return command;
}

Vec2 block_position(const WorldBackend& world, int object) {
  const Pose2 pose = world.snapshot().blocks[object].pose;
  return {pose.x, pose.y};
}

double dist(Vec2 a, Vec2 b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

TEST(KinematicBackend, ObjectStartsAreDrawnInsideTheirRegionPerSeed) {
  Fixture f;
  const Vec2 a = block_position(*f.make(1), 0);
  const Vec2 again = block_position(*f.make(1), 0);
  const Vec2 other = block_position(*f.make(2), 0);
  EXPECT_EQ(a.x, again.x);
  EXPECT_EQ(a.y, again.y);
  EXPECT_NE(a.x, other.x);
  for (std::uint64_t seed = 1; seed < 50; ++seed) {
    const Vec2 p = block_position(*f.make(seed), 1);
    EXPECT_LE(std::abs(p.x - 10.0), 2.0);
    EXPECT_LE(std::abs(p.y - 10.0), 2.0);
  }
}

TEST(KinematicBackend, RobotsMoveAtMostRobotSpeedPerStepAndCountDistance) {
  Fixture f;
  auto world = f.make();
  const Pose2 start = world->snapshot().robots[0].pose;
  std::vector<Command> commands(3);
  commands[0] = task_command(0);
  world->act(commands, nullptr);
  const Pose2 end = world->snapshot().robots[0].pose;
  const double moved = std::hypot(end.x - start.x, end.y - start.y);
  EXPECT_GT(moved, 0.0);
  EXPECT_LE(moved, f.world.params.robot_speed * f.world.params.step_duration + 1e-9);
  EXPECT_NEAR(world->distance_travelled(), moved, 1e-9);
  EXPECT_EQ(world->sense(0, 1).task_state, BodyTaskState::travelling);
  EXPECT_EQ(world->sense(1, 1).task_state, BodyTaskState::idle);
}

TEST(KinematicBackend, FindSearchesTheRegionUntilTheObjectIsInSensorRange) {
  Fixture f;
  auto world = f.make(3);
  const Vec2 truth = block_position(*world, 0);
  std::vector<Command> commands(3);
  commands[0] = task_command(0);
  int steps = 0;
  for (; steps < 300 && !world->tasks_done()[0]; ++steps)
    world->act(commands, nullptr);
  ASSERT_TRUE(world->tasks_done()[0]);
  const coord::BodyReport report = world->sense(0, steps);
  EXPECT_EQ(report.task_state, BodyTaskState::done);
  ASSERT_TRUE(report.has_object_estimate);
  EXPECT_LT(dist(report.object_estimate, truth), 0.3);  // small seeded noise
  const Pose2 pose = report.pose;
  EXPECT_LE(dist({pose.x, pose.y}, truth), f.world.params.sensor_range + 1e-9);
  EXPECT_FALSE(world->tasks_done()[1]);
  // It needed to travel first: the robot starts 4+ m from the area's edge.
  EXPECT_GT(steps, 4);
}

TEST(KinematicBackend, RobotWithoutTheCapabilitiesIsStuckAndInfeasible) {
  Fixture f;
  auto world = f.make();
  const Vec2 a = block_position(*world, 0);
  std::vector<Command> commands(3);
  commands[2] = task_command(1, {{0, a}}, true);
  world->act(commands, nullptr);
  const coord::BodyReport report = world->sense(2, 1);
  EXPECT_EQ(report.task_state, BodyTaskState::stuck);
  EXPECT_FALSE(report.estimates[1].feasible);
  EXPECT_TRUE(report.estimates[0].feasible);
}

TEST(KinematicBackend, PushWithUnknownBlockPositionIsStuckAndInfeasible) {
  Fixture f;
  auto world = f.make();
  EXPECT_FALSE(world->sense(0, 0).estimates[1].feasible);
  std::vector<Command> commands(3);
  commands[0] = task_command(1);
  world->act(commands, nullptr);
  EXPECT_EQ(world->sense(0, 1).task_state, BodyTaskState::stuck);
}

TEST(KinematicBackend, EstimatesAreReachAndWorkFromTheRobotsKnowledge) {
  Fixture f;
  auto world = f.make();
  const Vec2 a = block_position(*world, 0);
  std::vector<Command> commands(3);
  commands[0] = task_command(coord::kNone, {{0, a}});
  world->act(commands, nullptr);
  const coord::BodyReport report = world->sense(0, 1);
  const Vec2 here{report.pose.x, report.pose.y};
  EXPECT_NEAR(report.estimates[0].reach, dist(here, {5.0, 10.0}), 1e-9);
  EXPECT_GT(report.estimates[0].work, 0.0);
  ASSERT_TRUE(report.estimates[1].feasible);
  EXPECT_NEAR(report.estimates[1].reach, dist(here, a), 1e-9);
  EXPECT_NEAR(report.estimates[1].work,
              dist(a, {17.0, 12.0}) * f.world.params.robot_speed / f.world.params.push_speed, 1e-9);
  EXPECT_FALSE(report.estimates[2].feasible);  // block B never seen or told
}

// Runs one push until placed or `steps` run out; returns steps used.
int push_until_done(WorldBackend& world, std::vector<Command>& commands, int task, int steps) {
  for (int s = 0; s < steps; ++s) {
    if (world.tasks_done()[task]) return s;
    world.act(commands, nullptr);
  }
  return steps;
}

// Steps robot 0 on `commands` until its state is `state`; returns the step it was first seen.
int first_step_in(WorldBackend& world, const std::vector<Command>& commands, BodyTaskState state,
                  int from, int limit) {
  for (int s = from; s < limit; ++s) {
    world.act(commands, nullptr);
    if (world.sense(0, s + 1).task_state == state) return s + 1;
  }
  return -1;
}

TEST(KinematicBackend, PushToAWrongBlockPositionSearchesLocallyAndFindsTheBlock) {
  Fixture f;
  auto world = f.make();
  const Vec2 a = block_position(*world, 0);
  const Vec2 wrong{a.x - 3.0, a.y};  // 3 m off: out of sight from the believed push pose
  std::vector<Command> commands(3);
  commands[0] = task_command(1, {{0, wrong}}, true);
  const int searching = first_step_in(*world, commands, BodyTaskState::searching, 0, 100);
  ASSERT_GT(searching, 0);
  const Pose2 at = world->sense(0, searching).pose;
  EXPECT_GT(dist({at.x, at.y}, a), f.world.params.sensor_range);
  int used = searching;
  for (; used < 400 && !world->tasks_done()[1]; ++used) {
    world->act(commands, nullptr);
    EXPECT_NE(world->sense(0, used + 1).task_state, BodyTaskState::stuck) << "step " << used;
  }
  EXPECT_TRUE(world->tasks_done()[1]);
  EXPECT_LE(dist(block_position(*world, 0), {17.0, 12.0}), f.world.sites[0].tolerance);
}

TEST(KinematicBackend, LocalBlockSearchIsBoundedThenStuckUntilANewBelief) {
  Fixture f;
  auto world = f.make();
  const Vec2 a = block_position(*world, 0);
  std::vector<Command> commands(3);
  commands[0] = task_command(1, {{0, {a.x, a.y - 8.0}}}, true);  // far beyond the spiral
  const int searching = first_step_in(*world, commands, BodyTaskState::searching, 0, 100);
  ASSERT_GT(searching, 0);
  const int stuck = first_step_in(*world, commands, BodyTaskState::stuck, searching, 200);
  ASSERT_GT(stuck, 0);
  const double search_steps = f.world.params.block_search_time / f.world.params.step_duration;
  EXPECT_NEAR(stuck - searching, search_steps, 1.0);
  const Pose2 gave_up = world->sense(0, stuck).pose;
  for (int s = stuck; s < stuck + 20; ++s) {
    world->act(commands, nullptr);
    EXPECT_EQ(world->sense(0, s + 1).task_state, BodyTaskState::stuck);
  }
  EXPECT_EQ(world->sense(0, stuck + 20).pose.x, gave_up.x);  // stays put
  EXPECT_EQ(world->sense(0, stuck + 20).pose.y, gave_up.y);
  // Told the true position, it starts over and places the block.
  commands[0] = task_command(1, {{0, a}}, true);
  push_until_done(*world, commands, 1, 400);
  EXPECT_TRUE(world->tasks_done()[1]);
}

// A robot given the same wrong belief again (its push re-auctioned and won back) goes on with its
// own spiral where the last search stopped, so repeated attempts reach farther each time instead
// of driving the same turns around the same centre.
TEST(KinematicBackend, AFailedBlockSearchTakenUpAgainResumesItsSpiralWhereItStopped) {
  Fixture f;
  auto world = f.make();
  const Vec2 a = block_position(*world, 0);
  const Command push = task_command(1, {{0, {a.x, a.y - 8.0}}}, true);  // beyond one spiral
  std::vector<Command> commands(3);
  int step = 0;
  int attempts = 0;
  for (; attempts < 30 && !world->tasks_done()[1]; ++attempts) {
    commands[0] = push;
    const int stuck = first_step_in(*world, commands, BodyTaskState::stuck, step, step + 400);
    if (stuck < 0) break;  // it found the block and is pushing it
    step = stuck;
    commands[0] = task_command(coord::kNone, {{0, {a.x, a.y - 8.0}}});  // gives the push up
    world->act(commands, nullptr);
    ++step;
  }
  EXPECT_GT(attempts, 1);  // one spiral's drive does not reach the block
  commands[0] = push;
  push_until_done(*world, commands, 1, 400);
  EXPECT_TRUE(world->tasks_done()[1]) << "after " << attempts << " searches";
}

TEST(KinematicBackend, ZeroBlockSearchTimeIsStuckOnArrival) {
  Fixture f;
  f.world.params.block_search_time = 0.0;
  auto world = f.make();
  const Vec2 a = block_position(*world, 0);
  std::vector<Command> commands(3);
  commands[0] = task_command(1, {{0, {a.x, a.y - 8.0}}}, true);
  int stuck = -1;
  for (int s = 0; s < 100 && stuck < 0; ++s) {
    world->act(commands, nullptr);
    const BodyTaskState state = world->sense(0, s + 1).task_state;
    EXPECT_NE(state, BodyTaskState::searching);
    if (state == BodyTaskState::stuck) stuck = s + 1;
  }
  EXPECT_GT(stuck, 0);
}

TEST(KinematicBackend, SingleRobotPushPlacesTheBlockInItsSlot) {
  Fixture f;
  auto world = f.make();
  const Vec2 a = block_position(*world, 0);
  std::vector<Command> commands(3);
  commands[0] = task_command(1, {{0, a}}, true);
  const int used = push_until_done(*world, commands, 1, 400);
  ASSERT_TRUE(world->tasks_done()[1]);
  EXPECT_GT(used, 10);
  EXPECT_LE(dist(block_position(*world, 0), {17.0, 12.0}), f.world.sites[0].tolerance);
  EXPECT_TRUE(world->snapshot().blocks[0].placed);
  EXPECT_EQ(world->sense(0, used).task_state, BodyTaskState::done);
}

TEST(KinematicBackend, PushNeedsRequiredRobotsSynchronised) {
  Fixture f;
  f.mission.tasks[2].soft_deps.clear();
  auto world = f.make();
  const Vec2 b = block_position(*world, 1);
  std::vector<Command> commands(3);
  // Only robot 0 synchronised, robot 1 at the block but not enabled: the block must not move.
  commands[0] = task_command(2, {{1, b}}, true, 2, 0);
  commands[1] = task_command(2, {{1, b}}, false, 2, 1);
  for (int s = 0; s < 60; ++s)
    world->act(commands, nullptr);
  EXPECT_EQ(world->sense(0, 60).task_state, BodyTaskState::ready);
  EXPECT_EQ(world->sense(1, 60).task_state, BodyTaskState::ready);
  EXPECT_NEAR(dist(block_position(*world, 1), b), 0.0, 1e-12);
  EXPECT_TRUE(world->last_push_progress().empty());
  // Both synchronised: it moves, both are reported as its pushers.
  commands[1].push_enabled = true;
  world->act(commands, nullptr);
  EXPECT_GT(dist(block_position(*world, 1), b), 0.0);
  ASSERT_EQ(world->last_push_progress().size(), 1u);
  EXPECT_EQ(world->last_push_progress()[0].task, 2);
  EXPECT_EQ(world->last_push_progress()[0].pushers, (std::vector<RobotId>{0, 1}));
  EXPECT_EQ(world->sense(0, 61).task_state, BodyTaskState::pushing);
  push_until_done(*world, commands, 2, 400);
  EXPECT_TRUE(world->tasks_done()[2]);
}

// Soft dependencies are what the agents know (Command::soft_deps_completed), not world truth.
TEST(KinematicBackend, SoftDependencyHoldsTheBlockShortUntilItsPushersKnowItCompleted) {
  Fixture f;
  auto world = f.make();
  const Vec2 b = block_position(*world, 1);
  std::vector<Command> commands(3);
  commands[0] = task_command(2, {{1, b}}, true, 2, 0);
  commands[1] = task_command(2, {{1, b}}, true, 2, 1);
  commands[0].soft_deps_completed = commands[1].soft_deps_completed = false;
  for (int s = 0; s < 300; ++s)
    world->act(commands, nullptr);
  EXPECT_FALSE(world->tasks_done()[2]);
  const Vec2 held = block_position(*world, 1);
  const double gap = dist(held, {17.0, 8.0});
  EXPECT_GT(gap, f.world.sites[0].tolerance);
  EXPECT_LT(gap, 1.0);
  // Robots 0 and 1 leave B, robot 0 pushes A (the soft dependency) into its slot.
  const Vec2 a = block_position(*world, 0);
  commands[0] = task_command(1, {{0, a}}, true);
  commands[1] = Command{};
  push_until_done(*world, commands, 1, 600);
  ASSERT_TRUE(world->tasks_done()[1]);
  // A is placed, but neither agent knows it: B stays held.
  commands[0] = task_command(2, {{1, held}}, true, 2, 0);
  commands[1] = task_command(2, {{1, held}}, true, 2, 1);
  commands[0].soft_deps_completed = commands[1].soft_deps_completed = false;
  for (int s = 0; s < 100; ++s)
    world->act(commands, nullptr);
  EXPECT_FALSE(world->tasks_done()[2]);
  EXPECT_NEAR(dist(block_position(*world, 1), held), 0.0, 1e-9);
  // One of the two required pushers knows: still held (the other stops at the line).
  commands[0].soft_deps_completed = true;
  for (int s = 0; s < 50; ++s)
    world->act(commands, nullptr);
  EXPECT_FALSE(world->tasks_done()[2]);
  // Both know: B goes in.
  commands[1].soft_deps_completed = true;
  push_until_done(*world, commands, 2, 200);
  EXPECT_TRUE(world->tasks_done()[2]);
}

TEST(KinematicBackend, PushersThatBelieveTheSoftDependencyDonePlaceTheBlockWhateverTheWorld) {
  Fixture f;
  auto world = f.make();
  const Vec2 b = block_position(*world, 1);
  std::vector<Command> commands(3);  // soft_deps_completed defaults to true; A is not placed
  commands[0] = task_command(2, {{1, b}}, true, 2, 0);
  commands[1] = task_command(2, {{1, b}}, true, 2, 1);
  push_until_done(*world, commands, 2, 400);
  EXPECT_TRUE(world->tasks_done()[2]);  // the run's invariant checker flags such a completion
  EXPECT_FALSE(world->tasks_done()[1]);
}

// Bodies report only what they can know: a placed block is done for a body that sees it.
TEST(KinematicBackend, PushIsDoneOnlyForBodiesThatSeeTheirBlockPlaced) {
  Fixture f;
  auto world = f.make();
  const Vec2 a = block_position(*world, 0);
  std::vector<Command> commands(3);
  commands[0] = task_command(1, {{0, a}}, true);
  const int used = push_until_done(*world, commands, 1, 400);
  ASSERT_TRUE(world->tasks_done()[1]);
  EXPECT_EQ(world->sense(0, used).task_state, BodyTaskState::done);  // it pushed it in
  // Robot 1 is told to push A with the old belief of where A was: far from the slot. It travels
  // there and searches; it does not report done while the block is out of its sight.
  commands[1] = task_command(1, {{0, a}}, true);
  const Vec2 slot{17.0, 12.0};
  int step = used;
  for (; step < used + 40; ++step) {
    world->act(commands, nullptr);
    const coord::BodyReport report = world->sense(1, step + 1);
    const bool sees = dist({report.pose.x, report.pose.y}, block_position(*world, 0)) <=
                      f.world.params.sensor_range;
    ASSERT_FALSE(sees) << "step " << step;
    EXPECT_NE(report.task_state, BodyTaskState::done) << "step " << step;
  }
  const Pose2 away = world->sense(1, step).pose;
  EXPECT_GT(dist({away.x, away.y}, slot), 5.0);
  // Told where A is now, it goes there and sees it placed: done.
  commands[1] = task_command(1, {{0, block_position(*world, 0)}}, true);
  BodyTaskState state = BodyTaskState::idle;
  for (int s = 0; s < 60 && state != BodyTaskState::done; ++s) {
    world->act(commands, nullptr);
    state = world->sense(1, ++step).task_state;
  }
  EXPECT_EQ(state, BodyTaskState::done);
  const Pose2 there = world->sense(1, step).pose;
  EXPECT_LE(dist({there.x, there.y}, block_position(*world, 0)),
            f.world.params.sensor_range + 1e-9);
}

// A camera that sees a block resting in its slot reports that push's goal holding; out of sight,
// nothing is reported, whoever placed it.
TEST(KinematicBackend, BodiesReportThePushesWhoseBlocksTheySeeInTheirSlots) {
  Fixture f;
  auto world = f.make();
  std::vector<Command> commands(3);
  commands[0] = task_command(1, {{0, block_position(*world, 0)}}, true);
  const int used = push_until_done(*world, commands, 1, 400);
  ASSERT_TRUE(world->tasks_done()[1]);
  EXPECT_EQ(world->sense(0, used).observed_done, (std::vector<coord::TaskId>{1}));
  const coord::BodyReport far = world->sense(1, used);
  ASSERT_GT(dist({far.pose.x, far.pose.y}, block_position(*world, 0)), f.world.params.sensor_range);
  EXPECT_TRUE(far.observed_done.empty());
}

// Soft dependencies hold for finds too: found, the find waits `ready` until its agent knows.
TEST(KinematicBackend, FindWithAnOpenSoftDependencyReportsReadyUntilItsAgentKnowsItCompleted) {
  Fixture f;
  f.mission.tasks[0].soft_deps = {1};  // find A may not complete before push A
  auto world = f.make(3);
  std::vector<Command> commands(3);
  commands[0] = task_command(0);
  commands[0].soft_deps_completed = false;
  int step = 0;
  BodyTaskState state = BodyTaskState::idle;
  for (; step < 300 && state != BodyTaskState::ready; ++step) {
    world->act(commands, nullptr);
    state = world->sense(0, step + 1).task_state;
  }
  ASSERT_EQ(state, BodyTaskState::ready);
  const Pose2 found_at = world->sense(0, step).pose;
  EXPECT_LE(dist({found_at.x, found_at.y}, block_position(*world, 0)),
            f.world.params.sensor_range + 1e-9);
  for (int s = 0; s < 20; ++s) {
    world->act(commands, nullptr);
    const coord::BodyReport report = world->sense(0, ++step);
    EXPECT_EQ(report.task_state, BodyTaskState::ready);
    EXPECT_EQ(report.pose.x, found_at.x);  // waits where it saw the object
    EXPECT_EQ(report.pose.y, found_at.y);
    EXPECT_FALSE(world->tasks_done()[0]);
    EXPECT_FALSE(world->snapshot().blocks[0].found);
  }
  commands[0].soft_deps_completed = true;
  world->act(commands, nullptr);
  const coord::BodyReport report = world->sense(0, ++step);
  EXPECT_EQ(report.task_state, BodyTaskState::done);
  EXPECT_TRUE(report.has_object_estimate);
  EXPECT_TRUE(world->tasks_done()[0]);
  EXPECT_TRUE(world->snapshot().blocks[0].found);
}

TEST(KinematicBackend, CrashedRobotStopsWhereItIsAndStopsPushing) {
  Fixture f;
  f.mission.tasks[2].soft_deps.clear();
  auto world = f.make();
  const Vec2 b = block_position(*world, 1);
  std::vector<Command> commands(3);
  commands[0] = task_command(2, {{1, b}}, true, 2, 0);
  commands[1] = task_command(2, {{1, b}}, true, 2, 1);
  for (int s = 0; s < 40 && world->last_push_progress().empty(); ++s)
    world->act(commands, nullptr);
  ASSERT_FALSE(world->last_push_progress().empty());
  world->crash(1);
  const Pose2 crashed_at = world->snapshot().robots[1].pose;
  const Vec2 block_at = block_position(*world, 1);
  for (int s = 0; s < 10; ++s)
    world->act(commands, nullptr);
  const Pose2 now = world->snapshot().robots[1].pose;
  EXPECT_EQ(now.x, crashed_at.x);
  EXPECT_EQ(now.y, crashed_at.y);
  EXPECT_FALSE(world->snapshot().robots[1].alive);
  EXPECT_NEAR(dist(block_position(*world, 1), block_at), 0.0, 1e-12);
  EXPECT_TRUE(world->last_push_progress().empty());
}

TEST(KinematicBackend, SightingsReportObjectsWithinSensorRange) {
  Fixture f;
  auto world = f.make();
  const Vec2 a = block_position(*world, 0);
  std::vector<Command> commands(3);
  commands[0] = task_command(1, {{0, a}}, false);
  for (int s = 0; s < 60; ++s)
    world->act(commands, nullptr);
  const coord::BodyReport report = world->sense(0, 60);
  ASSERT_FALSE(report.sightings.empty());
  EXPECT_EQ(report.sightings[0].object, 0);
  EXPECT_LT(dist(report.sightings[0].position, a), 0.3);
  EXPECT_TRUE(world->sense(2, 60).sightings.empty());  // robot 2 is far away
}

// The camera is the capability named "blob_finder" (kBlobFinderCapability), wherever the mission
// declares it: the same robot capabilities see or not as the names say.
TEST(KinematicBackend, SightingsNeedTheCapabilityNamedBlobFinderWhereverItIsDeclared) {
  const auto sees_its_block = [](std::vector<std::string> names) {
    Fixture f;
    f.mission.capability_names = std::move(names);
    auto world = f.make();
    const Vec2 a = block_position(*world, 0);
    std::vector<Command> commands(3);
    commands[0] = task_command(1, {{0, a}}, false);
    for (int s = 0; s < 60; ++s)
      world->act(commands, nullptr);
    commands[0] = Command{};  // it steps back from its block: no touch, only its eyes
    world->act(commands, nullptr);
    return !world->sense(0, 61).sightings.empty();
  };
  // Robot 0 has capabilities 0, 1 and 2.
  EXPECT_TRUE(sees_its_block({"blob_finder", "sonar", "prod_ac", "prod_b"}));
  EXPECT_TRUE(sees_its_block({"sonar", "gripper", "blob_finder", "prod_b"}));
  EXPECT_FALSE(sees_its_block({"gripper", "sonar", "prod_ac", "blob_finder"}));
  EXPECT_FALSE(sees_its_block({"camera", "sonar", "prod_ac", "prod_b"}));
}

// Touch is not a camera, but a pusher at its block feels where it is: a robot without the camera
// reports its block while it stands at it (so a block it moved is not lost to whoever takes the
// push over), and nothing while it travels.
TEST(KinematicBackend, APusherWithoutACameraFeelsTheBlockItStandsAt) {
  Fixture f;
  f.mission.capability_names = {"camera", "sonar", "prod_ac", "prod_b"};
  auto world = f.make();
  const Vec2 a = block_position(*world, 0);
  std::vector<Command> commands(3);
  commands[0] = task_command(1, {{0, a}}, false);
  world->act(commands, nullptr);
  EXPECT_TRUE(world->sense(0, 1).sightings.empty());  // on its way
  for (int s = 1; s < 60; ++s)
    world->act(commands, nullptr);
  const coord::BodyReport report = world->sense(0, 60);
  ASSERT_EQ(report.task_state, BodyTaskState::ready);
  ASSERT_EQ(report.sightings.size(), 1u);
  EXPECT_EQ(report.sightings[0].object, 0);
  EXPECT_LT(dist(report.sightings[0].position, a), 0.3);  // small seeded noise
}

class CountingSink final : public SubstepSink {
 public:
  double sample_period() const override { return 0.25; }
  void on_substep(const WorldSnapshot& snapshot) override { samples.push_back(snapshot); }
  std::vector<WorldSnapshot> samples;
};

TEST(KinematicBackend, SubstepSinkGetsInterpolatedSamplesAtEachPeriod) {
  Fixture f;
  auto world = f.make();
  CountingSink sink;
  std::vector<Command> commands(3);
  commands[0] = task_command(0);
  world->act(commands, &sink);
  world->act(commands, &sink);
  ASSERT_EQ(sink.samples.size(), 8u);  // 2 s at 4 samples per simulated second
  for (std::size_t i = 0; i < sink.samples.size(); ++i) {
    EXPECT_NEAR(sink.samples[i].time, 0.25 * static_cast<double>(i + 1), 1e-9);
  }
  const double first = sink.samples[0].robots[0].pose.x;
  const double second = sink.samples[1].robots[0].pose.x;
  EXPECT_GT(second, first);
  EXPECT_NEAR(sink.samples[7].robots[0].pose.x, world->snapshot().robots[0].pose.x, 1e-12);
}

TEST(KinematicBackend, RejectsAnObjectWithAnUnknownSlot) {
  Fixture f;
  f.world.objects[1].slot = 5;
  EXPECT_THROW(f.make(), std::invalid_argument);
}

}  // namespace
}  // namespace cobuild::physics
