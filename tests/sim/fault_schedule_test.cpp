// Fault schedules beyond "K robots at one step" (docs/faults.md): waves, spread crash steps,
// given crashes, crashes aimed at leaders and auctioneers; today's schedule unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "cobuild/sim/faults.hpp"
#include "cobuild/sim/run.hpp"
#include "scene_test_util.hpp"
#include "support/command.hpp"

namespace cobuild::sim {
namespace {

using scene_test::expect_scene_error;
using scene_test::kValidScene;
using scene_test::line_containing;
using scene_test::replaced;

// Every (step, robot) crash of a schedule over `steps`, with everyone idle.
std::vector<std::pair<int, coord::RobotId>> play(const FaultParams& faults, int robots,
                                                 std::uint64_t seed, int steps = 300,
                                                 std::span<const coord::AgentState> agents = {}) {
  FaultInjector injector(faults, robots, seed);
  std::vector<coord::AgentState> idle(static_cast<std::size_t>(robots));
  if (agents.empty()) agents = idle;
  std::unique_ptr<bool[]> alive(new bool[static_cast<std::size_t>(robots)]);
  std::fill(alive.get(), alive.get() + robots, true);
  std::vector<std::pair<int, coord::RobotId>> out;
  for (int step = 1; step <= steps; ++step) {
    for (const coord::RobotId r :
         injector.crashes_at(step, agents, {alive.get(), static_cast<std::size_t>(robots)})) {
      out.emplace_back(step, r);
      alive[static_cast<std::size_t>(r)] = false;
    }
  }
  return out;
}

TEST(FaultSchedule, TodaysScheduleIsThePickerAtTheFailStep) {
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    FaultParams faults;
    faults.failures = 2;
    faults.fail_step = 25;
    std::vector<std::pair<int, coord::RobotId>> expected;
    for (const coord::RobotId r : pick_crashes(seed, 9, 2))
      expected.emplace_back(25, r);
    EXPECT_EQ(play(faults, 9, seed), expected) << "seed " << seed;
  }
}

TEST(FaultSchedule, WavesCrashDistinctRobotsAtTheirSteps) {
  FaultParams faults;
  faults.failures = 2;
  faults.fail_step = 20;
  faults.waves = 3;
  faults.wave_interval = 15;
  const auto crashes = play(faults, 9, 4);
  ASSERT_EQ(crashes.size(), 6u);
  std::set<coord::RobotId> robots;
  for (std::size_t i = 0; i < crashes.size(); ++i) {
    EXPECT_EQ(crashes[i].first, 20 + 15 * static_cast<int>(i / 2));
    robots.insert(crashes[i].second);
  }
  EXPECT_EQ(robots.size(), 6u);
  // The first wave crashes the robots a single wave would.
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const auto waves = play(faults, 9, seed);
    EXPECT_EQ((std::vector<coord::RobotId>{waves[0].second, waves[1].second}),
              pick_crashes(seed, 9, 2))
        << "seed " << seed;
  }
}

TEST(FaultSchedule, SpreadCrashStepsCoverTheWindowUniformly) {
  FaultParams faults;
  faults.failures = 1;
  faults.fail_step = 10;
  faults.spread = 4;
  std::map<int, int> steps;
  const int seeds = 2000;
  for (int seed = 0; seed < seeds; ++seed) {
    const auto crashes = play(faults, 5, static_cast<std::uint64_t>(seed));
    ASSERT_EQ(crashes.size(), 1u);
    ++steps[crashes[0].first];
  }
  ASSERT_EQ(steps.size(), 5u);
  for (const auto& [step, count] : steps) {
    EXPECT_GE(step, 10);
    EXPECT_LE(step, 14);
    EXPECT_NEAR(count, seeds / 5, 80) << "step " << step;
  }
}

TEST(FaultSchedule, GivenCrashesHappenAtTheirStepsAndARobotCrashesOnce) {
  FaultParams faults;
  faults.crashes = {{40, 2}, {7, 0}, {40, 2}};
  const auto crashes = play(faults, 4, 1);
  EXPECT_EQ(crashes, (std::vector<std::pair<int, coord::RobotId>>{{7, 0}, {40, 2}}));
}

std::vector<coord::AgentState> roles(std::initializer_list<coord::Role> list) {
  std::vector<coord::AgentState> agents;
  for (const coord::Role role : list) {
    coord::AgentState agent;
    agent.role = role;
    agents.push_back(agent);
  }
  return agents;
}

TEST(FaultSchedule, AimedCrashesHitLeadersAndAuctioneers) {
  using coord::Role;
  const auto agents =
      roles({Role::idle, Role::leader, Role::member, Role::auctioneer, Role::leader, Role::member});
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    FaultParams faults;
    faults.failures = 1;
    faults.fail_step = 3;
    faults.target = FaultTarget::leaders;
    const auto leaders = play(faults, 6, seed, 10, agents);
    ASSERT_EQ(leaders.size(), 1u);
    EXPECT_TRUE(leaders[0].second == 1 || leaders[0].second == 4) << leaders[0].second;
    faults.target = FaultTarget::auctioneers;
    EXPECT_EQ(play(faults, 6, seed, 10, agents),
              (std::vector<std::pair<int, coord::RobotId>>{{3, 3}}));
  }
}

TEST(FaultSchedule, AimedCrashesFallBackToAnyLiveRobotAndCountWhatTheyHit) {
  using coord::Role;
  const auto agents = roles({Role::idle, Role::leader, Role::member});
  FaultParams faults;
  faults.failures = 3;
  faults.fail_step = 5;
  faults.target = FaultTarget::leaders;
  FaultInjector injector(faults, 3, 9);
  const bool alive[3] = {true, true, true};
  const auto crashes = injector.crashes_at(5, agents, alive);
  ASSERT_EQ(crashes.size(), 3u);
  EXPECT_EQ(crashes[0], 1);  // the one leader first
  EXPECT_EQ(injector.aimed(), 1);
  EXPECT_EQ(std::set<coord::RobotId>(crashes.begin(), crashes.end()).size(), 3u);
}

TEST(FaultSchedule, GivenCrashWithoutRobotIsAimedByTheTarget) {
  using coord::Role;
  const auto agents = roles({Role::idle, Role::idle, Role::leader});
  FaultParams faults;
  faults.target = FaultTarget::leaders;
  faults.crashes = {{12, coord::kNone}};
  EXPECT_EQ(play(faults, 3, 2, 20, agents), (std::vector<std::pair<int, coord::RobotId>>{{12, 2}}));
}

TEST(FaultSchedule, SchedulesAreDeterminedByTheSeed) {
  FaultParams faults;
  faults.failures = 1;
  faults.waves = 3;
  faults.wave_interval = 7;
  faults.spread = 5;
  int differ = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    EXPECT_EQ(play(faults, 8, seed), play(faults, 8, seed));
    differ += play(faults, 8, seed) != play(faults, 8, seed + 50) ? 1 : 0;
  }
  EXPECT_GT(differ, 15);
}

TEST(FaultSchedule, TooManyCrashesAreRefused) {
  FaultParams faults;
  faults.failures = 2;
  faults.waves = 2;
  faults.crashes = {{3, 0}};
  EXPECT_EQ(scheduled_crashes(faults), 5);
  EXPECT_THROW(FaultInjector(faults, 4, 1), std::invalid_argument);
}

TEST(FaultSchedule, LastCrashStepCoversWavesSpreadAndGivenCrashes) {
  FaultParams faults;
  faults.failures = 1;
  faults.fail_step = 10;
  faults.waves = 3;
  faults.wave_interval = 20;
  faults.spread = 4;
  EXPECT_EQ(last_crash_step(faults), 54);
  faults.crashes = {{90, 1}};
  EXPECT_EQ(last_crash_step(faults), 90);
  EXPECT_EQ(last_crash_step(FaultParams{}), 0);
}

std::string with_faults(const std::string& keys) {
  return replaced(kValidScene, "[faults]\nfailures = 1\nfail_step = 25",
                  "[faults]\nfailures = 1\nfail_step = 25\n" + keys);
}

TEST(FaultScene, EveryKeyIsRead) {
  const Scene scene =
      parse_scene(with_faults("target = \"leaders\"\nwaves = 2\nwave_interval = 10\nspread = 3\n"
                              "crash = [{step = 30}]"),
                  "faults.toml");
  EXPECT_EQ(scene.faults.target, FaultTarget::leaders);
  EXPECT_EQ(scene.faults.waves, 2);
  EXPECT_EQ(scene.faults.wave_interval, 10);
  EXPECT_EQ(scene.faults.spread, 3);
  ASSERT_EQ(scene.faults.crashes.size(), 1u);
  EXPECT_EQ(scene.faults.crashes[0].step, 30);
  EXPECT_EQ(scene.faults.crashes[0].robot, coord::kNone);
  const RunConfig config = default_config(scene);
  EXPECT_EQ(config.faults.waves, 2);
}

TEST(FaultScene, BadValuesNameTheFieldAndWhatWasExpected) {
  scene_test::expect_bad_lines(
      with_faults, "faults",
      {
          {"target = \"boss\"", "expected \"random\", \"leaders\" or \"auctioneers\""},
          {"waves = 0", "expected an integer in 1..3"},
          {"wave_interval = 0", "expected an integer in 1..100000"},
          {"spread = -1", "expected an integer in 0..100000"},
      });
  const std::string robot = with_faults("crash = [{step = 3, robot = 7}]");
  expect_scene_error(robot, line_containing(robot, "robot = 7"), "faults.crash[0].robot",
                     {"expected an integer in 0..2"});
  const std::string twice = with_faults("crash = [{step = 3, robot = 1}, {step = 4, robot = 1}]");
  expect_scene_error(twice, line_containing(twice, "robot = 1"), "faults.crash[1].robot",
                     {"given twice"});
  const std::string many = replaced(with_faults("waves = 2"), "failures = 1", "failures = 2");
  expect_scene_error(many, line_containing(many, "waves = 2"), "faults.waves",
                     {"crashes 4 robots", "at most the team's 3"});
  const std::string more = with_faults("crash = [{step = 3}, {step = 4}, {step = 5}]");
  expect_scene_error(more, line_containing(more, "crash ="), "faults.crash", {"crashes 4 robots"});
}

TEST(FaultRun, CrashesAimedAtLeadersHitLeaders) {
  const Scene scene = load_scene(std::string(COBUILD_SOURCE_DIR) + "/scenes/construction.toml");
  int aimed = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    RunConfig config = default_config(scene);
    config.seed = seed;
    config.failures = 1;
    config.faults.target = FaultTarget::leaders;
    const RunMetrics m = run_mission(scene, config);
    ASSERT_EQ(m.crashed.size(), 1u);
    EXPECT_EQ(m.failed_leader, m.aimed_crashes == 1) << "seed " << seed;
    aimed += m.aimed_crashes;
    EXPECT_TRUE(m.violations.empty()) << m.violations.front().what;
  }
  EXPECT_GE(aimed, 8);  // at step 25 a leader nearly always exists
}

TEST(FaultRun, WavesAndGivenCrashesReachTheRun) {
  const Scene scene = load_scene(std::string(COBUILD_SOURCE_DIR) + "/scenes/construction.toml");
  RunConfig config = default_config(scene);
  config.failures = 1;
  config.fail_step = 10;
  config.faults.waves = 2;
  config.faults.wave_interval = 30;
  config.faults.crashes = {{60, coord::kNone}};
  config.faults.target = FaultTarget::auctioneers;
  std::vector<std::string> trace;
  const RunMetrics m = run_mission(scene, config, nullptr, &trace);
  EXPECT_EQ(m.crashed.size(), 3u);
  std::vector<std::string> crash_lines;
  for (const std::string& line : trace) {
    if (line.find(" crashes as ") != std::string::npos) crash_lines.push_back(line);
  }
  ASSERT_EQ(crash_lines.size(), 3u);
  EXPECT_EQ(crash_lines[0].rfind("10 robot", 0), 0u) << crash_lines[0];
  EXPECT_EQ(crash_lines[1].rfind("40 robot", 0), 0u) << crash_lines[1];
  EXPECT_EQ(crash_lines[2].rfind("60 robot", 0), 0u) << crash_lines[2];
}

TEST(FaultCli, ASchedulePastTheRunOrTheTeamIsAUsageError) {
  if (test::cobuild_binary().empty()) GTEST_SKIP() << "COBUILD_BIN not set";
  const std::string small = std::string(COBUILD_SOURCE_DIR) + "/scenes/small.toml";
  const test::CommandResult late = test::run_cobuild(
      "run " + small + " --failures 1 --set faults.waves=2 --set faults.wave_interval=90");
  EXPECT_EQ(late.code, 2) << late.output;
  EXPECT_NE(late.output.find("crashes robots up to step 115"), std::string::npos) << late.output;
  const test::CommandResult many =
      test::run_cobuild("run " + small + " --failures 2 --set faults.waves=2");
  EXPECT_EQ(many.code, 2) << many.output;
  EXPECT_NE(many.output.find("--failures: the fault schedule crashes 4 robots"), std::string::npos)
      << many.output;
  const test::CommandResult aimed = test::run_cobuild(
      "run " + small +
      " --failures 1 --set faults.target=leaders --set faults.fail_step=30 --json");
  EXPECT_EQ(aimed.code, 0) << aimed.output;
  EXPECT_NE(aimed.output.find("\"faults\":{\"target\":\"leaders\""), std::string::npos)
      << aimed.output;
}

}  // namespace
}  // namespace cobuild::sim
