// The [radio] table and --radio-model: every key read and checked, today's scenes unchanged, the
// models reach a run (counted, seeded) and sweeps take the model as a --grid key.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cobuild/sim/invariants.hpp"
#include "cobuild/sim/run.hpp"
#include "scene_test_util.hpp"
#include "support/command.hpp"

namespace cobuild::sim {
namespace {

using scene_test::expect_scene_error;
using scene_test::kValidScene;
using scene_test::line_containing;
using scene_test::replaced;

std::string with_radio(const std::string& keys) {
  return replaced(kValidScene, "[radio]\nloss = 0.1", "[radio]\nloss = 0.1\n" + keys);
}

TEST(RadioScene, EveryKeyIsRead) {
  const Scene scene = parse_scene(
      with_radio("model = \"gilbert_elliott\"\nburst_length = 7.5\nburst_scope = \"receiver\"\n"
                 "range = 4.0\nrange_limited = true\nmax_delay = 3\nduplicate = 0.25\n"
                 "reorder = 0.5"),
      "radio.toml");
  EXPECT_EQ(scene.radio.model, RadioModel::gilbert_elliott);
  EXPECT_EQ(scene.radio.loss, 0.1);
  EXPECT_EQ(scene.radio.burst_length, 7.5);
  EXPECT_EQ(scene.radio.burst_scope, BurstScope::receiver);
  EXPECT_EQ(scene.radio.range, 4.0);
  EXPECT_TRUE(scene.radio.range_limited);
  EXPECT_EQ(scene.radio.max_delay, 3);
  EXPECT_EQ(scene.radio.duplicate, 0.25);
  EXPECT_EQ(scene.radio.reorder, 0.5);
  const RunConfig config = default_config(scene);
  EXPECT_EQ(config.radio.model, RadioModel::gilbert_elliott);
  EXPECT_EQ(config.loss, 0.1);
}

TEST(RadioScene, DefaultsAreTodaysIndependentLoss) {
  const Scene scene = parse_scene(kValidScene, "radio.toml");
  EXPECT_EQ(scene.radio.model, RadioModel::independent);
  EXPECT_EQ(scene.radio.max_delay, 1);
  EXPECT_EQ(scene.radio.duplicate, 0.0);
  EXPECT_EQ(scene.radio.reorder, 0.0);
}

TEST(RadioScene, BadValuesNameTheFieldAndWhatWasExpected) {
  scene_test::expect_bad_lines(
      with_radio, "radio",
      {
          {"model = \"bursty\"", "expected \"independent\", \"gilbert_elliott\" or \"distance\""},
          {"model = 3", "expected a string"},
          {"burst_length = 0.5", "expected a number in [1, 100000]"},
          {"burst_scope = \"pair\"", "expected \"link\" or \"receiver\""},
          {"range = 0.0", "expected a number in (0, 1000000]"},
          {"max_delay = 0", "expected an integer in 1..1000"},
          {"duplicate = 1.5", "expected a number in [0, 1]"},
          {"reorder = -0.1", "expected a number in [0, 1]"},
      });
  const std::string typo = with_radio("burst = 5");
  expect_scene_error(typo, line_containing(typo, "burst = 5"), "radio.burst", {"unknown"});
}

TEST(RadioScene, NamingTheIndependentModelChangesNothing) {
  const Scene plain = parse_scene(kValidScene, "a.toml");
  const Scene named = parse_scene(with_radio("model = \"independent\""), "a.toml");
  RunConfig config = default_config(plain);
  config.loss = 0.3;
  EXPECT_EQ(run_mission(plain, config).trace_hash, run_mission(named, config).trace_hash);
}

Scene construction() {
  return load_scene(std::string(COBUILD_SOURCE_DIR) + "/scenes/construction.toml");
}

TEST(RadioRun, BurstyLossHasTheMeanLossAskedAndIsSeeded) {
  Scene scene = construction();
  scene.radio.model = RadioModel::gilbert_elliott;
  RunConfig config = default_config(scene);
  config.loss = 0.3;
  config.failures = 0;
  config.max_steps = 200;
  const RunMetrics a = run_mission(scene, config);
  EXPECT_EQ(a.trace_hash, run_mission(scene, config).trace_hash);
  EXPECT_GT(a.receptions, 1000);
  EXPECT_NEAR(static_cast<double>(a.lost) / static_cast<double>(a.receptions), 0.3, 0.05);
  config.radio.model = RadioModel::independent;
  EXPECT_NE(a.trace_hash, run_mission(scene, config).trace_hash);
}

TEST(RadioRun, ImpairmentsAreCountedInTheRunsMetrics) {
  Scene scene = construction();
  RunConfig config = default_config(scene);
  config.radio.max_delay = 3;
  config.radio.duplicate = 0.2;
  config.radio.reorder = 0.5;
  config.loss = 0.1;
  config.failures = 0;
  const RunMetrics m = run_mission(scene, config);
  EXPECT_GT(m.delayed, 0);
  EXPECT_GT(m.duplicated, 0);
  EXPECT_GT(m.reordered, 0);
  EXPECT_NEAR(static_cast<double>(m.duplicated) / static_cast<double>(m.receptions - m.lost), 0.2,
              0.05);
  EXPECT_TRUE(m.violations.empty())
      << m.violations.front().invariant << ": " << m.violations.front().what;
}

using test::run_cobuild;

// Torture found members following a crashed leader, and robots in two coalitions, one step past
// their bounds under delay at 85-90 % loss: the bounds allow for one step in flight, a delayed
// (or duplicated) sync, update or query reply arrives later. The two bounds grow with the
// medium's extra age (crashed_leader three times: a sync and a query's round trip).
TEST(RadioInvariants, BoundsAllowForTheOldestDelivery) {
  const coord::AgentParams params;
  const InvariantBounds plain = invariant_bounds(params);
  EXPECT_EQ(oldest_delivery(1, 0.0), 1);
  EXPECT_EQ(oldest_delivery(4, 0.0), 4);
  EXPECT_EQ(oldest_delivery(4, 0.1), 8);
  EXPECT_EQ(oldest_delivery(1, 0.1), 2);
  const InvariantBounds same = invariant_bounds(params, 1);
  EXPECT_EQ(same.two_coalitions, plain.two_coalitions);
  EXPECT_EQ(same.crashed_leader, plain.crashed_leader);
  const InvariantBounds late = invariant_bounds(params, 4);
  EXPECT_EQ(late.two_coalitions, plain.two_coalitions + 3);
  EXPECT_EQ(late.crashed_leader, plain.crashed_leader + 9);
  EXPECT_EQ(late.two_leaders, plain.two_leaders);
}

const std::string kSmall = std::string(COBUILD_SOURCE_DIR) + "/scenes/small.toml";

TEST(RadioCli, RadioModelFlagSelectsTheModel) {
  if (test::cobuild_binary().empty()) GTEST_SKIP() << "COBUILD_BIN not set";
  const test::CommandResult flag =
      run_cobuild("run " + kSmall + " --radio-model gilbert_elliott --loss 0.3 --json");
  EXPECT_EQ(flag.code, 0) << flag.output;
  EXPECT_NE(flag.output.find("\"radio\":{\"model\":\"gilbert_elliott\""), std::string::npos)
      << flag.output;
  const test::CommandResult set =
      run_cobuild("run " + kSmall + " --set radio.model=gilbert_elliott --loss 0.3 --json");
  EXPECT_EQ(set.output, flag.output);
  const test::CommandResult summary =
      run_cobuild("run " + kSmall + " --set radio.max_delay=3 --quiet");
  EXPECT_NE(summary.output.find("radio        delay 1..3 steps"), std::string::npos)
      << summary.output;
}

TEST(RadioCli, BadRadioModelNamesTheFlag) {
  if (test::cobuild_binary().empty()) GTEST_SKIP() << "COBUILD_BIN not set";
  const test::CommandResult r = run_cobuild("run " + kSmall + " --radio-model bursty");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(r.output,
            "cobuild run: error: --radio-model: expected independent, gilbert_elliott or "
            "distance, got 'bursty'\n");
}

TEST(RadioCli, SweepsTakeTheModelAsAGridKey) {
  if (test::cobuild_binary().empty()) GTEST_SKIP() << "COBUILD_BIN not set";
  const std::filesystem::path out =
      std::filesystem::path(COBUILD_BINARY_DIR) / "radio_cli_test" / "grid";
  std::filesystem::remove_all(out);
  const test::CommandResult r =
      run_cobuild("sweep " + kSmall +
                  " --grid radio.model=independent,gilbert_elliott --loss 0.2 --runs 2"
                  " --quiet --out " +
                  out.string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("radio.model=gilbert_elliott"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace cobuild::sim
