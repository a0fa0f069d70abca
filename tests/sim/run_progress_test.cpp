// Progress of a long `cobuild run` (issue 19, item 1): lines with the step, the rate and the time
// left once the run has taken longer than its quiet time, nothing for a short run.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>

#include "cobuild/sim/run.hpp"
#include "cobuild/sim/run_progress.hpp"
#include "cobuild/sim/scene.hpp"

namespace cobuild::sim {
namespace {

// A kinematic run of scenes/small.toml observed by a RunProgress whose clock moves `tick` s at
// every reading: what it printed.
std::string progress_of_run(double tick, double quiet_for_s, bool live) {
  const Scene scene = load_scene(std::string(COBUILD_SOURCE_DIR) + "/scenes/small.toml");
  RunConfig config = default_config(scene);
  config.max_steps = 40;
  config.loss = 1.0;  // nothing completes: all 40 steps run
  double now = 0.0;
  std::ostringstream out;
  ProgressOptions options;
  options.live = live;
  RunProgress progress(
      out, options, [&] { return now += tick; }, quiet_for_s);
  run_mission(scene, config, &progress);
  return out.str();
}

TEST(RunProgress, LongRunPrintsTheStepTheRateAndTheTimeLeft) {
  const std::string text = progress_of_run(1.0, 2.0, false);
  EXPECT_NE(text.find("run: step "), std::string::npos) << text;
  EXPECT_NE(text.find("/40 ("), std::string::npos) << text;
  EXPECT_NE(text.find("steps/s, ETA "), std::string::npos) << text;
  // A line every 5 s of a clock that moves 2 s a step (two readings): about 40 * 2 / 5 lines.
  const auto lines = std::count(text.begin(), text.end(), '\n');
  EXPECT_GE(lines, 10);
  EXPECT_LE(lines, 20);
}

TEST(RunProgress, ShortRunPrintsNothing) {
  EXPECT_EQ(progress_of_run(1e-3, 2.0, false), "");
}

TEST(RunProgress, OnATerminalOneLineIsRedrawnAndEndedOnce) {
  const std::string text = progress_of_run(1.0, 2.0, true);
  EXPECT_NE(text.find('\r'), std::string::npos);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1);
}

}  // namespace
}  // namespace cobuild::sim
