// Sweep rows read back (resume, merge, report) and the progress line, without the executable.
#include <gtest/gtest.h>

#include <sstream>

#include "cobuild/sim/progress.hpp"
#include "cobuild/sim/sweep.hpp"
#include "paper_scene.hpp"

namespace cobuild::sim {
namespace {

TEST(SweepRecords, CsvFieldsAreQuotedOnlyWhenTheyMustBeAndReadBack) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("[1,2]"), "\"[1,2]\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_fields("a,\"[1,2]\",,\"x \"\"y\"\"\""),
            (std::vector<std::string>{"a", "[1,2]", "", "x \"y\""}));
}

struct Planned {
  Scene scene = testing::paper_scene();
  SweepConfig config;
  std::vector<Scene> scenes;
  std::vector<SweepRun> runs;
  Planned() {
    config.losses = {0.0, 0.5};
    config.failures = {1};
    config.runs = 2;
    config.grid = {{"agent.busy_cost", {"1", "[2,3]"}}};
    config.base.max_steps = 40;
    scenes.assign(grid_points(config), scene);
    runs = plan_sweep(config);
    std::vector<std::size_t> todo(runs.size());
    for (std::size_t i = 0; i < todo.size(); ++i)
      todo[i] = i;
    run_planned(scenes, config, runs, todo);
    runs[3].metrics.violations = {{7, {1, 2}, "two_leaders", "both, \"really\""}};
  }
  SweepContext context() const { return {&config, scenes, "abc"}; }
};

TEST(SweepRecords, RowsReadBackGiveTheSameFilesAndACutLastLineIsDropped) {
  const Planned p;
  const SweepResults results = results_of(p.context(), p.runs);
  std::ostringstream runs_csv, violations_csv;
  write_runs_csv(runs_csv, p.context(), results);
  write_violations_csv(violations_csv, p.context(), results);
  EXPECT_NE(runs_csv.str().find(",\"[2,3]\",0.5,1,"), std::string::npos) << runs_csv.str();

  // Rows in another order, the last one cut mid-line, a violation row of a run not done.
  const std::string text = runs_csv.str();
  std::vector<std::string> lines;
  for (std::size_t start = 0, end; (end = text.find('\n', start)) != std::string::npos;
       start = end + 1)
    lines.push_back(text.substr(start, end - start + 1));
  ASSERT_EQ(lines.size(), 1u + 8u);
  std::string shuffled = lines[0];
  for (std::size_t i = lines.size() - 1; i >= 1; --i) {
    if (i != 4) shuffled += lines[i];
  }
  shuffled += lines[4].substr(0, 10);  // run 3's row, cut by a kill
  SweepResults read;
  read.runs.resize(p.runs.size());
  read.violations.resize(p.runs.size());
  read_results(p.context(), p.runs, shuffled, violations_csv.str(), "DIR", read);
  EXPECT_EQ(read.present(), 7u);
  EXPECT_FALSE(read.runs[3].has_value());
  EXPECT_TRUE(read.violations[3].empty());  // its run runs again

  SweepResults again;
  again.runs.resize(p.runs.size());
  again.violations.resize(p.runs.size());
  read_results(p.context(), p.runs, text, violations_csv.str(), "DIR", again);
  std::ostringstream runs_again, violations_again;
  write_runs_csv(runs_again, p.context(), again);
  write_violations_csv(violations_again, p.context(), again);
  EXPECT_EQ(runs_again.str(), text);
  EXPECT_EQ(violations_again.str(), violations_csv.str());
  EXPECT_EQ(again.violations[3].front().summary,
            "loss 0.5, 1 failure(s), seed 2, step 7 robots [1 2] two_leaders: both, \"really\"");
  EXPECT_EQ(violation_totals(again), "1 (two_leaders 1)");

  EXPECT_THROW(read_results(p.context(), p.runs, text + lines[2], "", "DIR", again),
               std::runtime_error);  // a run given twice
  SweepResults other;
  other.runs.resize(p.runs.size());
  other.violations.resize(p.runs.size());
  EXPECT_THROW(read_results(p.context(), p.runs, "backend,variant\n", "", "DIR", other),
               std::runtime_error);  // another sweep's header
}

TEST(Progress, PlainLinesEveryFewSecondsWithRateEtaAndFailures) {
  double now = 0.0;
  std::ostringstream out;
  ProgressOptions options;
  options.line_every_s = 5.0;
  Progress progress(out, 100, 20, options, [&] { return now; });
  for (int i = 0; i < 10; ++i) {
    now += 1.0;
    progress.run_done(i % 5 != 0);
  }
  // Lines at 5 s and 10 s: 10 runs in 10 s, 70 left.
  EXPECT_EQ(out.str(),
            "sweep: 25/100 runs (25%), 1.0 runs/s, ETA 1m15s, 1 failed\n"
            "sweep: 30/100 runs (30%), 1.0 runs/s, ETA 1m10s, 2 failed\n");
  progress.finish();
  EXPECT_EQ(progress.status(), "30/100 runs (30%), 1.0 runs/s, ETA 1m10s, 2 failed");
}

TEST(Progress, ALiveBarRedrawsOneLine) {
  double now = 0.0;
  std::ostringstream out;
  ProgressOptions options;
  options.live = true;
  options.bar_width = 10;
  Progress progress(out, 4, 0, options, [&] { return now; });
  now = 1.0;
  progress.run_done(true);
  progress.run_done(true);  // within the redraw interval: not drawn
  now = 2.0;
  progress.run_done(false);
  progress.finish();
  EXPECT_EQ(out.str(),
            "\r[##........] 1/4 runs (25%), 1.0 runs/s, ETA 3s, 0 failed\x1b[K"
            "\r[#######...] 3/4 runs (75%), 1.5 runs/s, ETA 1s, 1 failed\x1b[K"
            "\r[#######...] 3/4 runs (75%), 1.5 runs/s, ETA 1s, 1 failed\x1b[K\n");
  EXPECT_EQ(duration_text(3725), "1h02m");
}

}  // namespace
}  // namespace cobuild::sim
