// Crashed robots in the way of the build order (issue 3, "A crashed robot stops dead and stays as
// an obstacle"): a body in a slot still to be built or on its run in is cleared before its block
// comes, one on the route of a block that waits for an earlier slot is cleared while it waits,
// and a shoving column keeps clear of the blocks built beside it. The body on a coalition's lanes
// in the open: box2d_crash_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <vector>

#include "box2d_test_world.hpp"

namespace cobuild::physics {
namespace {

using testing::add_block;
using testing::add_robot;
using testing::distance;
using testing::open_world;
using testing::push_command;

// A C (block 0) at `block` in an arena `width` wide, waiting for an earlier slot (the A's, block
// 1, at `earlier` with its slot at `earlier_slot`), with a robot (0) crashed at `dead` and the C's
// three pushers (1-3) on its waiting line. `commands` has the C's coalition on its push (task 1).
struct WaitingC {
  WorldModel world;
  Vec2 block;
  BlockKindSpec spec;
  double radius = 0.0;  // m, a robot's
  std::vector<coord::Command> commands;
};
WaitingC waiting_c(double width, Vec2 block, Pose2 dead, Vec2 earlier = {8.0, 10.5},
                   Vec2 earlier_slot = {2.5, 8.0}) {
  WaitingC t{open_world(width), block, {}, 0.0, {}};
  add_block(t.world, kBlockC, block, Vec2{2.5, 6.0});
  add_block(t.world, kBlockA, earlier, earlier_slot);
  t.spec = t.world.block_kinds[kBlockC];
  t.radius = t.world.robot_kinds[0].radius;
  add_robot(t.world, dead);
  const double waiting_x = block.x + t.spec.half_extent.x + t.radius + 0.3;
  for (double y : {block.y - 0.56, block.y, block.y + 0.56}) {
    add_robot(t.world, Pose2{waiting_x, y, std::numbers::pi});
  }
  t.commands.resize(1);
  for (int rank = 0; rank < 3; ++rank)
    t.commands.push_back(push_command(1, 3, rank, 0, block));
  return t;
}

// The backend for `t`'s world, the C's push waiting for the A's slot, robot 0 crashed (unless
// `crash_now` is false: the test crashes it later).
coord::Mission waiting_c_mission(const WaitingC& t) {
  coord::Mission mission = testing::find_and_push_mission(t.world);
  mission.tasks[1].soft_deps = {3};  // the C's push waits for the A's slot
  return mission;
}

std::unique_ptr<WorldBackend> waiting_c_backend(const WaitingC& t, bool crash_now = true) {
  auto backend = make_box2d_backend(t.world, waiting_c_mission(t), 8);
  if (crash_now) backend->crash(0);
  return backend;
}

// The body (robot 0) lies off the C's route (its swath along the C's centre line) in `end`.
::testing::AssertionResult body_off_c_route(const WorldSnapshot& end, const WaitingC& t) {
  const Pose2 body = end.robots[0].pose;
  if (std::abs(body.y - t.block.y) > t.spec.half_extent.y + t.radius)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "the body is still on the C's route, at (" << body.x << ", " << body.y << ")";
}

// `t` run for `steps` steps with its commands: the world then.
WorldSnapshot waiting_c_after(const WaitingC& t, int steps) {
  auto backend = waiting_c_backend(t);
  const coord::Mission mission = waiting_c_mission(t);
  std::vector<coord::Command> commands = t.commands;
  for (int step = 0; step < steps; ++step) {
    testing::relay(*backend, mission, commands);
    backend->act(commands, nullptr);
  }
  return backend->snapshot();
}

TEST(Box2dCrash, CoalitionWaitingForAnEarlierSlotShovesACrashedRobotOffItsBlocksRoute) {
  // A C waits for an earlier slot (an A's, still empty) with its three pushers behind it, and a
  // robot crashed 4 m ahead on the C's route. A C is pushed along its lane only (its pushers fit
  // on its long faces alone), so it would meet the body mid-push: the waiting coalition shoves
  // the body off the route meanwhile, and the C stays where it waits. (The body used to lie
  // there until the C ran into it.)
  const Vec2 block{11.15, 6.0};
  const WaitingC t = waiting_c(13.0, block, Pose2{7.0, block.y + 0.4, std::numbers::pi / 2});
  const WorldSnapshot end = waiting_c_after(t, 40);
  EXPECT_TRUE(body_off_c_route(end, t));
  EXPECT_LT(distance(block, end.blocks[0].pose), 0.3) << "the C did not wait";
}

TEST(Box2dCrash, ShoveIsNotGivenUpWhileTheColumnIsStillOnItsWayToTheBody) {
  // As above, with the body 9 m ahead of the waiting C: the column takes longer than the shove's
  // stall time to get there. Its stall clock stands until the column drives into the body, and
  // the body is shoved off the route. (Counted from when the shove began, it ran out as the
  // column lined up, and the body was left on the route.)
  const Vec2 block{14.4, 6.0};
  const WaitingC t = waiting_c(16.0, block, Pose2{5.0, block.y + 0.4, std::numbers::pi / 2});
  const WorldSnapshot end = waiting_c_after(t, 60);
  EXPECT_TRUE(body_off_c_route(end, t));
}

TEST(Box2dCrash, WaitingCoalitionLeavesABodyByAnotherCoalitionsBlockToThatCoalition) {
  // A C waits for an earlier slot with its three pushers behind it, while a B's two pushers push
  // the B past it towards the site. The B's lower pusher crashes behind the B, on the C's route
  // as well, and a third robot takes its place. The C's coalition leaves the body to the B's,
  // which shoves it off its lanes and pushes the B on. (The C's coalition shoved the body off its
  // route, onto the B's lanes; the B's shoved it back; and the B stood there for the whole run.)
  const Vec2 c_at{11.15, 6.0};
  const Vec2 b_at{8.5, 7.1};
  const Vec2 b_slot{2.5, 7.4};
  const double behind = b_at.x + 0.4 + 0.25 + 0.02;  // m, x of the B's pushers
  WaitingC t = waiting_c(13.0, c_at, Pose2{behind, b_at.y - 0.28, std::numbers::pi},
                         Vec2{8.0, 10.5}, Vec2{2.5, 4.5});
  add_block(t.world, kBlockB, b_at, b_slot);                           // its push is task 5
  add_robot(t.world, Pose2{behind, b_at.y + 0.28, std::numbers::pi});  // the B's other pusher
  add_robot(t.world, Pose2{9.0, 9.0, std::numbers::pi});               // the B's new member
  t.commands[0] = push_command(5, 2, 1, 2, b_at);
  t.commands.push_back(push_command(5, 2, 0, 2, b_at));
  t.commands.push_back(coord::Command{});
  auto backend = waiting_c_backend(t, false);
  const coord::Mission mission = waiting_c_mission(t);
  for (int step = 0; step < 8; ++step) {
    testing::relay(*backend, mission, t.commands);
    backend->act(t.commands, nullptr);
  }
  backend->crash(0);
  t.commands[0] = coord::Command{};
  t.commands[5] = push_command(5, 2, 1, 2, b_at);
  double closest = 1e9;  // m between the C's pushers and the B's centre
  for (int step = 0; step < 60; ++step) {
    testing::relay(*backend, mission, t.commands);
    backend->act(t.commands, nullptr);
    const WorldSnapshot now = backend->snapshot();
    for (int r = 1; r <= 3; ++r)
      closest = std::min(closest, distance(now.robots[r].pose, now.blocks[2].pose));
  }
  const WorldSnapshot end = backend->snapshot();
  EXPECT_GT(closest, 1.5) << "the C's coalition came to the B";
  EXPECT_LT(distance(b_slot, end.blocks[2].pose), 1.0)
      << "the B is at (" << end.blocks[2].pose.x << ", " << end.blocks[2].pose.y << ")";
}

TEST(Box2dCrash, ShoveBegunWhileTheBlockWaitedGoesOnOnceTheBlockMaySetOff) {
  // As above, but the earlier slot's A is pushed in by a robot of its own and rests there in step
  // 5, while the C's coalition is shoving the body off the C's route: the shove goes on, and the
  // C set off behind it passes the body more than 1 m off. (Dropped when the C could set off, the
  // shove left the body on the route, and the C stopped 0.7 m from it.)
  const Vec2 block{11.15, 6.0};
  const Vec2 earlier{3.2, 8.0};
  WaitingC t = waiting_c(13.0, block, Pose2{7.0, block.y + 0.3, std::numbers::pi / 2}, earlier);
  add_robot(t.world, Pose2{earlier.x + 1.0, earlier.y, std::numbers::pi});  // the A's pusher
  t.commands.push_back(push_command(3, 1, 0, 1, earlier));
  auto backend = waiting_c_backend(t);
  const coord::Mission mission = waiting_c_mission(t);
  int earlier_built = -1;
  double closest = 1e9;  // m between the C's centre and the body
  for (int step = 1; step <= 40; ++step) {
    testing::relay(*backend, mission, t.commands);
    backend->act(t.commands, nullptr);
    const WorldSnapshot now = backend->snapshot();
    if (earlier_built < 0 && backend->tasks_done()[3]) earlier_built = step;
    closest = std::min(
        closest, distance(Vec2{now.blocks[0].pose.x, now.blocks[0].pose.y}, now.robots[0].pose));
  }
  const WorldSnapshot end = backend->snapshot();
  ASSERT_GT(earlier_built, 0);
  ASSERT_LT(earlier_built, 10) << "the C did not wait only a few steps";
  EXPECT_TRUE(body_off_c_route(end, t));
  EXPECT_GT(closest, 1.0);
  EXPECT_LT(end.blocks[0].pose.x, block.x - 3.0) << "the C did not set off";
}

TEST(Box2dCrash, BlockThatWaitedForAnEarlierSlotIsRoutedAroundACrashedRobotAsThingsLieThen) {
  // A second A waits for the first to be built; until then the first A lies on its lane near the
  // site, so no route around the crashed robot in its swath is clear of both, and it has only
  // the straight one (its pusher starts to shove the body off it meanwhile). Once the first A is
  // in its slot the waiting A's route is planned anew around the body: it never runs into the
  // body, and the body stays where it lies from then on.
  WorldModel world = open_world();
  const Vec2 first{4.3, 6.0};
  const Vec2 second{10.0, 6.0};
  add_block(world, kBlockA, first, Vec2{1.3, 6.0});
  add_block(world, kBlockA, second, Vec2{2.6, 6.0});
  const Pose2 dead{7.5, 5.55, std::numbers::pi / 2};  // in the second A's swath (5.7-6.3 m)
  add_robot(world, dead);
  add_robot(world, Pose2{5.3, 6.0, std::numbers::pi});
  add_robot(world, Pose2{11.2, 6.0, std::numbers::pi});
  coord::Mission mission = testing::find_and_push_mission(world);
  mission.tasks[3].soft_deps = {1};
  auto backend = make_box2d_backend(world, mission, 5);
  backend->crash(0);
  std::vector<coord::Command> commands = {coord::Command{}, push_command(1, 1, 0, 0, first),
                                          push_command(3, 1, 0, 1, second)};
  double closest = 1e9;  // m between the second A's centre and the body
  bool first_built = false;
  Pose2 body_then;  // where the body lay when the first A came to rest in its slot
  for (int step = 0; step < 150; ++step) {
    testing::relay(*backend, mission, commands);
    backend->act(commands, nullptr);
    const WorldSnapshot now = backend->snapshot();
    if (!first_built && backend->tasks_done()[1]) {
      first_built = true;
      body_then = now.robots[0].pose;
    }
    closest = std::min(closest, distance(now.robots[0].pose, now.blocks[1].pose));
  }
  const WorldSnapshot end = backend->snapshot();
  ASSERT_TRUE(first_built);
  EXPECT_LT(distance(body_then, end.robots[0].pose), 0.05) << "the body was pushed along";
  EXPECT_GT(closest, 0.8) << "the second A ran into the body";
  EXPECT_LT(end.blocks[1].pose.x, dead.x - 1.0) << "the second A did not get past the body";
}

// `world` with robot 0 (crashed) and a B (block 0) at `block`, pushed by two robots from 1.2 m
// behind towards `slot`: how far the B was from its slot when `cleared` first held for the body
// (-1: not within 150 steps), and where the body then lay (in `body`).
double block_to_slot_when_cleared(WorldModel world, Vec2 block, Vec2 slot,
                                  const std::function<bool(Pose2)>& cleared, Pose2& body) {
  add_robot(world, Pose2{block.x + 1.2, block.y - 0.3, std::numbers::pi});
  add_robot(world, Pose2{block.x + 1.2, block.y + 0.3, std::numbers::pi});
  const coord::Mission mission = testing::find_and_push_mission(world);
  auto backend = make_box2d_backend(world, mission, 17);
  backend->crash(0);
  std::vector<coord::Command> commands = {coord::Command{}, push_command(1, 2, 0, 0, block),
                                          push_command(1, 2, 1, 0, block)};
  for (int step = 0; step < 150; ++step) {
    testing::relay(*backend, mission, commands);
    backend->act(commands, nullptr);
    const WorldSnapshot now = backend->snapshot();
    body = now.robots[0].pose;
    if (cleared(body)) return distance(slot, now.blocks[0].pose);
  }
  return -1.0;
}

TEST(Box2dCrash, CrashedRobotInASlotStillToBeBuiltIsShovedOutBeforeTheBlockComes) {
  // A robot crashed where a B will rest in its slot: the coalition clears it out of the slot
  // first, while there is room around it (beside slots built later there may be none), not when
  // its block arrives and runs into it.
  WorldModel world = open_world();
  const Vec2 block{10.0, 6.0};
  const Vec2 slot{2.5, 6.0};
  add_block(world, kBlockB, block, slot);
  const BlockKindSpec& spec = world.block_kinds[kBlockB];
  const double radius = world.robot_kinds[0].radius;
  add_robot(world, Pose2{slot.x, slot.y, std::numbers::pi});
  Pose2 body;
  const double when_cleared = block_to_slot_when_cleared(
      world, block, slot,
      [&](Pose2 dead) {
        return std::abs(dead.x - slot.x) > spec.half_extent.x + radius ||
               std::abs(dead.y - slot.y) > spec.half_extent.y + radius;
      },
      body);
  ASSERT_GE(when_cleared, 0.0) << "the crashed robot is still in the slot";
  EXPECT_GT(when_cleared, 5.0) << "cleared only when the block came";
}

TEST(Box2dCrash, CrashedRobotOnASlotsRunInInsideTheSiteIsShovedOffBeforeTheBlockComes) {
  // As above, in an alcove (walls on three sides), with the body out of the slot but on its
  // straight run in, still in the site: it is cleared as early as one in the slot (its
  // neighbours built, there may be no room left to shove it off either), not when the block comes
  // and meets it.
  WorldModel world = open_world();
  world.sites[0].area = Rect{{2.0, 6.0}, {1.5, 2.0}};
  world.obstacles.push_back(Rect{{0.25, 6.0}, {0.25, 2.3}});  // the site's back and side walls
  for (double y : {3.85, 8.15})
    world.obstacles.push_back(Rect{{2.0, y}, {1.5, 0.15}});
  const Vec2 block{10.0, 6.0};
  const Vec2 slot{1.2, 6.0};
  add_block(world, kBlockB, block, slot);
  const BlockKindSpec& spec = world.block_kinds[kBlockB];
  const double radius = world.robot_kinds[0].radius;
  const Pose2 dead{2.6, slot.y, std::numbers::pi / 2};
  add_robot(world, dead);
  Pose2 body;
  const double when_cleared = block_to_slot_when_cleared(
      world, block, slot,
      [&](Pose2 now) { return std::abs(now.y - slot.y) > spec.half_extent.y + radius; }, body);
  ASSERT_GE(when_cleared, 0.0) << "the crashed robot is still on the run in";
  EXPECT_GT(when_cleared, 5.0) << "cleared only when the block came";
  EXPECT_LT(distance(dead, body), 1.5) << "shoved further than off the run in";
}

// A B (object 0, push task 1) whose slot holds robot 0's body, crashed facing north; an A
// (object 1, push task 3). Robots 1 and 2, the B's coalition, start facing west at
// `b_pushers`; robot 3, the A's pusher, `a_pusher_behind` m east of the A.
struct ShoveBesideAnA {
  Vec2 b_at;
  Vec2 b_slot;
  Vec2 a_at;
  Vec2 a_slot;
  Vec2 b_pushers[2];
  double a_pusher_behind = 0.8;  // m
};

std::unique_ptr<WorldBackend> start_shove_beside_an_a(const ShoveBesideAnA& layout,
                                                      std::vector<coord::Command>& commands) {
  WorldModel world = open_world();
  add_block(world, kBlockB, layout.b_at, layout.b_slot);
  add_block(world, kBlockA, layout.a_at, layout.a_slot);
  add_robot(world, Pose2{layout.b_slot.x, layout.b_slot.y, std::numbers::pi / 2});
  for (const Vec2 at : layout.b_pushers)
    add_robot(world, Pose2{at.x, at.y, std::numbers::pi});
  add_robot(world, Pose2{layout.a_at.x + layout.a_pusher_behind, layout.a_at.y, std::numbers::pi});
  const coord::Mission mission = testing::find_and_push_mission(world);
  auto backend = make_box2d_backend(world, mission, 12);
  backend->crash(0);
  commands = {coord::Command{}, push_command(1, 2, 0, 0, layout.b_at),
              push_command(1, 2, 1, 0, layout.b_at), push_command(3, 1, 0, 1, layout.a_at)};
  return backend;
}

TEST(Box2dCrash, ShovingColumnLeavesAPlaceABlockWasBuiltIntoSinceTheShoveBegan) {
  // A B's two pushers set out to shove a body facing north out of the B's slot (north: one robot
  // would do, the column takes both). Meanwhile an A is pushed into its slot just south of it,
  // where the column's tail would line up. The tail leaves the column rather than drive into the
  // A, which stays in its slot, and the body comes out. (The tail went on to its place and
  // shoved the A out of its slot.)
  const Vec2 b_slot{2.5, 6.6};
  const Vec2 a_slot{2.5, 5.3};
  std::vector<coord::Command> commands;
  auto backend = start_shove_beside_an_a(
      {{10.0, 10.0}, b_slot, {5.0, 5.3}, a_slot, {{10.0, 6.3}, {10.0, 6.9}}}, commands);
  int a_built = -1;
  for (int step = 1; step <= 50; ++step) {
    testing::tell_crashed(*backend, commands);
    backend->act(commands, nullptr);
    if (a_built < 0 && backend->tasks_done()[3]) a_built = step;
  }
  const WorldSnapshot end = backend->snapshot();
  ASSERT_GT(a_built, 0) << "the A did not get into its slot";
  EXPECT_TRUE(backend->tasks_done()[3]) << "the A was shoved out of its slot";
  EXPECT_LT(distance(a_slot, end.blocks[1].pose), 0.1);
  EXPECT_GT(end.robots[0].pose.y, b_slot.y + 0.4 + 0.25) << "the body is still in the B's slot";
}

TEST(Box2dCrash, ShovingColumnWaitsForAnIdleRobotInItsPlaceInsteadOfDrivingItIntoABuiltBlock) {
  // A body facing north in a B's slot, an A built just beside where the column's head lines up,
  // and an idle robot standing in that place. The head comes up to the idle robot and waits for
  // it to keep clear; the A stays in its slot and the body is shoved out. (The head drove the idle
  // robot into the A and knocked it out of its slot, for good: its push was done.)
  WorldModel world = open_world();
  const Vec2 b_at{8.0, 6.6};
  const Vec2 b_slot{2.5, 6.6};
  add_block(world, kBlockB, b_at, b_slot);
  const double radius = world.robot_kinds[0].radius;
  const double a_half = world.block_kinds[kBlockA].half_extent.x;
  const Vec2 place{b_slot.x, b_slot.y + 2.0 * radius + 0.02};  // the head's, above the body
  const Vec2 a_slot{place.x - radius - a_half - 0.03, place.y};
  add_block(world, kBlockA, a_slot, a_slot);
  add_robot(world, Pose2{b_slot.x, b_slot.y, std::numbers::pi / 2});
  add_robot(world, Pose2{3.5, place.y + 0.3, std::numbers::pi});
  add_robot(world, Pose2{3.5, place.y + 0.9, std::numbers::pi});
  add_robot(world, Pose2{place.x, place.y, 0.0});  // idle
  const coord::Mission mission = testing::find_and_push_mission(world);
  auto backend = make_box2d_backend(world, mission, 12);
  backend->crash(0);
  std::vector<coord::Command> commands = {coord::Command{}, push_command(1, 2, 0, 0, b_at),
                                          push_command(1, 2, 1, 0, b_at), coord::Command{}};
  ASSERT_TRUE(backend->tasks_done()[3]) << "the A is not in its slot to begin with";
  for (int step = 1; step <= 40; ++step) {
    testing::tell_crashed(*backend, commands);
    backend->act(commands, nullptr);
  }
  const WorldSnapshot end = backend->snapshot();
  EXPECT_TRUE(backend->tasks_done()[3]) << "the A was knocked out of its slot";
  EXPECT_LT(distance(a_slot, end.blocks[1].pose), 0.05);
  EXPECT_LT(end.robots[0].pose.y, b_slot.y - 0.4 - radius) << "the body is still in the B's slot";
}

TEST(Box2dCrash, BlockWhoseSlotAShovingColumnStandsInWaitsTillTheShoveIsDone) {
  // A body facing north in a B's slot; the B's coalition, coming from afar, shoves it south, its
  // column lining up north of it, where an A's slot is. The A, close to its slot, waits until the
  // shove is done, then is placed. (Built in first, in step 10, it took the column's places and
  // the body was never cleared. Seen in 0.3/1/70: the A pusher's body between the A and B2, in
  // B2's slot, the column's places in B1's slot, B1 built a second before the column lined up.)
  const Vec2 b_slot{2.5, 6.6};
  const double radius = testing::pioneer().radius;
  const Vec2 a_slot{b_slot.x, b_slot.y + 2.0 * radius + 0.4};  // over the column's places
  std::vector<coord::Command> commands;
  auto backend = start_shove_beside_an_a(
      {{8.0, 6.6}, b_slot, {4.6, 7.45}, a_slot, {{9.0, 4.6}, {9.0, 4.0}}, 0.9}, commands);
  for (int step = 1; step <= 60; ++step) {
    testing::tell_crashed(*backend, commands);
    backend->act(commands, nullptr);
  }
  const WorldSnapshot end = backend->snapshot();
  EXPECT_LT(end.robots[0].pose.y, b_slot.y - 0.4 - radius) << "the body is still in the B's slot";
  EXPECT_TRUE(backend->tasks_done()[3]) << "the A was not placed";
}

}  // namespace
}  // namespace cobuild::physics
