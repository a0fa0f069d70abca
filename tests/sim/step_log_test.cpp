// The per-step CSV of `cobuild run --log` (docs/step_log.md): one row per robot per step with the
// documented columns, whose message counts add up to the run's metrics.
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cobuild/sim/run.hpp"
#include "cobuild/sim/step_log.hpp"
#include "paper_scene.hpp"

namespace cobuild::sim {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ','))
    fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  long sum(const std::string& column) const {
    const auto at =
        static_cast<std::size_t>(std::find(header.begin(), header.end(), column) - header.begin());
    long total = 0;
    for (const auto& row : rows)
      total += std::stol(row.at(at));
    return total;
  }
};

Csv read_csv(const fs::path& path) {
  std::ifstream in(path);
  Csv csv;
  std::string line;
  if (std::getline(in, line)) csv.header = split(line);
  while (std::getline(in, line))
    csv.rows.push_back(split(line));
  return csv;
}

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() /
         ("cobuild_step_log_" + name + "_" + std::to_string(::getpid()));
}

TEST(StepLog, OneRowPerRobotPerStepWhoseCountsAddUpToTheMetrics) {
  const Scene scene = testing::paper_scene();
  RunConfig config = default_config(scene);
  config.loss = 0.3;
  config.failures = 1;
  config.fail_step = 5;
  config.seed = 3;
  config.max_steps = 40;
  const fs::path dir = scratch("counts");
  fs::remove_all(dir);
  const fs::path path = dir / "logs" / "run.csv";  // the folders are created
  RunMetrics metrics;
  {
    const auto log = make_step_log(path.string());
    metrics = run_mission(scene, config, log.get());
  }
  const Csv csv = read_csv(path);
  std::vector<std::string> expected = step_log_columns();
  for (std::size_t t = 0; t < scene.mission.tasks.size(); ++t)
    expected.push_back("belief_" + std::to_string(t));
  EXPECT_EQ(csv.header, expected);
  const std::size_t robots = scene.world.robots.size();
  ASSERT_EQ(csv.rows.size(), static_cast<std::size_t>(metrics.steps) * robots);
  const std::set<std::string> statuses = {"free", "under_auction", "under_execution", "completed"};
  const std::set<std::string> roles = {"idle", "auctioneer", "leader", "member"};
  int dead_rows = 0;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const auto& row = csv.rows[i];
    ASSERT_EQ(row.size(), expected.size()) << "row " << i;
    EXPECT_EQ(std::stoi(row[0]), static_cast<int>(i / robots) + 1);  // step
    EXPECT_EQ(std::stoul(row[2]), i % robots);                       // robot
    EXPECT_TRUE(roles.count(row[7])) << row[7];
    for (std::size_t b = step_log_columns().size(); b < row.size(); ++b)
      EXPECT_TRUE(statuses.count(row[b])) << row[b];
    dead_rows += row[3] == "0" ? 1 : 0;
  }
  // The crashed robot is dead from the fail step on.
  EXPECT_EQ(dead_rows, metrics.steps - config.fail_step + 1);
  EXPECT_EQ(csv.sum("sent"), metrics.messages);
  EXPECT_EQ(csv.sum("delivered"), metrics.delivered);
  EXPECT_EQ(csv.sum("lost"), metrics.lost);
  EXPECT_EQ(csv.sum("received"), metrics.delivered);
  EXPECT_EQ(csv.sum("missed"), metrics.lost);
  EXPECT_GT(metrics.lost, 0);
  fs::remove_all(dir);
}

TEST(StepLog, AFileThatCannotBeMadeFailsNamingIt) {
  const fs::path dir = scratch("bad");
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "file").put('x');
  const std::string path = (dir / "file" / "run.csv").string();
  try {
    make_step_log(path);
    FAIL() << "opened a log below a file";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
  }
  fs::remove_all(dir);
}

// Counts what it sees, and wants sub-step samples when asked to.
class Counter final : public RunObserver, public physics::SubstepSink {
 public:
  explicit Counter(bool samples) : samples_(samples) {}
  void on_start(const Scene&, const RunConfig&, const physics::WorldSnapshot&) override {
    ++starts;
  }
  physics::SubstepSink* substep_sink() override { return samples_ ? this : nullptr; }
  double sample_period() const override { return 0.5; }
  void on_substep(const physics::WorldSnapshot&) override { ++substeps; }
  void on_step(const StepView&) override { ++steps; }
  void on_end(const RunMetrics&) override { ++ends; }
  int starts = 0, steps = 0, ends = 0, substeps = 0;

 private:
  bool samples_;
};

TEST(ObserverFanOut, EveryObserverSeesEveryStepAndTheFirstSamplerGetsTheSamples) {
  const Scene scene = testing::paper_scene();
  RunConfig config = default_config(scene);
  config.max_steps = 6;
  Counter plain(false), sampler(true), second_sampler(true);
  ObserverFanOut fan;
  fan.add(&plain);
  fan.add(nullptr);  // ignored
  fan.add(&sampler);
  fan.add(&second_sampler);
  const RunMetrics metrics = run_mission(scene, config, &fan);
  for (const Counter* c : {&plain, &sampler, &second_sampler}) {
    EXPECT_EQ(c->starts, 1);
    EXPECT_EQ(c->steps, metrics.steps);
    EXPECT_EQ(c->ends, 1);
  }
  EXPECT_EQ(fan.substep_sink(), static_cast<physics::SubstepSink*>(&sampler));
  EXPECT_EQ(second_sampler.substeps, 0);
}

}  // namespace
}  // namespace cobuild::sim
