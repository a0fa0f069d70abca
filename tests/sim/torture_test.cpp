// cobuild torture's pieces: generated missions are real scenes, determined by (seed, index),
// cover the models; runs check safety and liveness; the shrinker keeps a failure failing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "cobuild/sim/scene.hpp"
#include "cobuild/sim/torture.hpp"

namespace cobuild::sim {
namespace {

TEST(Torture, GeneratedMissionsAreScenesTheLoaderAccepts) {
  const TortureRanges ranges;
  std::set<int> models, targets;
  int soft = 0, multi_robot = 0, found_only = 0;
  for (int i = 0; i < 400; ++i) {
    const TortureMission m = generate_mission(3, i, ranges);
    const std::string text = mission_scene_text(m, "t");
    Scene scene;
    ASSERT_NO_THROW(scene = parse_scene(text, "t.toml")) << "mission " << i << "\n" << text;
    ASSERT_EQ(scene.team.size(), m.robots.size());
    ASSERT_EQ(scene.mission.tasks.size(), m.tasks.size());
    EXPECT_EQ(scene.radio.model, m.radio.model);
    EXPECT_EQ(scene.radio.max_delay, m.radio.max_delay);
    EXPECT_EQ(scene.faults.waves, m.faults.waves);
    EXPECT_EQ(scene.faults.crashes.size(), m.faults.crashes.size());
    EXPECT_EQ(scene.limits.max_steps, m.max_steps);
    models.insert(static_cast<int>(m.radio.model));
    targets.insert(static_cast<int>(m.faults.target));
    for (const TortureTask& t : m.tasks) {
      soft += t.soft.empty() ? 0 : 1;
      multi_robot += t.robots > 1 ? 1 : 0;
    }
    for (const TortureObject& o : m.objects)
      found_only += o.pushed ? 0 : 1;
  }
  EXPECT_EQ(models.size(), 3u);
  EXPECT_EQ(targets.size(), 3u);
  EXPECT_GT(soft, 50);
  EXPECT_GT(multi_robot, 50);
  EXPECT_GT(found_only, 20);
}

TEST(Torture, AMissionIsDeterminedBySeedAndIndex) {
  const TortureRanges ranges;
  EXPECT_EQ(mission_scene_text(generate_mission(5, 17, ranges), "x"),
            mission_scene_text(generate_mission(5, 17, ranges), "x"));
  EXPECT_NE(mission_scene_text(generate_mission(5, 17, ranges), "x"),
            mission_scene_text(generate_mission(5, 18, ranges), "x"));
  EXPECT_NE(mission_scene_text(generate_mission(5, 17, ranges), "x"),
            mission_scene_text(generate_mission(6, 17, ranges), "x"));
  const TortureOutcome a =
      run_torture_mission(generate_mission(5, 17, ranges), BackendKind::kinematic, ranges);
  const TortureOutcome b =
      run_torture_mission(generate_mission(5, 17, ranges), BackendKind::kinematic, ranges);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.completed, b.completed);
}

TEST(Torture, AnEasyMissionCompletesWithLivenessChecked) {
  TortureRanges ranges;
  TortureMission m = generate_mission(1, 0, ranges);
  m.radio = RadioParams{};
  m.faults = FaultParams{};
  // One object found and pushed by one robot.
  m.objects.resize(1);
  m.objects[0].kind = 0;
  m.objects[0].pushed = true;
  m.tasks.clear();
  TortureTask find;
  TortureTask push;
  push.push = true;
  push.hard = {0};
  m.tasks = {find, push};
  const TortureOutcome o = run_torture_mission(m, BackendKind::kinematic, ranges);
  ASSERT_TRUE(o.loaded) << o.load_error;
  EXPECT_TRUE(o.completed);
  EXPECT_TRUE(o.liveness_checked);
  EXPECT_FALSE(o.liveness_failed);
  EXPECT_TRUE(o.safety.empty());
}

TEST(Torture, ADistanceRadioThatCanCutTheTeamInTwoIsNotAskedForLiveness) {
  TortureRanges ranges;
  TortureMission m = generate_mission(1, 0, ranges);
  m.radio = RadioParams{};
  m.faults = FaultParams{};
  m.radio.model = RadioModel::distance;
  m.radio.range = 4.0;  // m, shorter than the arena's diagonal
  EXPECT_FALSE(run_torture_mission(m, BackendKind::kinematic, ranges).liveness_checked);
  m.radio.range = std::hypot(m.width, m.height);
  EXPECT_TRUE(run_torture_mission(m, BackendKind::kinematic, ranges).liveness_checked);
}

TEST(Torture, ALivenessFailureThatCompletesWithMoreStepsIsSlow) {
  TortureRanges ranges;
  TortureMission m = generate_mission(1, 0, ranges);
  m.radio = RadioParams{};
  m.faults = FaultParams{};
  // The easy mission above, given a quarter of the steps it takes.
  m.objects.resize(1);
  m.objects[0].kind = 0;
  m.objects[0].pushed = true;
  TortureTask push;
  push.push = true;
  push.hard = {0};
  m.tasks = {TortureTask{}, push};
  const TortureOutcome full = run_torture_mission(m, BackendKind::kinematic, ranges);
  ASSERT_TRUE(full.completed);
  m.max_steps = (full.steps + 3) / 4;
  const TortureOutcome o = run_torture_mission(m, BackendKind::kinematic, ranges);
  ASSERT_TRUE(o.liveness_failed) << o.steps << " of " << full.steps;
  TortureMission longer = m;
  longer.max_steps *= 4;
  ASSERT_TRUE(run_torture_mission(longer, BackendKind::kinematic, ranges).completed);
  EXPECT_EQ(classify_liveness_failure(m, BackendKind::kinematic, ranges), LivenessClass::slow);
}

// The budget is the steps of doing the tasks one at a time (docs/torture.md): it grows with the
// work of each task (a block farther from its slot), with the number of tasks, with the loss and
// with every scheduled crash, and holds the old 60 steps per task where a push is far.
TEST(Torture, TheStepBudgetGrowsWithTheWorkTheLossAndTheCrashes) {
  const TortureRanges ranges;
  TortureMission m = generate_mission(1, 0, ranges);
  m.radio = RadioParams{};
  m.faults = FaultParams{};
  m.objects.resize(1);
  m.objects[0] = {0, true, 7.0, m.height / 2};
  TortureTask push;
  push.push = true;
  push.hard = {0};
  m.tasks = {TortureTask{}, push};
  const int near = mission_step_budget(m, ranges);
  EXPECT_GT(near, ranges.base_steps);
  TortureMission far = m;
  far.width = 16.0;
  far.objects[0].x = 13.8;  // 6.8 m farther from its slot: 27 more steps at the push speed
  EXPECT_GE(mission_step_budget(far, ranges) - near, 27);
  TortureMission more = m;
  more.tasks.push_back(TortureTask{});
  EXPECT_GT(mission_step_budget(more, ranges), near);
  TortureMission lossy = m;
  lossy.radio.loss = 0.3;
  const int at_limit = mission_step_budget(lossy, ranges);
  EXPECT_GT(at_limit, near);
  lossy.radio.loss = 0.9;  // beyond the liveness limit: budgeted as at the limit
  EXPECT_EQ(mission_step_budget(lossy, ranges), at_limit);
  TortureMission crashes = m;
  crashes.faults.failures = 1;
  const int one = mission_step_budget(crashes, ranges) - near;
  crashes.faults.failures = 2;
  EXPECT_GT(one, 0);
  EXPECT_NEAR(mission_step_budget(crashes, ranges) - near, 2 * one, 1);  // rounded up once
  EXPECT_EQ(generate_mission(1, 0, ranges).max_steps,
            std::max(mission_step_budget(generate_mission(1, 0, ranges), ranges),
                     last_crash_step(generate_mission(1, 0, ranges).faults)));
}

TEST(Torture, ABrokenSceneIsReportedNotRun) {
  TortureMission m = generate_mission(1, 0, TortureRanges{});
  m.tasks[0].object = 99;
  const TortureOutcome o = run_torture_mission(m, BackendKind::kinematic, TortureRanges{});
  EXPECT_FALSE(o.loaded);
  EXPECT_NE(o.load_error.find("object"), std::string::npos) << o.load_error;
}

TEST(Torture, ShrinkingKeepsTheFailureAndItsClassAndMakesTheMissionSmaller) {
  // Mission 2 of seed 1 (8 tasks, 6 robots, no loss, no crash) given half the steps it takes: a
  // liveness failure of class slow. The shrinker must keep it failing, and slow, while cutting it
  // down (a smaller mission that completes in time, or that is stuck, is another failure).
  const TortureRanges ranges;
  TortureMission m = generate_mission(1, 2, ranges);
  const TortureOutcome full = run_torture_mission(m, BackendKind::kinematic, ranges);
  ASSERT_TRUE(full.completed);
  m.max_steps = full.steps / 2;
  TortureOutcome o = run_torture_mission(m, BackendKind::kinematic, ranges);
  ASSERT_TRUE(o.liveness_failed);
  o.liveness_class = classify_liveness_failure(m, BackendKind::kinematic, ranges);
  ASSERT_EQ(o.liveness_class, LivenessClass::slow);
  int tries = 0;
  const TortureMission small = shrink_mission(m, BackendKind::kinematic, ranges, o, tries);
  EXPECT_GT(tries, 0);
  EXPECT_LT(small.tasks.size() + small.robots.size() + small.objects.size(),
            m.tasks.size() + m.robots.size() + m.objects.size());
  EXPECT_TRUE(run_torture_mission(small, BackendKind::kinematic, ranges).liveness_failed);
  EXPECT_EQ(classify_liveness_failure(small, BackendKind::kinematic, ranges), LivenessClass::slow);
}

TEST(Torture, AFailureThatDoesNotReproduceIsNotShrunk) {
  const TortureRanges ranges;
  const TortureMission m = generate_mission(1, 2, ranges);
  TortureOutcome fake;
  fake.safety.push_back({3, {0}, "no_such_invariant", "made up"});
  int tries = 0;
  const TortureMission same = shrink_mission(m, BackendKind::kinematic, ranges, fake, tries);
  EXPECT_GT(tries, 0);
  EXPECT_EQ(mission_scene_text(same, "x"), mission_scene_text(m, "x"));
}

// Found by torture (seed 1, mission 5, shrunk): robot 0 is the only finder and one of the three
// robots the C push needs; the find of object 1 softly depends on that push. Robot 0 led the find,
// which could not complete before the push, while the push waited for robot 0: a livelock
// (robust release_for_blocking_dependency now makes a released executor take the task its own
// task waits on first, whatever the costs).
TEST(TortureFound, ALoneFinderJoinsThePushItsFindWaitsOn) {
  TortureMission m;
  m.seed = 15017046332441730916ull;
  m.width = 11.5;
  m.height = 11.0;
  m.robots = {{true, true, false, 4.0, 1.0},
              {false, true, false, 5.0, 1.8},
              {false, true, false, 4.0, 2.6}};
  m.objects = {{2, true, 7.1, 6.7}, {1, false, 9.3, 7.8}};
  TortureTask find0;
  TortureTask push0;
  push0.push = true;
  push0.hard = {0};
  push0.robots = 3;
  TortureTask find1;
  find1.object = 1;
  find1.soft = {1};
  m.tasks = {find0, push0, find1};
  m.max_steps = 460;
  const TortureRanges ranges;
  const TortureOutcome o = run_torture_mission(m, BackendKind::kinematic, ranges);
  ASSERT_TRUE(o.loaded) << o.load_error;
  EXPECT_TRUE(o.completed) << "not completed in " << o.steps << " steps";
  EXPECT_TRUE(o.safety.empty());
}

// Found by torture (seed 1, mission 21926 at 6de4e25, stuck_crashes): robot 0 found block 0 at step
// 19 and crashed at 20 with robot 3, the other camera, before its completion got out; the
// survivors have arms and no camera, so nobody can learn that the find is done nor where the
// block is. Feasible by capabilities, but not a mission the protocol can finish: liveness is not
// asked of it.
TEST(TortureFound, AMissionWhoseKnowledgeDiedWithItsFindersIsNotAskedForLiveness) {
  const TortureRanges ranges;
  const TortureOutcome o =
      run_torture_mission(generate_mission(1, 21926, ranges), BackendKind::kinematic, ranges);
  ASSERT_TRUE(o.loaded) << o.load_error;
  ASSERT_FALSE(o.completed) << "it completes now: pick another such mission";
  EXPECT_TRUE(o.knowledge_lost);
  EXPECT_FALSE(o.liveness_checked);
  EXPECT_FALSE(o.liveness_failed);
}

// Found by torture (seed 1, mission 31871 at 7ac5bab, stuck_radio_crashes): the survivor, robot 1,
// has an arm and no camera; it pushed block 2 to its slot's edge and held short there for 700
// steps, because the find its push softly depends on was completed by a robot that crashed before
// robot 1 heard of it. A soft dependency's completion dead with its finder is lost knowledge too.
TEST(TortureFound, ASoftDependencyWhoseCompletionDiedWithItsFinderIsLostKnowledge) {
  const TortureRanges ranges;
  const TortureOutcome o =
      run_torture_mission(generate_mission(1, 31871, ranges), BackendKind::kinematic, ranges);
  ASSERT_TRUE(o.loaded) << o.load_error;
  ASSERT_FALSE(o.completed) << "it completes now: pick another such mission";
  EXPECT_TRUE(o.knowledge_lost);
  EXPECT_FALSE(o.liveness_failed);
}

}  // namespace
}  // namespace cobuild::sim
