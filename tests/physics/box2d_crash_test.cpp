// A crashed robot in the box2d world (issue 3, "A crashed robot stops dead and stays as an
// obstacle"): it stops where it dies, its unpowered wheels roll along its heading against the
// gearboxes' back-drive force and its tyres grip sideways, and the pushers deal with its body on
// their lanes: they shove it off, push their block through it, or take the block around it.
// Bodies in the way of the build order (slots still to be built, blocks that wait):
// box2d_crash_site_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

#include "box2d_test_world.hpp"

namespace cobuild::physics {
namespace {

using testing::add_block;
using testing::add_robot;
using testing::distance;
using testing::open_world;
using testing::push_command;

struct LonePush {
  Pose2 dead_start;
  Pose2 dead_end;
  Pose2 pusher_end;
  double block_closer = 0.0;  // m the A came closer to its slot
  Vec2 block_start;
  Pose2 block_end;
};

// An A (one robot moves it) with its slot 7.5 m to the left, a robot crashed behind its pushed
// face at `dead_heading`, and one live robot 2 m behind that pushing the A for `steps` steps.
// `hemmed_in`: two short walls beside the body leave it no room to be shoved off the lane.
LonePush lone_push_past_crashed_robot(double dead_heading, int steps, bool hemmed_in = false) {
  WorldModel world = open_world();
  const Vec2 block{10.0, 6.0};
  const Vec2 slot{2.5, 6.0};
  add_block(world, kBlockA, block, slot);
  const double half = world.block_kinds[kBlockA].half_extent.x;
  const double radius = world.robot_kinds[0].radius;
  const Pose2 dead{block.x + half + radius + 0.01, block.y, dead_heading};
  if (hemmed_in) {
    for (double side : {-1.0, 1.0})
      world.obstacles.push_back(Rect{{dead.x + 0.1, block.y + side * 0.65}, {0.2, 0.1}});
  }
  add_robot(world, dead);
  add_robot(world, Pose2{12.0, block.y, std::numbers::pi});
  const WorldSnapshot end = testing::push_past_crashed_robot(world, 1, block, 5, steps)->snapshot();
  LonePush out;
  out.dead_start = dead;
  out.dead_end = end.robots[0].pose;
  out.pusher_end = end.robots[1].pose;
  out.block_start = block;
  out.block_end = end.blocks[0].pose;
  out.block_closer =
      distance(slot, Pose2{block.x, block.y, 0}) - distance(slot, end.blocks[0].pose);
  return out;
}

TEST(Box2dCrash, CrashedRobotStopsDeadAndStaysWhereItDiedWhenNobodyTouchesIt) {
  WorldModel world = open_world();
  add_robot(world, Pose2{8.0, 6.0, 0.0});
  add_block(world, kBlockA, Vec2{12.0, 9.0}, Vec2{2.5, 9.0});
  const coord::Mission mission = testing::find_and_push_mission(world);
  auto backend = make_box2d_backend(world, mission, 3);
  // Driving towards the block at speed, then the crash.
  std::vector<coord::Command> commands = {push_command(1, 1, 0, 0, Vec2{12.0, 9.0})};
  for (int step = 0; step < 2; ++step) {
    testing::tell_crashed(*backend, commands);
    backend->act(commands, nullptr);
  }
  const Pose2 at_crash = backend->snapshot().robots[0].pose;
  ASSERT_GT(distance(Pose2{8.0, 6.0, 0.0}, at_crash), 0.3) << "the robot never drove";
  backend->crash(0);
  for (int step = 0; step < 10; ++step) {
    testing::tell_crashed(*backend, commands);
    backend->act(commands, nullptr);
  }
  EXPECT_LT(distance(at_crash, backend->snapshot().robots[0].pose), 0.005);
  EXPECT_FALSE(backend->snapshot().robots[0].alive);
}

TEST(Box2dCrash, LonePusherRollsACrashedRobotAlongItsHeadingOffTheLaneAndPushesTheBlock) {
  // Crashed sideways to the push (heading along the pushed face): one robot cannot drag it
  // against its tyres, but rolls it along its own heading off the lane, then pushes the A.
  const LonePush push = lone_push_past_crashed_robot(std::numbers::pi / 2, 60);
  const double radius = open_world().robot_kinds[0].radius;
  EXPECT_GT(std::abs(push.dead_end.y - push.dead_start.y), 2.0 * radius)
      << "the crashed robot is still on the lane";
  EXPECT_GT(push.block_closer, 2.0);
}

TEST(Box2dCrash, LonePusherPushesTheBlockThroughACrashedRobotFacingIt) {
  // Crashed facing the block, it can only roll towards it or away: too heavy sideways for one
  // robot and with no room for a shove, the pusher pushes the A through the dead robot's body.
  const LonePush push = lone_push_past_crashed_robot(std::numbers::pi, 60);
  EXPECT_GT(push.block_closer, 2.0);
  // The body went along, still between the pusher and the block.
  EXPECT_LT(push.dead_end.x, push.dead_start.x - 1.5);
  EXPECT_GT(push.dead_end.x, push.block_end.x);
  EXPECT_LT(push.dead_end.x, push.pusher_end.x);
}

TEST(Box2dCrash, LonePusherPushesTheBlockThroughACrashedRobotLyingAskew) {
  // Crashed 20 degrees askew of the push: its wheels still roll under the push's share along its
  // heading (its gearboxes give way at 16 N / cos 20 deg, its tyres would need 60 N / sin 20 deg),
  // so one robot pushes the A through it as through a body facing the block.
  const LonePush push = lone_push_past_crashed_robot(std::numbers::pi + 0.35, 60);
  EXPECT_GT(push.block_closer, 2.0);
  EXPECT_LT(push.dead_end.x, push.dead_start.x - 1.5) << "the body did not go along";
}

TEST(Box2dCrash, LonePusherTakesTheBlockAroundACrashedRobotItCanNeitherShoveNorPushThrough) {
  // Crashed behind the A at 46 degrees to the push: rolling it takes 16 N / cos 46 deg, which with
  // the A's friction is more than one robot's drive, and walls beside it leave no room to shove
  // it off the lane. The pusher takes the A around the body instead of pressing against it.
  const LonePush push = lone_push_past_crashed_robot(std::numbers::pi + 0.8, 90, true);
  EXPECT_GT(push.block_closer, 4.0);
  EXPECT_LT(distance(push.dead_start, push.dead_end), 0.15) << "the body was pushed along";
}

TEST(Box2dCrash, CrashedRobotIsNotShovedOffOneLaneOntoAnotherBlocksRunIn) {
  // A robot crashed in the upper pusher's lane of a B about to enter the site. Shoved up, the
  // short way off these lanes, it would land on the straight run in of the B beside, still to
  // come: the coalition shoves it down instead, clear of both.
  WorldModel world = open_world();
  const Vec2 block{4.6, 5.2};
  const Vec2 slot{2.5, 5.2};
  add_block(world, kBlockB, block, slot);
  const Vec2 next_slot{2.5, 6.6};
  add_block(world, kBlockB, Vec2{9.0, 6.6}, next_slot);
  const BlockKindSpec& spec = world.block_kinds[kBlockB];
  const double radius = world.robot_kinds[0].radius;
  const Pose2 dead{block.x + spec.half_extent.x + radius + 0.02, block.y + 0.28, std::numbers::pi};
  add_robot(world, dead);
  add_robot(world, Pose2{7.0, 4.9, std::numbers::pi});
  add_robot(world, Pose2{7.0, 5.5, std::numbers::pi});
  const WorldSnapshot end = testing::push_past_crashed_robot(world, 2, block, 12, 60)->snapshot();
  const Pose2 body = end.robots[0].pose;
  // The next B's run in: from its slot out to 3 m from it (the site's edge and the run-up), as
  // wide as two pushers side by side, plus the body and a margin.
  const double run_half_width = (2.0 * radius + 0.06) / 2.0 + 2.0 * radius + 0.08;
  const bool on_next_run = body.x > next_slot.x && body.x < next_slot.x + 3.0 &&
                           std::abs(body.y - next_slot.y) < run_half_width;
  EXPECT_FALSE(on_next_run) << "body at (" << body.x << ", " << body.y << ")";
  EXPECT_GT(distance(dead, body), 0.3) << "the body was not shoved";
  EXPECT_LT(distance(slot, end.blocks[0].pose), 1.0) << "the block did not get in";
}

// A B (block 0) at (8, 6) with its slot 5.5 m to the left, a robot (0) crashed at `dead_heading`
// on the B's upper pusher lane just behind it, and the B's two pushers (1, 2) 2.5 m behind.
struct BodyBehindB {
  WorldModel world = open_world();
  Vec2 block{8.0, 6.0};
  Pose2 dead;
};
BodyBehindB body_behind_b(double dead_heading) {
  BodyBehindB t;
  add_block(t.world, kBlockB, t.block, Vec2{2.5, 6.0});
  const BlockKindSpec& spec = t.world.block_kinds[kBlockB];
  const double radius = t.world.robot_kinds[0].radius;
  t.dead = Pose2{t.block.x + spec.half_extent.x + radius + 0.02, t.block.y + 0.28, dead_heading};
  add_robot(t.world, t.dead);
  add_robot(t.world, Pose2{10.5, 5.7, std::numbers::pi});
  add_robot(t.world, Pose2{10.5, 6.3, std::numbers::pi});
  return t;
}

TEST(Box2dCrash, CoalitionBackAtAShoveItLeftLongAgoDoesNotGiveItUpAtOnce) {
  // The B's coalition sets out to shove a body off its lane, is released after 2 steps (the
  // auction gave the task to nobody for a while) and given the task again 30 steps later. The
  // shove's stall clock ran only while someone worked at it: the coalition shoves the body off.
  // (The clock had run on meanwhile, so the shove was given up as stalled the moment the
  // coalition came back, and the body was left on the lane for another 40 s.)
  BodyBehindB t = body_behind_b(std::numbers::pi / 2);
  const coord::Mission mission = testing::find_and_push_mission(t.world);
  auto backend = make_box2d_backend(t.world, mission, 14);
  backend->crash(0);
  std::vector<coord::Command> idle(3);
  std::vector<coord::Command> push = {coord::Command{}, push_command(1, 2, 0, 0, t.block),
                                      push_command(1, 2, 1, 0, t.block)};
  for (int step = 0; step < 2; ++step) {
    testing::tell_crashed(*backend, push);
    backend->act(push, nullptr);
  }
  for (int step = 0; step < 30; ++step) {
    testing::tell_crashed(*backend, idle);
    backend->act(idle, nullptr);
  }
  const Pose2 body_then = backend->snapshot().robots[0].pose;
  ASSERT_LT(distance(t.dead, body_then), 0.1) << "the body was shoved before the break";
  for (int step = 0; step < 20; ++step) {
    testing::tell_crashed(*backend, push);
    backend->act(push, nullptr);
  }
  const Pose2 body_end = backend->snapshot().robots[0].pose;
  EXPECT_GT(body_end.y - body_then.y, 0.4)
      << "the body was not shoved off the lane, up: (" << body_end.x << ", " << body_end.y << ")";
}

TEST(Box2dCrash, CrashedRobotIsNeverShovedIntoAnotherBlock) {
  // A robot crashed in the upper pusher's lane of a B, with an A right above it: the short way
  // off the lanes would drive the body into the A and shove that out of place too. The coalition
  // takes another way (here none: it goes around), and the A stays where it is.
  BodyBehindB t = body_behind_b(std::numbers::pi);
  const double radius = t.world.robot_kinds[0].radius;
  const double a_half = t.world.block_kinds[kBlockA].half_extent.y;
  const Vec2 above{t.dead.x, t.dead.y + radius + a_half + 0.01};
  add_block(t.world, kBlockA, above, Vec2{2.5, 7.2});
  const WorldSnapshot end =
      testing::push_past_crashed_robot(t.world, 2, t.block, 14, 40)->snapshot();
  EXPECT_LT(distance(above, end.blocks[1].pose), 0.05) << "the A was shoved";
}

TEST(Box2dCrash, CrashedRobotThatRollsOffItsShoveLineIsNotShovedIntoABuiltBlock) {
  // A robot crashed in the upper pusher's lane of a B, 30 degrees off north: shoved up (the short
  // way off the lanes, clear of the A built above and to the right) it rolls along its heading
  // and drifts right, towards that A. The coalition chooses its way again before the body runs
  // into the A, which stays in its slot. (Shoved on up the line first chosen, the body pushed the
  // A 0.25 m, out of its slot.)
  BodyBehindB t = body_behind_b(1.05);
  const Vec2 built{9.2, 7.2};
  add_block(t.world, kBlockA, built, built);
  // The pushers' agents know the A built (its find and push, tasks 2 and 3, completed).
  const auto backend = testing::push_past_crashed_robot(t.world, 2, t.block, 14, 40, {2, 3});
  const WorldSnapshot end = backend->snapshot();
  EXPECT_LT(distance(built, end.blocks[1].pose), 0.05) << "the A was shoved";
  EXPECT_TRUE(backend->tasks_done()[3]) << "the A is no longer in its slot";
  EXPECT_GT(distance(Vec2{2.5, 6.0}, Pose2{t.block.x, t.block.y, 0.0}) -
                distance(Vec2{2.5, 6.0}, end.blocks[0].pose),
            4.0)
      << "the B was not pushed on";
}

// A block (0) at (9, 6) of `kind`, pushed by its coalition from 2 m behind towards its slot 6.5 m
// to the left, with a robot (0) crashed at `dead_heading` 0.07 m ahead of the face it is pushed
// towards, `dead_dy` off the block's centre line. With `corridor`, two walls beside the body
// leave a corridor 2.2 m wide (y 4.9-7.1): room for one robot beside the body, not for two in a
// column. Returns the backend after `steps` steps.
std::unique_ptr<WorldBackend> body_ahead_of_block(int kind, double dead_heading, double dead_dy,
                                                  bool corridor, int steps) {
  WorldModel world = open_world();
  const Vec2 block{9.0, 6.0};
  add_block(world, kind, block, Vec2{2.5, 6.0});
  const BlockKindSpec& spec = world.block_kinds[kind];
  const double radius = world.robot_kinds[0].radius;
  if (corridor) {
    for (double side : {-1.0, 1.0})
      world.obstacles.push_back(Rect{{block.x - 0.8, block.y + side * 1.4}, {0.6, 0.3}});
  }
  add_robot(world,
            Pose2{block.x - spec.half_extent.x - radius - 0.07, block.y + dead_dy, dead_heading});
  const int pushers = spec.robots_needed;
  for (int i = 0; i < pushers; ++i)
    add_robot(world, Pose2{11.0, block.y + 0.6 * (i - (pushers - 1) / 2.0), std::numbers::pi});
  return testing::push_past_crashed_robot(world, pushers, block, 23, steps);
}

TEST(Box2dCrash, OneRobotShovesACrashedRobotOffTheRouteWhereTheColumnHasNoRoomForTwo) {
  // A B's two pushers and a body facing north in a corridor ahead of the B: its wheels roll it
  // north and south, so one robot can shove it. The column is only as long as the shove needs and
  // there is room for; the other pusher waits at the block. The body comes off the B's route and
  // the B goes by. (With the whole coalition in the column there was room for no way, and the B
  // was pushed into the body until it stalled.)
  const auto backend = body_ahead_of_block(kBlockB, std::numbers::pi / 2, 0.0, true, 60);
  const WorldSnapshot end = backend->snapshot();
  EXPECT_GT(std::abs(end.robots[0].pose.y - 6.0), 0.4 + 0.25) << "the body is on the B's route";
  EXPECT_LT(end.blocks[0].pose.x, 9.0 - 3.0) << "the B did not get past the body";
}

TEST(Box2dCrash, CrashedRobotWhoseWheelsWouldRollItIntoTheBlockIsShovedTheOtherWay) {
  // As above, but the body faces south-east, a little south of the B's centre line. Shoved south
  // (the short way off the route) by the one robot there is room for, its wheels would roll it
  // into the B it lies against, and one robot cannot make its tyres skid along the B's face: it
  // is shoved north, where it rolls away from the B. (Shoved south, it stayed pinned against the
  // B until the shove was given up.)
  const auto backend = body_ahead_of_block(kBlockB, -0.65, -0.1, true, 60);
  const WorldSnapshot end = backend->snapshot();
  EXPECT_GT(end.robots[0].pose.y, 6.0 + 0.4 + 0.25) << "the body is not north of the B's route";
  EXPECT_LT(end.blocks[0].pose.x, 9.0 - 3.0) << "the B did not get past the body";
}

// An A with its slot 8.5 m to the left, a robot crashed on its straight run at 7.5 m, out in the
// open, and one live robot pushing it for 90 steps; its agent tells it of the crash from
// `news_from` on (-1: never). Returns the least distance between the block's centre and the body
// (m), and the snapshot at the end.
std::pair<double, WorldSnapshot> push_towards_crashed_robot(const Pose2& dead, int news_from) {
  WorldModel world = open_world();
  const Vec2 block{11.0, 6.0};
  const Vec2 slot{2.5, 6.0};
  add_block(world, kBlockA, block, slot);
  add_robot(world, dead);
  add_robot(world, Pose2{13.0, 6.0, std::numbers::pi});
  const coord::Mission mission = testing::find_and_push_mission(world);
  auto backend = make_box2d_backend(world, mission, 9);
  backend->crash(0);
  std::vector<coord::Command> commands = {coord::Command{}, push_command(1, 1, 0, 0, block)};
  double closest = 1e9;
  for (int step = 0; step < 90; ++step) {
    if (news_from >= 0 && step >= news_from) testing::tell_crashed(*backend, commands);
    backend->act(commands, nullptr);
    closest = std::min(closest, distance(dead, backend->snapshot().blocks[0].pose));
  }
  return {closest, backend->snapshot()};
}

TEST(Box2dCrash, BlockRouteGoesAroundACrashedRobotOutInTheOpen) {
  // Told of the crash at once: the block is pushed around the body (a detour leg), not into it,
  // and the body stays where it died.
  const Pose2 dead{7.5, 6.0, std::numbers::pi / 2};
  const auto [closest, end] = push_towards_crashed_robot(dead, 0);
  EXPECT_LT(distance(dead, end.robots[0].pose), 0.05) << "the body was pushed along";
  EXPECT_GT(closest, 0.8) << "the block ran into the body";
  EXPECT_LT(end.blocks[0].pose.x, dead.x - 1.0) << "the block did not get past the body";
}

TEST(Box2dCrash, PusherDoesNotRouteAroundACrashItHasNotHeardOf) {
  // Information hygiene: the same crash, but the pusher's agent never tells it (no silence heard).
  // Its camera sees a robot standing there, which is no sign of a crash: the block's route goes
  // straight, and the block meets the body. Told late (step 4, the block on its way), it plans
  // around the body from then on.
  const Pose2 dead{7.5, 6.0, std::numbers::pi / 2};
  EXPECT_LT(push_towards_crashed_robot(dead, -1).first, 0.8)
      << "the pusher avoided a crash nobody told it of";
  EXPECT_GT(push_towards_crashed_robot(dead, 4).first, 0.8)
      << "the pusher did not route around the crash once told of it";
}
}  // namespace
}  // namespace cobuild::physics
