// The range-limited radio (issue 21): robots beyond the range do not hear a message at all, and
// the medium finds those within it through a uniform grid. The grid finds exactly the robots a
// test of every robot finds, so deliveries and random draws are the same either way.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cobuild/coord/random.hpp"
#include "cobuild/sim/medium.hpp"
#include "cobuild/sim/neighbour_grid.hpp"
#include "cobuild/sim/run.hpp"
#include "cobuild/sim/scene.hpp"

namespace cobuild::sim {
namespace {

std::vector<coord::RobotId> brute_force(const std::vector<coord::Pose2>& poses,
                                        coord::RobotId centre, double reach) {
  std::vector<coord::RobotId> ids;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (in_reach(poses[static_cast<std::size_t>(centre)], poses[i], reach))
      ids.push_back(static_cast<coord::RobotId>(i));
  }
  return ids;
}

void expect_grid_finds_every_robot_in_reach(const std::vector<coord::Pose2>& poses, double reach) {
  NeighbourGrid grid;
  grid.build(poses, reach);
  std::vector<coord::RobotId> found;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    grid.within(static_cast<coord::RobotId>(i), found);
    ASSERT_EQ(found, brute_force(poses, static_cast<coord::RobotId>(i), reach))
        << "robot " << i << " of " << poses.size() << ", reach " << reach;
  }
}

std::vector<coord::Pose2> random_poses(coord::Rng& rng, int robots, double width, double height) {
  std::vector<coord::Pose2> poses;
  for (int i = 0; i < robots; ++i)
    poses.push_back({rng.uniform(0.0, width), rng.uniform(0.0, height), 0.0});
  return poses;
}

TEST(NeighbourGrid, InReachAgreesWithHypotAtTheEdgeOfTheReach) {
  // Pairs around the reach, a few ulps either side of it included: the squared-distance test
  // answers as hypot does.
  coord::Rng rng(7);
  for (int i = 0; i < 20000; ++i) {
    const double reach = rng.uniform(0.01, 50.0);
    const double angle = rng.uniform(0.0, 6.283185307179586);
    double length = reach * rng.uniform(0.999999, 1.000001);
    if (i % 4 == 0) length = reach;
    for (int ulps = 0; ulps < i % 5; ++ulps)
      length = std::nextafter(length, i % 2 == 0 ? 0.0 : 1e300);
    const coord::Pose2 a{rng.uniform(-100.0, 100.0), rng.uniform(-100.0, 100.0), 0.0};
    const coord::Pose2 b{a.x + length * std::cos(angle), a.y + length * std::sin(angle), 0.0};
    ASSERT_EQ(in_reach(a, b, reach), std::hypot(a.x - b.x, a.y - b.y) <= reach)
        << "pair " << i << ", reach " << reach;
  }
  EXPECT_TRUE(in_reach({0.0, 0.0, 0.0}, {3.0, 4.0, 0.0}, 5.0));
  EXPECT_FALSE(in_reach({0.0, 0.0, 0.0}, {3.0, 4.0, 0.0}, std::nextafter(5.0, 0.0)));
  EXPECT_FALSE(in_reach({0.0, 0.0, 0.0}, {1e200, 0.0, 0.0}, 5.0));
  EXPECT_FALSE(in_reach({0.0, 0.0, 0.0}, {std::nan(""), 0.0, 0.0}, 5.0));
}

TEST(NeighbourGrid, FindsExactlyTheRobotsInReachOnRandomPositions) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    coord::Rng rng(seed);
    for (const int robots : {1, 2, 17, 300}) {
      for (const double reach : {0.1, 0.7, 3.0, 10.0, 500.0}) {
        expect_grid_finds_every_robot_in_reach(random_poses(rng, robots, 60.0, 40.0), reach);
      }
    }
  }
}

TEST(NeighbourGrid, FindsRobotsOnCellBordersAndExactlyAtTheReach) {
  // A lattice a reach apart from the lowest robot: every robot on a cell border (at k reach),
  // its four neighbours exactly at the reach, the diagonal ones just beyond.
  // (Reaches and positions of a few binary digits: k reach is exact.)
  for (const double reach : {0.5, 1.0, 0.25, 2.5}) {
    std::vector<coord::Pose2> lattice;
    for (int y = 0; y < 8; ++y) {
      for (int x = 0; x < 8; ++x)
        lattice.push_back({3.0 + x * reach, -1.0 + y * reach, 0.0});
    }
    expect_grid_finds_every_robot_in_reach(lattice, reach);
    NeighbourGrid grid;
    grid.build(lattice, reach);
    std::vector<coord::RobotId> found;
    grid.within(9, found);  // (1, 1): its four lattice neighbours and itself
    EXPECT_EQ(found, (std::vector<coord::RobotId>{1, 8, 9, 10, 17})) << "reach " << reach;
  }
  // 3-4-5 triangles: exactly 5 m apart in floating point too.
  const std::vector<coord::Pose2> triangles = {{0, 0, 0},   {3, 4, 0}, {-3, 4, 0},      {3, -4, 0},
                                               {-3, -4, 0}, {5, 0, 0}, {0, 5.000001, 0}};
  expect_grid_finds_every_robot_in_reach(triangles, 5.0);
  NeighbourGrid grid;
  grid.build(triangles, 5.0);
  std::vector<coord::RobotId> found;
  grid.within(0, found);
  EXPECT_EQ(found, (std::vector<coord::RobotId>{0, 1, 2, 3, 4, 5}));
}

TEST(NeighbourGrid, AShortReachOverAWideTeamStillFindsEveryRobot) {
  // Cells of a millimetre over a kilometre would be 10^12: the grid coarsens, the reach test
  // stays exact.
  coord::Rng rng(5);
  const double reach = 0.0009765625;  // m, 2^-10: about a millimetre
  std::vector<coord::Pose2> poses = random_poses(rng, 200, 1000.0, 1000.0);
  poses[7] = {512.0, 256.0, 0.0};
  poses.push_back({512.0 + reach, 256.0, 0.0});  // robot 200, exactly the reach from 7
  expect_grid_finds_every_robot_in_reach(poses, reach);
  NeighbourGrid grid;
  grid.build(poses, reach);
  std::vector<coord::RobotId> found;
  grid.within(200, found);
  EXPECT_EQ(found, (std::vector<coord::RobotId>{7, 200}));
}

coord::Message broadcast(coord::RobotId sender, int tag) {
  coord::Message m;
  m.type = coord::MessageType::query;
  m.sender = sender;
  m.task = tag;
  return m;
}

TEST(RangeRadio, GridDeliveryEqualsTestingEveryRobotStepByStep) {
  // Two media on the same seed and traffic, one searching through the grid and one testing
  // every robot: the same receptions, inboxes and counters every step, with loss, delay,
  // duplicates, reordering, unicasts and dead robots drawing from their streams. Senders send
  // runs of messages, a step's first run from the previous step's last sender, as agents do.
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    constexpr int kRobots = 120;
    MediumImpairments impairments;
    impairments.max_delay = 3;
    impairments.duplicate = 0.2;
    impairments.reorder = 0.5;
    impairments.reach = 6.0;
    MediumImpairments brute = impairments;
    brute.search = ReachSearch::every_robot;
    Medium grid(kRobots, std::make_unique<IndependentLoss>(0.3), seed, impairments);
    Medium every(kRobots, std::make_unique<IndependentLoss>(0.3), seed, brute);
    coord::Rng rng(seed * 101);
    std::vector<coord::Pose2> poses = random_poses(rng, kRobots, 40.0, 30.0);
    bool alive[kRobots];
    auto sender = static_cast<coord::RobotId>(rng.below(kRobots));
    for (int step = 1; step <= 20; ++step) {
      std::vector<coord::Message> sent;
      for (int k = 0; k < 60; ++k) {
        if (k > 0 && k % 3 == 0) sender = static_cast<coord::RobotId>(rng.below(kRobots));
        coord::Message m = broadcast(sender, k);
        if (k % 5 == 0) m.receiver = static_cast<coord::RobotId>(rng.below(kRobots));
        sent.push_back(m);
      }
      grid.send(step, sent);
      every.send(step, sent);
      for (std::size_t i = 0; i < kRobots; ++i) {
        alive[i] = (static_cast<int>(i) + step) % 17 != 0;
        // Some on the grid's borders (multiples of the reach), the rest wandering.
        coord::Pose2& p = poses[i];
        if (i % 4 == 0) {
          p = {6.0 * static_cast<double>(rng.below(7)), 6.0 * static_cast<double>(rng.below(5)),
               0.0};
        } else {
          p = {std::clamp(p.x + rng.uniform(-1.0, 1.0), 0.0, 40.0),
               std::clamp(p.y + rng.uniform(-1.0, 1.0), 0.0, 30.0), 0.0};
        }
      }
      grid.deliver(step, alive, poses);
      every.deliver(step, alive, poses);
      ASSERT_EQ(grid.receptions().size(), every.receptions().size()) << "step " << step;
      for (std::size_t r = 0; r < grid.receptions().size(); ++r) {
        EXPECT_EQ(grid.receptions()[r].message, every.receptions()[r].message);
        EXPECT_EQ(grid.receptions()[r].receiver, every.receptions()[r].receiver);
        EXPECT_EQ(grid.receptions()[r].delivered, every.receptions()[r].delivered);
      }
      for (coord::RobotId i = 0; i < kRobots; ++i) {
        ASSERT_EQ(grid.inbox(i).size(), every.inbox(i).size());
        for (std::size_t k = 0; k < grid.inbox(i).size(); ++k)
          EXPECT_EQ(grid.inbox(i)[k].task, every.inbox(i)[k].task);
      }
      EXPECT_EQ(grid.last_step().lost, every.last_step().lost);
      EXPECT_EQ(grid.last_step().duplicated, every.last_step().duplicated);
      EXPECT_EQ(grid.last_step().reordered, every.last_step().reordered);
    }
    EXPECT_GT(grid.totals().receptions, 0);
    EXPECT_LT(grid.totals().receptions, 20L * 60 * (kRobots - 1) / 2) << "the reach limits";
  }
}

TEST(RangeRadio, ARobotBeyondTheRangeHearsNothingAndIsNoReception) {
  MediumImpairments impairments;
  impairments.reach = 5.0;
  Medium medium(4, std::make_unique<IndependentLoss>(0.0), 1, impairments);
  const std::vector<coord::Pose2> poses = {{0, 0, 0}, {3, 4, 0}, {5.01, 0, 0}, {1, 1, 0}};
  const bool alive[4] = {true, true, true, true};
  coord::Message to_far = broadcast(0, 2);
  to_far.receiver = 2;
  const coord::Message sent[] = {broadcast(0, 1), to_far};
  medium.send(1, sent);
  medium.deliver(2, alive, poses);
  EXPECT_EQ(medium.last_step().receptions, 2) << "robots 1 (exactly 5 m) and 3 only";
  EXPECT_EQ(medium.last_step().lost, 0);
  EXPECT_EQ(medium.inbox(1).size(), 1u);
  EXPECT_TRUE(medium.inbox(2).empty()) << "5.01 m away: neither the broadcast nor its unicast";
  EXPECT_EQ(medium.inbox(3).size(), 1u);
  // Without poses every robot hears, as without a range.
  medium.send(2, sent);
  medium.deliver(3, alive);
  EXPECT_EQ(medium.last_step().receptions, 4);
}

TEST(RangeRadio, ARangeBeyondTheArenaGivesTheGlobalRadiosTrace) {
  Scene scene = load_scene(std::string(COBUILD_SOURCE_DIR) + "/scenes/construction.toml");
  RunConfig config = default_config(scene);
  config.loss = 0.3;
  config.failures = 1;
  config.seed = 11;
  const RunMetrics global = run_mission(scene, config);
  config.radio.range_limited = true;
  config.radio.range = 100.0;  // the arena is 13 m x 10 m
  const RunMetrics limited = run_mission(scene, config);
  EXPECT_EQ(limited.trace_hash, global.trace_hash);
  config.radio.range = 3.0;
  const RunMetrics short_range = run_mission(scene, config);
  EXPECT_LT(short_range.receptions, global.receptions);
}

}  // namespace
}  // namespace cobuild::sim
