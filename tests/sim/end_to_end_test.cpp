// The real agents with the paper's mission: the paper's experiment end to end, checked for
// completion, invariants and determinism (short, fixed seeds; the kinematic backend, and the
// physics backend for its pushes' invariants).
#include <gtest/gtest.h>

#include <utility>

#include "cobuild/sim/run.hpp"
#include "cobuild/sim/scene.hpp"
#include "paper_scene.hpp"

namespace cobuild::sim {
namespace {

RunConfig config_with(double loss, int failures, std::uint64_t seed,
                      coord::ProtocolVariant variant = coord::ProtocolVariant::robust) {
  RunConfig config = default_config(testing::paper_scene());
  config.loss = loss;
  config.failures = failures;
  config.seed = seed;
  config.variant = variant;
  config.check_invariants = true;
  return config;
}

std::string first_violation(const RunMetrics& m) {
  if (m.violations.empty()) return "";
  const InvariantViolation& v = m.violations.front();
  return "step " + std::to_string(v.step) + ": " + v.what;
}

// Every completed run completes Table 1's tasks in dependency order: C (task 9) after every B,
// each B after A (soft dependencies), each push after its find (hard dependency).
TEST(EndToEnd, CompletedMissionsFollowTable1sDependencies) {
  const Scene scene = testing::paper_scene();
  int completed = 0;
  for (auto variant : {coord::ProtocolVariant::paper, coord::ProtocolVariant::robust}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const RunMetrics m = run_mission(scene, config_with(0.0, 0, seed, variant));
      EXPECT_TRUE(m.violations.empty()) << first_violation(m);
      EXPECT_GT(m.messages, 0);
      EXPECT_GT(m.distance, 0.0);
      if (!m.completed) continue;
      ++completed;
      EXPECT_LE(m.steps, 200);
      EXPECT_GT(m.active_time, 0);
      for (int t = 0; t < 10; ++t)
        EXPECT_GT(m.task_completed_step[t], 0) << "task " << t;
      for (int push = 5; push <= 9; ++push) {
        EXPECT_GT(m.task_completed_step[push], m.task_completed_step[push - 5]);
      }
      for (int b = 6; b <= 8; ++b) {
        EXPECT_GE(m.task_completed_step[b], m.task_completed_step[5]);
        EXPECT_GE(m.task_completed_step[9], m.task_completed_step[b]);
      }
    }
  }
  EXPECT_GT(completed, 0);
}

// Issue 2 asks for 100/100 completions without loss or failures.
TEST(EndToEnd, PaperMissionCompletesWithoutLossOrFailuresInEveryVariant) {
  const Scene scene = testing::paper_scene();
  for (auto variant : {coord::ProtocolVariant::paper, coord::ProtocolVariant::robust}) {
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const RunMetrics m = run_mission(scene, config_with(0.0, 0, seed, variant));
      EXPECT_TRUE(m.completed) << coord::protocol_variant_name(variant) << " seed " << seed;
    }
  }
}

TEST(EndToEnd, InvariantsHoldUnderLossAndCrashes) {
  const Scene scene = testing::paper_scene();
  for (double loss : {0.3, 0.6}) {
    for (int failures : {1, 2}) {
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const RunMetrics m = run_mission(scene, config_with(loss, failures, seed));
        EXPECT_TRUE(m.violations.empty()) << "loss " << loss << " failures " << failures << " seed "
                                          << seed << ": " << first_violation(m);
        EXPECT_EQ(m.crashed.size(), static_cast<std::size_t>(failures));
        EXPECT_EQ(m.receptions, m.delivered + m.lost);
      }
    }
  }
}

// The construction scene's run on the physics backend.
RunConfig box2d_config(const Scene& scene, double loss, int failures, std::uint64_t seed) {
  RunConfig config = default_config(scene);
  config.backend = BackendKind::box2d;
  config.loss = loss;
  config.failures = failures;
  config.seed = seed;
  return config;
}

TEST(EndToEnd, Box2dPushesOnlyWithSynchronisedPushers) {
  // The construction scene on the physics backend. At 10 % loss lost syncs pause pushers at their
  // blocks, and a paused pusher must not go on pushing (its wheel loops once did, wound up). At
  // no loss a pusher paused while its coalition re-formed must not push on alone once the sync is
  // back (it once rammed its B on, seed 97).
  const Scene scene = load_scene(std::string(COBUILD_SOURCE_DIR) + "/scenes/construction.toml");
  for (const auto& [loss, first_seed] : {std::pair{0.1, 1}, std::pair{0.0, 91}}) {
    for (int seed = first_seed; seed < first_seed + 10; ++seed) {
      RunConfig config = box2d_config(scene, loss, 0, static_cast<std::uint64_t>(seed));
      config.check_invariants = true;
      const RunMetrics m = run_mission(scene, config);
      EXPECT_TRUE(m.violations.empty())
          << "loss " << loss << " seed " << seed << ": " << first_violation(m);
    }
  }
}

TEST(EndToEnd, Box2dPusherPressingOnItsBlockAskewMakesTheCoalitionRegrip) {
  // The construction scene at 50 % loss with one crash, seeds 131 and 145: a C pusher pressed on
  // the C 0.33 and 0.30 rad off its push heading (in 145 it began the push still turning) and,
  // both wheels at their force bound, could not turn. It drove the C off its lane: at the site's
  // mouth the C stood 0.46 and 0.36 m beside its slot, where no push moves it sideways (the built
  // B's hold it, and its 0.8 m end face has room for too few pushers), up to step 200. Once the
  // coalition re-grips, the C is placed and the mission completes. With the robust high-loss
  // mechanisms seed 131's C coalition settles later and completes at step 202, so the budget
  // here is 240 steps.
  const Scene scene = load_scene(std::string(COBUILD_SOURCE_DIR) + "/scenes/construction.toml");
  for (const std::uint64_t seed : {131u, 145u}) {
    RunConfig config = box2d_config(scene, 0.5, 1, seed);
    config.max_steps = 240;
    const RunMetrics m = run_mission(scene, config);
    EXPECT_TRUE(m.completed) << "seed " << seed;
    EXPECT_GT(m.task_completed_step[9], 0) << "seed " << seed << ": the C is not placed";
  }
}

TEST(EndToEnd, Box2dShovedBodyPinnedAgainstABlockIsGivenUpAfterThePushStallTime) {
  // The construction scene at 50 % loss with two crashes, seed 91: B2 met a crashed robot on its
  // way to the site, and its column shoved the body north, where it stuck on B3's corner. The
  // column drove into it for the shove's 20 s stall time; with B1 and B3 still to push after B2
  // by the same two robots, the C was not placed by step 200. Pinned, the shove is given up after
  // the push's stall time, and the mission completes.
  const Scene scene = load_scene(std::string(COBUILD_SOURCE_DIR) + "/scenes/construction.toml");
  const RunMetrics m = run_mission(scene, box2d_config(scene, 0.5, 2, 91));
  EXPECT_TRUE(m.completed);
  EXPECT_GT(m.task_completed_step[9], 0) << "the C is not placed";
}

TEST(EndToEnd, TraceHashIsTheSameOnRepetitionAndDiffersAcrossSeeds) {
  const Scene scene = testing::paper_scene();
  const RunMetrics a = run_mission(scene, config_with(0.2, 1, 4));
  const RunMetrics b = run_mission(scene, config_with(0.2, 1, 4));
  const RunMetrics c = run_mission(scene, config_with(0.2, 1, 5));
  EXPECT_EQ(a.trace_hash, b.trace_hash);
  EXPECT_NE(a.trace_hash, c.trace_hash);
}

TEST(EndToEnd, LossOneCompletesNothingThatNeedsACoalition) {
  const RunMetrics m = run_mission(testing::paper_scene(), config_with(1.0, 0, 2));
  EXPECT_FALSE(m.completed);
  EXPECT_EQ(m.delivered, 0);
  for (int t = 6; t <= 9; ++t)
    EXPECT_EQ(m.task_completed_step[t], -1) << "task " << t;
}

TEST(EndToEnd, FeasibleIsFalseWhenTheSurvivorsLackACapability) {
  // Robots 5-7 are the only ones with the prod for B; crash all of them before anything is done.
  Scene scene = testing::paper_scene();
  RunConfig config = config_with(0.0, 9, 1);
  config.fail_step = 1;
  const RunMetrics m = run_mission(scene, config);
  EXPECT_FALSE(m.feasible);
  EXPECT_FALSE(m.completed);
  EXPECT_EQ(m.active_time, 0);
}

TEST(EndToEnd, TraceListsMessagesRoleAndBeliefChanges) {
  std::vector<std::string> trace;
  RunConfig config = config_with(0.1, 0, 3);
  config.max_steps = 20;
  run_mission(testing::paper_scene(), config, nullptr, &trace);
  auto has = [&](const char* what) {
    for (const std::string& line : trace) {
      if (line.find(what) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(has(" send auction "));
  EXPECT_TRUE(has(" role idle -> "));
  EXPECT_TRUE(has(" believes task "));
  EXPECT_TRUE(has(" medium "));
}

}  // namespace
}  // namespace cobuild::sim
