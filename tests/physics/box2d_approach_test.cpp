// The way to the block: pushers coming to their lanes past partners already waiting there, and
// robots driving past blocks built into the site.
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

// Robots 0..n-1 of `world` a synchronised coalition (rank = id) on push task 1 (block 0). The
// first step at whose end the block has moved `moved` m, or -1 within `steps` steps. `radio`
// may take away from the commands what the radio lost.
int first_step_block_moved(
    const WorldModel& world, double moved, int steps,
    const std::function<void(std::vector<coord::Command>&)>& radio = nullptr) {
  const coord::Mission mission = testing::find_and_push_mission(world);
  auto backend = make_box2d_backend(world, mission, 3);
  const Vec2 start = world.objects[0].region.center;
  const int pushers = static_cast<int>(world.robots.size());
  std::vector<coord::Command> commands;
  for (int rank = 0; rank < pushers; ++rank) {
    commands.push_back(push_command(1, pushers, rank, 0, start));
  }
  for (int step = 1; step <= steps; ++step) {
    testing::relay(*backend, mission, commands);
    if (radio) radio(commands);
    backend->act(commands, nullptr);
    if (distance(start, backend->snapshot().blocks[0].pose) >= moved) return step;
  }
  return -1;
}

// Adds a `kind` block at `block`, its slot to the left (x = 2.5 m), and returns the x of the
// waiting line behind its right face, where its pushers wait (m).
double add_block_pushed_left(WorldModel& world, int kind, Vec2 block) {
  add_block(world, kind, block, Vec2{2.5, block.y});
  const BlockKindSpec& spec = world.block_kinds[kind];
  return block.x + spec.half_extent.x + world.robot_kinds[0].radius + 0.3;
}

TEST(Box2dApproach, PusherComingToItsLaneGoesAroundThePartnerWaitingOnTheNextLane) {
  // A B's leader waits at its pose on the upper lane behind the block; its partner comes from
  // the upper left to the lower lane. The way along the face passes between the leader and the
  // block, where there is no room: the partner plans around the leader, and the leader closes up
  // to the block to let it pass behind. (Planned through the gap, it jammed there and went round
  // the block's far end: the push began in step 15, not 9.)
  WorldModel world = open_world();
  const Vec2 block{10.0, 6.0};
  const double waiting_x = add_block_pushed_left(world, kBlockB, block);
  add_robot(world, Pose2{waiting_x, block.y + 0.28, std::numbers::pi});  // leader, rank 0
  add_robot(world, Pose2{block.x + 0.2, block.y + 1.4, 0.0});            // rank 1
  const int moved = first_step_block_moved(world, 0.3, 40);
  ASSERT_GT(moved, 0) << "the push never began";
  EXPECT_LE(moved, 11);
}

TEST(Box2dApproach, MiddlePusherOfALongBlockGetsInBetweenPartnersWaitingAgainstAWall) {
  // A C (three pushers side by side) lies with its waiting line 0.56 m from the arena's east
  // wall, its two side pushers already there. The middle one, coming from below, can pass
  // neither between the lower partner and the block nor between that partner and the wall: the
  // partners wait up against the block while it comes in behind them. (Without that it pushed
  // into the lower partner, jammed and backed off until it squeezed through: the push began in
  // step 23, not 12. In the construction scene it lost 55 s that way, in 0.4/2/15.)
  WorldModel world = open_world(13.0);
  const Vec2 block{11.15, 6.0};
  const double waiting_x = add_block_pushed_left(world, kBlockC, block);
  add_robot(world, Pose2{block.x, block.y - 1.6, 0.0});                  // rank 0, the middle
  add_robot(world, Pose2{waiting_x, block.y + 0.56, std::numbers::pi});  // rank 1
  add_robot(world, Pose2{waiting_x, block.y - 0.56, std::numbers::pi});  // rank 2
  const int moved = first_step_block_moved(world, 0.3, 60);
  ASSERT_GT(moved, 0) << "the push never began";
  EXPECT_LE(moved, 16);
}

TEST(Box2dApproach, PartnersOnTheirWayToEachOthersLanesTradeThemInsteadOfJammingHeadOn) {
  // A B's two pushers each stand on the other's lane behind the block, between it and the
  // arena's east wall, with no room to pass each other. Once jammed head on they trade lanes
  // and push. (Without the trade they jammed, backed off and met again: the push began in step
  // 34, not 7. In the construction scene two B pushers did so for 70 s, in 0.1/1/97.)
  WorldModel world = open_world(11.45);
  const Vec2 block{10.0, 6.0};
  const double waiting_x = add_block_pushed_left(world, kBlockB, block);
  add_robot(world, Pose2{waiting_x, block.y - 0.28, std::numbers::pi});  // rank 0, on rank 1's lane
  add_robot(world, Pose2{waiting_x, block.y + 0.28, std::numbers::pi});  // rank 1, on rank 0's
  const int moved = first_step_block_moved(world, 0.3, 60);
  ASSERT_GT(moved, 0) << "the push never began";
  EXPECT_LE(moved, 15);
}

TEST(Box2dApproach, LanesTradedByTheLeaderReachTheMemberOnlyByItsSynchronisation) {
  // The same jam, but the radio loses every formation the leader sends: the leader trades the
  // lanes in its own formation, the member never hears of it and keeps heading for its old lane,
  // where the leader now stays. No body learns a trade but by message.
  WorldModel world = open_world(11.45);
  const Vec2 block{10.0, 6.0};
  const double waiting_x = add_block_pushed_left(world, kBlockB, block);
  add_robot(world, Pose2{waiting_x, block.y - 0.28, std::numbers::pi});
  add_robot(world, Pose2{waiting_x, block.y + 0.28, std::numbers::pi});
  const auto formations_lost = [](std::vector<coord::Command>& commands) {
    commands[1].formation = coord::Formation{};
  };
  const int moved = first_step_block_moved(world, 0.3, 15, formations_lost);
  EXPECT_EQ(moved, -1) << "the member took a trade it never heard of";
}

TEST(Box2dApproach, TheLeaderTradesTheLanesOfTwoMembersWhoseNewsSaysOneJammed) {
  // A C's leader waits on its lane at the upper end, between the block and the arena's east
  // wall; its two members stand on each other's lanes below it (the middle and the lower end),
  // with no way past each other. The leader, waiting and never jammed itself, trades their lanes
  // once a member's news says it jammed. When the radio loses that part of the news, no trade is
  // made and they stay jammed.
  WorldModel world = open_world(11.45);
  const Vec2 block{10.0, 6.0};
  const double waiting_x = add_block_pushed_left(world, kBlockC, block);
  add_robot(world, Pose2{waiting_x, block.y + 0.56, std::numbers::pi});  // rank 0, its own lane
  add_robot(world, Pose2{waiting_x, block.y - 0.56, std::numbers::pi});  // rank 1, on rank 2's
  add_robot(world, Pose2{waiting_x, block.y, std::numbers::pi});         // rank 2, on rank 1's
  const auto jams_lost = [](std::vector<coord::Command>& commands) {
    for (coord::PartnerNews& news : commands[0].partners)
      news.status.jammed = false;
  };
  const int heard = first_step_block_moved(world, 0.3, 30);
  const int lost = first_step_block_moved(world, 0.3, 30, jams_lost);
  ASSERT_GT(heard, 0) << "the push never began";
  EXPECT_TRUE(lost == -1 || lost > heard + 5) << "heard " << heard << ", lost " << lost;
}

TEST(Box2dApproach, RobotOnItsWayToItsBlockDrivesAroundABlockBuiltIntoTheSite) {
  // An A rests in its slot between a robot and the block it is to push. The robot has not seen
  // the built A when it plans its way, but its agent knows the team built it there (the push is
  // completed in its model): the way goes around it and the A stays in its slot. (Planned through
  // it, the robot's sonar avoidance turned it too late: it shoved the A 0.32 m, out of its slot for
  // 12 of the 15 steps.)
  WorldModel world = open_world();
  const Vec2 slot{2.5, 6.0};
  const Vec2 other{4.1, 6.0};
  add_block(world, kBlockA, slot, slot);             // A0, built
  add_block(world, kBlockA, other, Vec2{8.0, 6.0});  // A1, pushed away from the site
  add_robot(world, Pose2{1.3, 6.4, -1.0});
  const coord::Mission mission = testing::find_and_push_mission(world);
  auto backend = make_box2d_backend(world, mission, 6);
  std::vector<coord::Command> commands = {push_command(3, 1, 0, 1, other)};
  commands[0].completed = {0, 1};  // find and push of A0
  for (int step = 1; step <= 15; ++step) {
    backend->act(commands, nullptr);
    EXPECT_LT(distance(slot, backend->snapshot().blocks[0].pose), 0.03)
        << "the built A was knocked, step " << step;
    EXPECT_TRUE(backend->tasks_done()[1]) << "the built A is no longer placed, step " << step;
  }
  EXPECT_GT(distance(other, backend->snapshot().blocks[1].pose), 2.0) << "A1 was not pushed";
}

}  // namespace
}  // namespace cobuild::physics
