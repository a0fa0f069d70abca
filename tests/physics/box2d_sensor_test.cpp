// Sonar ring and blob finder of the box2d backend, read through snapshots.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "box2d_test_world.hpp"

namespace cobuild::physics {
namespace {

using testing::add_block;
using testing::add_robot;
using testing::open_world;

// Expected echo of one transducer on the wall x = 0: the nearest of its cone's rays, cast from
// the body's rim.
double expected_wall_range(const RobotKind& kind, Pose2 pose, double bearing) {
  const double heading = pose.theta + bearing;
  const double mount_x = pose.x + kind.radius * std::cos(heading);
  double nearest = 1e9;
  const int rays = kind.sonar.rays_per_cone;
  for (int i = 0; i < rays; ++i) {
    const double a = heading + kind.sonar.cone * (static_cast<double>(i) / (rays - 1) - 0.5);
    if (std::cos(a) < 0.0) nearest = std::min(nearest, mount_x / -std::cos(a));
  }
  return nearest;
}

TEST(Box2dSonar, RangeToWallAtKnownDistanceWithinNoiseBound) {
  WorldModel world = open_world(10.0, 10.0);
  world.sites[0].area = Rect{{8.0, 8.0}, {1.0, 1.0}};  // away from the robot: it stays put
  const Pose2 pose{2.0, 5.0, std::numbers::pi};        // facing the wall x = 0, 2 m away
  add_robot(world, pose);
  const coord::Mission mission;
  auto backend = make_box2d_backend(world, mission, 11);
  const RobotKind& kind = world.robot_kinds[0];
  const double bound = 4.0 * kind.sonar.noise_stddev + 1e-3;  // 4 sigma, float geometry
  int hits = 0;
  int readings = 0;
  for (int step = 0; step < 25; ++step) {
    backend->act(std::vector<coord::Command>(1), nullptr);
    const RobotSnapshot robot = backend->snapshot().robots[0];
    ASSERT_EQ(robot.sonar.size(), 16u);
    for (const SonarReading& reading : robot.sonar) {
      if (std::abs(reading.angle) > 0.6) continue;  // the +-10 and +-30 degree transducers
      ++readings;
      if (!reading.hit) continue;  // a dropout
      ++hits;
      EXPECT_NEAR(reading.range, expected_wall_range(kind, robot.pose, reading.angle), bound)
          << "bearing " << reading.angle;
    }
  }
  EXPECT_EQ(readings, 100);
  EXPECT_GE(hits, 90);  // dropouts are 2 %
}

TEST(Box2dSonar, NoEchoBeyondMaxRange) {
  WorldModel world = open_world(20.0, 20.0);
  add_robot(world, Pose2{10.0, 10.0, 0.0});  // 10 m from every wall, max range 5 m
  auto backend = make_box2d_backend(world, coord::Mission{}, 3);
  backend->act(std::vector<coord::Command>(1), nullptr);
  const WorldSnapshot snapshot = backend->snapshot();
  for (const SonarReading& reading : snapshot.robots[0].sonar) {
    EXPECT_FALSE(reading.hit);
    EXPECT_DOUBLE_EQ(reading.range, world.robot_kinds[0].sonar.max_range);
  }
}

std::vector<BlobDetection> blobs_seen(const WorldModel& world) {
  auto backend = make_box2d_backend(world, coord::Mission{}, 5);
  backend->act(std::vector<coord::Command>(world.robots.size()), nullptr);
  return backend->snapshot().robots[0].blobs;
}

TEST(Box2dBlobFinder, SeesBlockInsideFieldOfViewAndRange) {
  WorldModel world = open_world();
  add_robot(world, Pose2{5.0, 6.0, 0.0});
  add_block(world, kBlockB, Vec2{8.0, 6.5}, Vec2{1.0, 6.0});
  const auto blobs = blobs_seen(world);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_EQ(blobs[0].channel, 1);  // gray
  // Centre column left of the image centre (the block is slightly to the left).
  EXPECT_LT(blobs[0].center, world.robot_kinds[0].camera.image_width / 2);
  EXPECT_LT(blobs[0].left, blobs[0].right);
  // Range to the near face: 8 - 0.4 - (5 + 0.25) along the line of sight, roughly.
  EXPECT_NEAR(blobs[0].range, 2.37, 0.3);
  EXPECT_NEAR(blobs[0].bearing, std::atan2(0.5, 2.75), 0.05);
}

TEST(Box2dBlobFinder, DoesNotSeeBlockBehindOccluder) {
  WorldModel world = open_world();
  add_robot(world, Pose2{5.0, 6.0, 0.0});
  add_block(world, kBlockA, Vec2{9.0, 6.0}, Vec2{1.0, 6.0});
  world.obstacles.push_back(Rect{{7.0, 6.0}, {0.2, 1.0}});  // a wall between them
  EXPECT_TRUE(blobs_seen(world).empty());
}

TEST(Box2dBlobFinder, DoesNotSeeBlockOutsideFieldOfViewOrRange) {
  WorldModel world = open_world();
  add_robot(world, Pose2{5.0, 6.0, 0.0});
  add_block(world, kBlockA, Vec2{5.0, 9.0}, Vec2{1.0, 6.0});   // 90 degrees to the left
  add_block(world, kBlockC, Vec2{3.0, 6.0}, Vec2{1.0, 4.0});   // behind
  add_block(world, kBlockB, Vec2{12.5, 6.0}, Vec2{1.0, 8.0});  // 7 m ahead, range 6 m
  EXPECT_TRUE(blobs_seen(world).empty());
}

TEST(Box2dBlobFinder, RobotsAreChannelThreeAndOccludeBlocks) {
  WorldModel world = open_world();
  add_robot(world, Pose2{5.0, 6.0, 0.0});
  add_robot(world, Pose2{6.5, 6.0, 0.0});  // right in front of the camera
  add_block(world, kBlockA, Vec2{9.0, 6.0}, Vec2{1.0, 6.0});
  const auto blobs = blobs_seen(world);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_EQ(blobs[0].channel, kRobotBlobChannel);
}

}  // namespace
}  // namespace cobuild::physics
