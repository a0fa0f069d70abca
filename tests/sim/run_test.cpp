// The run loop with the paper's mission built in code: determinism of the trace hash, faults,
// metrics bookkeeping, observers and sweeps that do not depend on the number of jobs.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "cobuild/sim/run.hpp"
#include "cobuild/sim/sweep.hpp"
#include "paper_scene.hpp"

namespace cobuild::sim {
namespace {

RunConfig config_with(double loss, int failures, std::uint64_t seed) {
  RunConfig config = default_config(testing::paper_scene());
  config.loss = loss;
  config.failures = failures;
  config.seed = seed;
  config.check_invariants = true;
  return config;
}

TEST(RunLoop, TraceHashIsTheSameOnEveryRepetition) {
  const Scene scene = testing::paper_scene();
  const RunConfig config = config_with(0.3, 1, 17);
  const RunMetrics a = run_mission(scene, config);
  const RunMetrics b = run_mission(scene, config);
  EXPECT_EQ(a.trace_hash, b.trace_hash);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.messages, b.messages);
  EXPECT_EQ(a.crashed, b.crashed);
}

TEST(RunLoop, FaultsCrashExactlyFailuresRobotsAtTheFailStep) {
  const Scene scene = testing::paper_scene();
  RunConfig config = config_with(0.0, 2, 5);
  config.fail_step = 3;
  std::vector<std::string> trace;
  const RunMetrics m = run_mission(scene, config, nullptr, &trace);
  ASSERT_EQ(m.crashed.size(), 2u);
  int crash_lines = 0;
  for (const std::string& line : trace) {
    if (line.find(" crashes as ") != std::string::npos) {
      ++crash_lines;
      EXPECT_EQ(line.rfind("3 robot", 0), 0u) << line;
    }
  }
  EXPECT_EQ(crash_lines, 2);
}

TEST(RunLoop, MediumCountersAddUp) {
  const RunMetrics m = run_mission(testing::paper_scene(), config_with(0.4, 0, 3));
  EXPECT_EQ(m.receptions, m.delivered + m.lost);
  EXPECT_TRUE(m.violations.empty()) << m.violations[0].what;
}

// Bounded liveness: without loss and crashes a feasible mission completes within its budget.
TEST(RunLoop, LivenessIsCheckedAtTheEndOfAFullBudgetRunWithoutLossOrCrash) {
  Scene scene = testing::paper_scene();
  scene.limits.max_steps = 5;  // far too few steps for the mission
  RunConfig config = default_config(scene);
  std::vector<std::string> trace;
  const RunMetrics m = run_mission(scene, config, nullptr, &trace);
  EXPECT_FALSE(m.completed);
  ASSERT_EQ(m.violations.size(), 1u) << m.violations[0].what;
  EXPECT_EQ(m.violations[0].invariant, "liveness");
  EXPECT_EQ(m.violations[0].step, 5);
  EXPECT_NE(std::find(trace.begin(), trace.end(), "5 VIOLATION liveness: " + m.violations[0].what),
            trace.end());
  // With loss, or a run cut short of the scene's budget, there is no such promise.
  config.loss = 0.1;
  EXPECT_TRUE(run_mission(scene, config).violations.empty());
  const Scene full = testing::paper_scene();
  RunConfig short_run = default_config(full);
  short_run.max_steps = 5;
  EXPECT_TRUE(run_mission(full, short_run).violations.empty());
  // The whole budget: the mission completes and liveness holds.
  const RunMetrics done = run_mission(full, default_config(full));
  EXPECT_TRUE(done.completed);
  EXPECT_TRUE(done.violations.empty()) << done.violations[0].invariant;
}

TEST(RunLoop, InvariantsAreCheckedByDefault) {
  EXPECT_TRUE(RunConfig{}.check_invariants);
  EXPECT_TRUE(default_config(testing::paper_scene()).check_invariants);
}

TEST(RunLoop, RejectsBadConfigurations) {
  const Scene scene = testing::paper_scene();
  RunConfig config = config_with(1.5, 0, 1);
  EXPECT_THROW(run_mission(scene, config), std::invalid_argument);
  config = config_with(0.0, 10, 1);
  EXPECT_THROW(run_mission(scene, config), std::invalid_argument);
  config = config_with(0.0, 0, 1);
  config.max_steps = 0;
  EXPECT_THROW(run_mission(scene, config), std::invalid_argument);
}

class CountingObserver final : public RunObserver {
 public:
  void on_start(const Scene&, const RunConfig&, const physics::WorldSnapshot& initial) override {
    started = true;
    robots = initial.robots.size();
  }
  void on_step(const StepView& view) override {
    ++steps;
    last_step = view.step;
    EXPECT_EQ(view.agents.size(), robots);
    EXPECT_EQ(view.alive.size(), robots);
    EXPECT_NE(view.world, nullptr);
    EXPECT_NE(view.metrics, nullptr);
  }
  void on_end(const RunMetrics& metrics) override { end_steps = metrics.steps; }
  bool started = false;
  std::size_t robots = 0;
  int steps = 0, last_step = 0, end_steps = -1;
};

TEST(RunLoop, ObserverSeesEveryStepAndDoesNotChangeTheRun) {
  const Scene scene = testing::paper_scene();
  RunConfig config = config_with(0.2, 1, 9);
  config.max_steps = 60;
  CountingObserver observer;
  const RunMetrics with = run_mission(scene, config, &observer);
  const RunMetrics without = run_mission(scene, config);
  EXPECT_TRUE(observer.started);
  EXPECT_EQ(observer.steps, with.steps);
  EXPECT_EQ(observer.last_step, with.steps);
  EXPECT_EQ(observer.end_steps, with.steps);
  EXPECT_EQ(with.trace_hash, without.trace_hash);
}

std::string sweep_csv(int jobs) {
  const Scene scene = testing::paper_scene();
  SweepConfig sweep;
  sweep.losses = {0.0, 0.5};
  sweep.failures = {0, 2};
  sweep.runs = 3;
  sweep.jobs = jobs;
  sweep.base = config_with(0.0, 0, 1);
  sweep.base.max_steps = 80;
  std::ostringstream out;
  write_runs_csv(out, scene, sweep, run_sweep(scene, sweep));
  return out.str();
}

TEST(Sweep, RunsCsvIsIdenticalForOneAndTwoJobs) {
  const std::string one = sweep_csv(1);
  const std::string two = sweep_csv(2);
  EXPECT_EQ(one, two);
  EXPECT_EQ(std::count(one.begin(), one.end(), '\n'), 13);  // header + 2 x 2 x 3 runs
}

TEST(Sweep, Table3HasARowPerLossRateAndTheFigureData) {
  const Scene scene = testing::paper_scene();
  SweepConfig sweep;
  sweep.losses = {0.0, 0.1};
  sweep.failures = {0, 1};
  sweep.runs = 2;
  sweep.base = config_with(0.0, 0, 1);
  sweep.base.max_steps = 30;
  std::ostringstream out;
  write_table3(out, scene, sweep, run_sweep(scene, sweep));
  const std::string table = out.str();
  EXPECT_NE(table.find("| 0 |"), std::string::npos);
  EXPECT_NE(table.find("| 10 |"), std::string::npos);
  EXPECT_NE(table.find("#CL"), std::string::npos);
  EXPECT_NE(table.find("active time"), std::string::npos);
}

TEST(Sweep, ViolationsCsvHasOneRowPerViolationWithTheRunsKey) {
  const Scene scene = testing::paper_scene();
  SweepConfig sweep;
  sweep.base = config_with(0.0, 0, 1);
  sweep.base.variant = coord::ProtocolVariant::paper;
  std::vector<SweepRun> runs(3);
  runs[0].loss = 0.3;
  runs[0].failures = 1;
  runs[0].seed = 7;
  runs[0].metrics.violations = {{12, {2, 5}, "two_leaders", "robots 2 and 5, \"both\""},
                                {40, {}, "soft_dependency", "task 6 completed"}};
  runs[2].loss = 0.5;
  runs[2].seed = 9;
  runs[2].metrics.violations = {{3, {1}, "two_leaders", "x"}};
  std::ostringstream out;
  write_violations_csv(out, scene, sweep, runs);
  EXPECT_EQ(out.str(),
            "backend,variant,loss,failures,seed,step,robots,invariant,detail\n"
            "kinematic,paper,0.3,1,7,12,2;5,two_leaders,\"robots 2 and 5, \"\"both\"\"\"\n"
            "kinematic,paper,0.3,1,7,40,,soft_dependency,\"task 6 completed\"\n"
            "kinematic,paper,0.5,0,9,3,1,two_leaders,\"x\"\n");
  EXPECT_EQ(violation_summary(runs), "3 (soft_dependency 1, two_leaders 2)");
  EXPECT_EQ(violation_summary({}), "0");
}

TEST(Sweep, MeanAndStandardDeviation) {
  const MeanStd s = mean_std({2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0});
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_DOUBLE_EQ(s.stddev, 2.0);
}

}  // namespace
}  // namespace cobuild::sim
