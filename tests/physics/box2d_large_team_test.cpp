// Teams beyond 64 robots in the box2d world (issue 21): the sets of robots the behaviours keep by
// id (crashed robots a block's route goes around, partners standing at a block) hold any id, so
// robots with ids past 64 behave as the first 64 do.
#include <gtest/gtest.h>

#include <cmath>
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

constexpr int kTeam = 100;

// A 40 m x 12 m world whose site is on the left; robots are added in id order, the idle ones on
// a grid far to the right (x >= 19 m) until robot `first_active`, then `active` at their poses,
// then idle ones again up to kTeam robots.
WorldModel large_team_world(int first_active, const std::vector<Pose2>& active) {
  WorldModel world = open_world(40.0, 12.0);
  int idle = 0;
  const auto add_idle = [&] {
    add_robot(world, Pose2{19.0 + 1.2 * (idle % 16), 1.5 + 1.5 * (idle / 16), std::numbers::pi});
    ++idle;
  };
  while (static_cast<int>(world.robots.size()) < first_active)
    add_idle();
  for (const Pose2& pose : active)
    add_robot(world, pose);
  while (static_cast<int>(world.robots.size()) < kTeam)
    add_idle();
  return world;
}

TEST(Box2dLargeTeam, BlockRouteGoesAroundACrashedRobotWithAnIdPast64) {
  // Box2dCrash's lone pusher and its A, with a body at 46 degrees to the push between walls (it
  // can neither be shoved nor pushed through), in a team of 100: the crashed robot is robot 70,
  // the pusher robot 71. The pusher takes the A around the body instead of pressing against it.
  const Vec2 block{10.0, 6.0};
  const Vec2 slot{2.5, 6.0};
  const double half = open_world().block_kinds[kBlockA].half_extent.x;
  const double radius = open_world().robot_kinds[0].radius;
  const Pose2 dead{block.x + half + radius + 0.01, block.y, std::numbers::pi + 0.8};
  const int dead_id = 70;
  WorldModel world = large_team_world(dead_id, {dead, Pose2{12.0, block.y, std::numbers::pi}});
  for (double side : {-1.0, 1.0})
    world.obstacles.push_back(Rect{{dead.x + 0.1, block.y + side * 0.65}, {0.2, 0.1}});
  add_block(world, kBlockA, block, slot);
  const coord::Mission mission = testing::find_and_push_mission(world);
  auto backend = make_box2d_backend(world, mission, 5);
  backend->crash(dead_id);
  std::vector<coord::Command> commands(kTeam);
  commands[dead_id + 1] = push_command(1, 1, 0, 0, block);
  for (int step = 0; step < 90; ++step) {
    testing::relay(*backend, mission, commands);
    backend->act(commands, nullptr);
  }
  const WorldSnapshot end = backend->snapshot();
  const double closer =
      distance(slot, Pose2{block.x, block.y, 0}) - distance(slot, end.blocks[0].pose);
  EXPECT_GT(closer, 4.0);
  EXPECT_LT(distance(dead, end.robots[dead_id].pose), 0.15) << "the body was pushed along";
}

TEST(Box2dLargeTeam, PusherGoesAroundAPartnerWithAnIdPast64WaitingOnTheNextLane) {
  // Box2dApproach's B, whose leader waits on the upper lane behind it while its partner comes
  // from the upper left to the lower lane, in a team of 100: the leader is robot 80, the partner
  // robot 81. The way along the face passes between the leader and the block, where there is no
  // room: the partner plans around the standing leader, and the push begins by step 11 (planned
  // through the gap, it jams there and goes round the block's far end).
  const Vec2 block{10.0, 6.0};
  const Vec2 slot{2.5, 6.0};
  const double waiting_x = block.x + open_world().block_kinds[kBlockB].half_extent.x +
                           open_world().robot_kinds[0].radius + 0.3;
  const int leader = 80;
  WorldModel world = large_team_world(leader, {Pose2{waiting_x, block.y + 0.28, std::numbers::pi},
                                               Pose2{block.x + 0.2, block.y + 1.4, 0.0}});
  add_block(world, kBlockB, block, slot);
  const coord::Mission mission = testing::find_and_push_mission(world);
  auto backend = make_box2d_backend(world, mission, 3);
  std::vector<coord::Command> commands(kTeam);
  for (int rank = 0; rank < 2; ++rank)
    commands[leader + rank] = push_command(1, 2, rank, 0, block);
  int moved = -1;
  for (int step = 1; step <= 40 && moved < 0; ++step) {
    testing::relay(*backend, mission, commands);
    backend->act(commands, nullptr);
    if (distance(block, backend->snapshot().blocks[0].pose) >= 0.3) moved = step;
  }
  ASSERT_GT(moved, 0) << "the push never began";
  EXPECT_LE(moved, 11);
}

}  // namespace
}  // namespace cobuild::physics
