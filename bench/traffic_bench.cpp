// The radio's traffic by message kind (issue 21): what the agents send and what the medium
// delivers, per live agent per step, over the first steps of a kinematic mission, for each scene
// given. It shows which kinds carry the medium's and the agents' load at large team sizes.
//   COBUILD_TRAFFIC_SCENES=a.toml:b.toml COBUILD_TRAFFIC_STEPS=N build/release/bench/traffic_bench
// (scenes ':'-separated, default scenes/construction.toml; at most N steps, default 20). One
// mission per scene, seed 1, no loss, no failures, no invariant checks. Counters: sent_<kind> and
// rx_<kind> (receptions: loss decisions and late copies) per live agent per step, kinds with no
// traffic left out; sent and rx their sums; busiest_sent the most one agent sent in one step.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>

#include "bench_env.hpp"
#include "cobuild/coord/message.hpp"
#include "cobuild/sim/run.hpp"
#include "cobuild/sim/scene.hpp"

namespace {

using cobuild::coord::kMessageTypeCount;
using cobuild::coord::MessageType;

// Counts every step's messages by kind, and the agent-steps they are shared among.
class TrafficCounter final : public cobuild::sim::RunObserver {
 public:
  void on_start(const cobuild::sim::Scene&, const cobuild::sim::RunConfig&,
                const cobuild::physics::WorldSnapshot&) override {}
  void on_step(const cobuild::sim::StepView& view) override {
    agent_steps += static_cast<long>(std::count(view.alive.begin(), view.alive.end(), true));
    std::vector<long> per_sender(view.alive.size(), 0);
    for (const cobuild::coord::Message& m : view.sent) {
      ++sent[static_cast<std::size_t>(m.type)];
      if (m.sender >= 0 && static_cast<std::size_t>(m.sender) < per_sender.size())
        busiest_sent = std::max(busiest_sent, ++per_sender[static_cast<std::size_t>(m.sender)]);
    }
    for (const cobuild::sim::Reception& reception : view.receptions) {
      if (const cobuild::coord::Message* m = cobuild::sim::carried_message(view, reception))
        ++received[static_cast<std::size_t>(m->type)];
    }
  }
  void on_end(const cobuild::sim::RunMetrics&) override {}

  std::array<long, kMessageTypeCount> sent{};
  std::array<long, kMessageTypeCount> received{};
  long agent_steps = 0;
  long busiest_sent = 0;
};

void Traffic(benchmark::State& state, std::shared_ptr<const cobuild::sim::Scene> scene) {
  cobuild::sim::RunConfig config = cobuild::sim::default_config(*scene);
  config.backend = cobuild::sim::BackendKind::kinematic;
  config.loss = 0.0;
  config.failures = 0;
  config.check_invariants = false;
  config.max_steps = cobuild::bench::env_step_cap("COBUILD_TRAFFIC_STEPS", 20);
  TrafficCounter counter;
  for (auto _ : state) {
    counter = TrafficCounter{};
    const cobuild::sim::RunMetrics metrics = cobuild::sim::run_mission(*scene, config, &counter);
    benchmark::DoNotOptimize(metrics.trace_hash);
  }
  const double per = 1.0 / static_cast<double>(std::max(1L, counter.agent_steps));
  double sent = 0.0;
  double received = 0.0;
  for (int type = 0; type < kMessageTypeCount; ++type) {
    const std::string name(cobuild::coord::message_type_name(static_cast<MessageType>(type)));
    const long s = counter.sent[static_cast<std::size_t>(type)];
    const long r = counter.received[static_cast<std::size_t>(type)];
    if (s == 0 && r == 0) continue;
    state.counters["sent_" + name] = static_cast<double>(s) * per;
    state.counters["rx_" + name] = static_cast<double>(r) * per;
    sent += static_cast<double>(s) * per;
    received += static_cast<double>(r) * per;
  }
  state.counters["robots"] = static_cast<double>(scene->team.size());
  state.counters["sent"] = sent;
  state.counters["rx"] = received;
  state.counters["busiest_sent"] = static_cast<double>(counter.busiest_sent);
}

void register_scenes() {
  for (const std::string& path : cobuild::bench::env_paths(
           "COBUILD_TRAFFIC_SCENES", {COBUILD_SOURCE_DIR "/scenes/construction.toml"})) {
    std::shared_ptr<const cobuild::sim::Scene> scene;
    try {
      scene = std::make_shared<const cobuild::sim::Scene>(cobuild::sim::load_scene(path));
    } catch (const std::exception& error) {
      std::fprintf(stderr, "traffic_bench: COBUILD_TRAFFIC_SCENES: %s\n", error.what());
      std::exit(1);
    }
    const std::string name = "Traffic/robots:" + std::to_string(scene->team.size()) + "/" +
                             cobuild::bench::file_name(path);
    benchmark::RegisterBenchmark(name.c_str(), Traffic, scene)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_scenes();
  return cobuild::bench::run_registered_benchmarks(argc, argv);
}
