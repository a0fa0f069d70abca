// Deterministic repetition of the box2d backend: the same world, seed and commands give the same
// snapshots bit for bit; the seed does change sensor noise and block placement.
#include <gtest/gtest.h>

#include <cstring>

#include "box2d_test_world.hpp"

namespace cobuild::physics {
namespace {

using testing::add_block;
using testing::add_robot;
using testing::open_world;

std::uint64_t mix(std::uint64_t h, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i)
    h = (h ^ bytes[i]) * 0x100000001B3ull;  // FNV-1a
  return h;
}
std::uint64_t mix(std::uint64_t h, double v) {
  return mix(h, &v, sizeof v);
}
std::uint64_t mix(std::uint64_t h, int v) {
  return mix(h, &v, sizeof v);
}

std::uint64_t snapshot_hash(std::uint64_t h, const WorldSnapshot& s) {
  h = mix(h, s.time);
  for (const RobotSnapshot& r : s.robots) {
    h = mix(mix(mix(h, r.pose.x), r.pose.y), r.pose.theta);
    h = mix(mix(h, static_cast<int>(r.task_state)), r.task);
    for (const SonarReading& reading : r.sonar)
      h = mix(h, reading.range);
    for (const BlobDetection& b : r.blobs)
      h = mix(mix(mix(h, b.center), b.range), b.channel);
  }
  for (const BlockSnapshot& b : s.blocks)
    h = mix(mix(mix(h, b.pose.x), b.pose.y), b.pose.theta);
  return h;
}

class HashingSink final : public SubstepSink {
 public:
  double sample_period() const override { return 0.1; }
  void on_substep(const WorldSnapshot& snapshot) override {
    hash = snapshot_hash(hash, snapshot);
    ++samples;
  }
  std::uint64_t hash = 0xCBF29CE484222325ull;
  int samples = 0;
};

// A scripted run: robot 0 searches for the A, robots 1 and 2 push the B, robot 3 wanders off
// idle; block starts are drawn from regions, so the seed moves them.
std::uint64_t scripted_run(std::uint64_t seed, int* samples = nullptr) {
  WorldModel world = open_world();
  add_robot(world, Pose2{6.0, 3.0, 0.0});
  add_robot(world, Pose2{12.0, 5.5, 3.14});
  add_robot(world, Pose2{12.0, 6.5, 3.14});
  add_robot(world, Pose2{6.0, 9.0, 0.0});
  add_block(world, kBlockA, Vec2{12.0, 2.5}, Vec2{1.0, 5.0});
  add_block(world, kBlockB, Vec2{9.0, 6.0}, Vec2{1.0, 7.0});
  world.objects[0].region.half_extent = Vec2{1.5, 1.0};
  world.objects[1].region.half_extent = Vec2{0.5, 0.5};
  const coord::Mission mission = testing::find_and_push_mission(world);
  auto backend = make_box2d_backend(world, mission, seed);
  HashingSink sink;
  std::vector<coord::Command> commands(4);
  commands[0].task = 0;  // find A
  commands[1] = testing::push_command(3, 2, 0, 1, Vec2{9.0, 6.0});
  commands[2] = testing::push_command(3, 2, 1, 1, Vec2{9.0, 6.0});
  std::uint64_t hash = sink.hash;
  for (int step = 0; step < 20; ++step) {
    for (int robot = 0; robot < 4; ++robot) {
      const coord::BodyReport report = backend->sense(robot, step);
      hash = mix(mix(mix(hash, report.pose.x), report.pose.y), static_cast<int>(report.task_state));
      for (const coord::TaskEstimate& e : report.estimates)
        hash = mix(mix(hash, e.reach), e.work);
    }
    commands[1].push_enabled = commands[2].push_enabled = step >= 3;
    if (step == 10) backend->crash(3);
    backend->act(commands, &sink);
  }
  if (samples != nullptr) *samples = sink.samples;
  return snapshot_hash(mix(hash, &sink.hash, sizeof sink.hash), backend->snapshot());
}

TEST(Box2dDeterminism, SameSeedSameSnapshotsOnEveryRepetition) {
  int samples = 0;
  const std::uint64_t first = scripted_run(42, &samples);
  EXPECT_EQ(samples, 200);  // 20 steps of 1 s sampled every 0.1 s
  for (int repetition = 0; repetition < 3; ++repetition)
    EXPECT_EQ(scripted_run(42), first);
}

TEST(Box2dDeterminism, OtherSeedOtherRun) {
  EXPECT_NE(scripted_run(42), scripted_run(43));
}

}  // namespace
}  // namespace cobuild::physics
