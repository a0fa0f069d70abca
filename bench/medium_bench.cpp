// The radio medium's cost per step (send and deliver) for teams of 10, 100 and 1000 robots:
// global broadcast against a range-limited radio (issue 21), its receivers found through the
// grid or, for comparison, by testing every robot. The team is spread uniformly at one robot
// per 16 m^2 (a square of 4 sqrt(n) m a side), so a 10 m range holds about 20 robots whatever
// the team's size; each robot broadcasts one offer-sized message per step (three members) and
// every fourth one also sends a unicast, at 30 % independent loss. Run via the command in
// bench/results/medium_bench.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "cobuild/coord/random.hpp"
#include "cobuild/sim/medium.hpp"

namespace {

using cobuild::coord::Message;
using cobuild::coord::Pose2;
using cobuild::coord::RobotId;
using cobuild::sim::Medium;
using cobuild::sim::MediumImpairments;
using cobuild::sim::ReachSearch;

constexpr double kAreaPerRobot = 16.0;  // m^2
constexpr double kRange = 10.0;         // m
constexpr double kLoss = 0.3;

enum Radio : int { global = 0, range_grid = 1, range_every_robot = 2 };

void MediumStep(benchmark::State& state) {
  const int robots = static_cast<int>(state.range(0));
  const auto radio = static_cast<Radio>(state.range(1));
  MediumImpairments impairments;
  if (radio != global) impairments.reach = kRange;
  if (radio == range_every_robot) impairments.search = ReachSearch::every_robot;
  Medium medium(robots, std::make_unique<cobuild::sim::IndependentLoss>(kLoss), 1, impairments);
  cobuild::coord::Rng rng(7);
  const double side = std::sqrt(kAreaPerRobot * robots);
  std::vector<Pose2> poses;
  for (int i = 0; i < robots; ++i)
    poses.push_back({rng.uniform(0.0, side), rng.uniform(0.0, side), 0.0});
  const auto team = static_cast<std::size_t>(std::max(1, robots));
  const std::unique_ptr<bool[]> alive = std::make_unique<bool[]>(team);
  for (std::size_t i = 0; i < team; ++i)
    alive[i] = true;
  std::vector<Message> sent;
  for (int i = 0; i < robots; ++i) {
    Message m;
    m.type = cobuild::coord::MessageType::offer;
    m.sender = i;
    m.task = 3;
    m.members = {i, (i + 1) % robots, (i + 2) % robots};
    sent.push_back(m);
    if (i % 4 == 0) {
      m.receiver = static_cast<RobotId>(rng.below(static_cast<std::uint64_t>(robots)));
      sent.push_back(m);
    }
  }
  int step = 1;
  long receptions = 0;
  for (auto _ : state) {
    medium.send(step, sent);
    medium.deliver(step + 1, std::span<const bool>(alive.get(), team), poses);
    receptions += medium.last_step().receptions;
    ++step;
  }
  state.counters["receptions_per_step"] =
      static_cast<double>(receptions) / static_cast<double>(state.iterations());
  state.counters["receptions_per_robot"] = static_cast<double>(receptions) /
                                           static_cast<double>(state.iterations()) /
                                           static_cast<double>(robots);
}

void Teams(benchmark::internal::Benchmark* b) {
  for (const int robots : {10, 100, 1000}) {
    for (const int radio : {global, range_grid, range_every_robot})
      b->Args({robots, radio});
  }
  b->ArgNames({"robots", "radio"});
}

BENCHMARK(MediumStep)->Apply(Teams)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
