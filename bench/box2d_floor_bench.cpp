// The floor under the box2d backend (issue 21, item 3): the same world stepped by bare Box2D, with
// the same bodies and friction joints (build_world), wheel forces (apply_drive), sub-step and
// solver iterations, and sensor rays (the sonar ring and the camera once per step, as the backend
// fires them for its agents), but no agents, radio, behaviours, planning or recording: each robot
// drives at the scene's robot speed towards a waypoint of its own, bent away from its echoes.
// Beside it, the whole cobuild mission on the same scene and seed for as many steps. floor_ratio =
// cobuild's time per step over the floor's (target: at most 1.3).
//   build-release/bench/box2d_floor_bench --benchmark_repetitions=5
//     --benchmark_report_aggregates_only (env COBUILD_FLOOR_SCENES: scene files, ':'-separated;
//     COBUILD_FLOOR_MAX_STEPS: at most this many steps per mission, for large teams)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "bench_env.hpp"
#include "box2d/box2d_world.hpp"
#include "box2d/drive.hpp"
#include "box2d/sensors.hpp"
#include "cobuild/coord/random.hpp"
#include "cobuild/sim/run.hpp"
#include "cobuild/sim/scene.hpp"

namespace {

namespace box2d = cobuild::physics::box2d;
using cobuild::coord::Pose2;
using cobuild::coord::Vec2;
using Clock = std::chrono::steady_clock;

constexpr int kVelocityIterations = 6;  // as the backend's
constexpr int kPositionIterations = 2;

std::vector<std::string> scene_paths() {
  return cobuild::bench::env_paths("COBUILD_FLOOR_SCENES",
                                   {COBUILD_SOURCE_DIR "/scenes/construction.toml",
                                    COBUILD_SOURCE_DIR "/scenes/suite/large_team.toml"});
}

Vec2 random_waypoint(const cobuild::physics::WorldModel& model, cobuild::coord::Rng& rng) {
  return {rng.uniform(0.1 * model.width, 0.9 * model.width),
          rng.uniform(0.1 * model.height, 0.9 * model.height)};
}

// `steps` coordination steps of bare Box2D on the scene's world; returns the wall time (s).
double floor_run(const cobuild::sim::Scene& scene, std::uint64_t seed, int steps) {
  const cobuild::physics::WorldModel& model = scene.world;
  const Clock::time_point start = Clock::now();
  box2d::PhysicsWorld world = box2d::build_world(model, box2d::draw_block_starts(model, seed));
  std::vector<box2d::CameraTarget> targets;
  for (std::size_t i = 0; i < model.objects.size(); ++i) {
    const cobuild::physics::BlockKindSpec& spec = kind_of(model, model.objects[i]);
    targets.push_back({world.blocks[i], box2d::BodyTag::block, static_cast<int>(i), spec.channel,
                       spec.half_extent, false});
  }
  struct Driver {
    const cobuild::physics::RobotKind* kind;
    b2Body* body;
    box2d::DriveState drive;
    cobuild::coord::Rng rng;
    Vec2 goal;
    std::vector<cobuild::physics::SonarReading> sonar;
  };
  std::vector<Driver> robots;
  for (const cobuild::physics::RobotPlacement& placement : model.robots) {
    const cobuild::physics::RobotKind& kind = model.robot_kinds[placement.kind];
    b2Body* body = world.robots[static_cast<std::size_t>(placement.id)].body;
    targets.push_back({body,
                       box2d::BodyTag::robot,
                       placement.id,
                       cobuild::physics::kRobotBlobChannel,
                       {kind.radius, kind.radius},
                       true});
    cobuild::coord::Rng rng(cobuild::coord::derive_seed(seed, cobuild::coord::Stream::robot_sensors,
                                                        static_cast<std::uint64_t>(placement.id)));
    const Vec2 goal = random_waypoint(model, rng);
    robots.push_back({&kind, body, {}, rng, goal, {}});
  }
  const double dt = model.params.physics_dt;
  const int substeps = std::max(1, static_cast<int>(std::lround(model.params.step_duration / dt)));
  for (int step = 0; step < steps; ++step) {
    for (int sub = 0; sub < substeps; ++sub) {
      for (Driver& r : robots) {
        const b2Vec2 p = r.body->GetPosition();
        const Pose2 pose{p.x, p.y, r.body->GetAngle()};
        if (std::hypot(r.goal.x - pose.x, r.goal.y - pose.y) < 0.5)
          r.goal = random_waypoint(model, r.rng);
        box2d::DriveCommand command = box2d::control::steer_to(
            pose, *r.kind, r.goal, model.params.robot_speed, model.behaviour.drive);
        box2d::control::bend_from_echoes(r.sonar, *r.kind, model.behaviour.navigation, command);
        box2d::apply_drive(*r.body, *r.kind, command, dt, r.drive);
      }
      world.world->Step(static_cast<float>(dt), kVelocityIterations, kPositionIterations);
    }
    for (Driver& r : robots) {
      r.sonar = box2d::read_sonar(*world.world, *r.body, *r.kind, r.rng);
      benchmark::DoNotOptimize(box2d::look(*world.world, *r.body, *r.kind, targets, r.rng));
    }
  }
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Per iteration: the cobuild mission (no loss, no failures, the scene's step limit), then the
// floor for as many steps, on the same seed.
void CobuildOverFloor(benchmark::State& state, const std::string& path) {
  const cobuild::sim::Scene scene = cobuild::sim::load_scene(path);
  cobuild::sim::RunConfig config = cobuild::sim::default_config(scene);
  config.backend = cobuild::sim::BackendKind::box2d;
  config.loss = 0.0;
  config.failures = 0;
  config.max_steps = cobuild::bench::env_step_cap("COBUILD_FLOOR_MAX_STEPS", config.max_steps);
  double cobuild_s = 0.0;
  double floor_s = 0.0;
  long steps = 0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    config.seed = seed++;
    const Clock::time_point start = Clock::now();
    const cobuild::sim::RunMetrics metrics = cobuild::sim::run_mission(scene, config);
    const double mission = std::chrono::duration<double>(Clock::now() - start).count();
    const double bare = floor_run(scene, config.seed, metrics.steps);
    cobuild_s += mission;
    floor_s += bare;
    steps += metrics.steps;
    state.SetIterationTime(mission + bare);
  }
  const double per_step = 1e3 / static_cast<double>(std::max(1L, steps));
  state.counters["robots"] = static_cast<double>(scene.world.robots.size());
  state.counters["cobuild_ms_per_step"] = cobuild_s * per_step;
  state.counters["floor_ms_per_step"] = floor_s * per_step;
  state.counters["floor_ratio"] = floor_s > 0.0 ? cobuild_s / floor_s : 0.0;
}

const bool registered = [] {
  for (const std::string& path : scene_paths()) {
    const std::string name = "CobuildOverFloor/" + cobuild::bench::file_name(path);
    benchmark::RegisterBenchmark(name.c_str(), CobuildOverFloor, path)
        ->Iterations(5)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
