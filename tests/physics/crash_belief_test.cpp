// Which robots a box2d robot believes crashed (physics/box2d/control/crash_belief.hpp), from its
// agent's news and its camera only: driven command by command and sighting by sighting.
#include <gtest/gtest.h>

#include "box2d/control/crash_belief.hpp"

namespace cobuild::physics::box2d::control {
namespace {

// The command an agent of a 3-robot team gives after hearing robot 1 `ago1` steps ago and robot
// 2 `ago2` steps ago (-1: never), with `silent` the robots it tells fell silent while executing.
coord::Command news(int ago1, int ago2, std::vector<coord::SilentRobot> silent = {}) {
  coord::Command c;
  c.heard_ago = {-1, ago1, ago2};
  c.silent = std::move(silent);
  return c;
}

// A belief whose agent told it at `time` that robot 2 fell silent 6 steps before, at (4, 3).
CrashBelief told_robot_2_silent_at(double time) {
  CrashBelief belief;
  belief.hear(news(0, 6, {coord::SilentRobot{2, 6, coord::Pose2{4.0, 3.0, 0.0}}}), time);
  return belief;
}

TEST(CrashBelief, ARobotIsNotBelievedCrashedBeforeItsAgentTellsItFellSilent) {
  CrashBelief belief;
  // Robot 2 crashed at 10 s; its agent has not heard it since, but the silence is short yet.
  for (int t = 0; t < 6; ++t) {
    belief.hear(news(0, t), 10.0 + t);
    EXPECT_FALSE(belief.crashed(2)) << "at " << 10 + t << " s";
  }
  belief.hear(news(0, 6, {coord::SilentRobot{2, 6, coord::Pose2{4.0, 3.0, 0.0}}}), 16.0);
  EXPECT_TRUE(belief.crashed(2));
  EXPECT_FALSE(belief.crashed(1));
  EXPECT_EQ(belief.crashed_robots(), std::vector<coord::RobotId>{2});
  EXPECT_DOUBLE_EQ(belief.where(2).x, 4.0) << "unseen: where its last heartbeat put it";
  EXPECT_DOUBLE_EQ(belief.where(2).y, 3.0);
}

TEST(CrashBelief, ARobotHeardAgainIsAliveThoughItsTaskNoLongerCountsItSilent) {
  CrashBelief belief;
  belief.hear(news(0, 7, {coord::SilentRobot{2, 7, coord::Pose2{4.0, 3.0, 0.0}}}), 17.0);
  ASSERT_TRUE(belief.crashed(2));
  // Its task completed meanwhile (no longer "silent"), and still nothing heard: still crashed.
  belief.hear(news(0, 8), 18.0);
  EXPECT_TRUE(belief.crashed(2)) << "a body does not come back to life when its task is done";
  // A message from it (lost ones only delayed it): alive.
  belief.hear(news(0, 0), 19.0);
  EXPECT_FALSE(belief.crashed(2));
  EXPECT_TRUE(belief.crashed_robots().empty());
}

TEST(CrashBelief, ABodySeenSinceItFellSilentIsWhereTheCameraSawIt) {
  const PerceptionParams params;
  CrashBelief belief = told_robot_2_silent_at(16.0);
  // Shoved half a metre since its last heartbeat; seen there (noisy range) three times.
  belief.see(2, Vec2{4.54, 3.0}, 17.0, params);
  belief.see(2, Vec2{4.46, 3.0}, 17.2, params);
  belief.see(2, Vec2{4.50, 3.0}, 17.4, params);
  EXPECT_NEAR(belief.where(2).x, 4.5, 1e-9) << "the sightings of a body standing still average";
  EXPECT_NEAR(belief.where(2).y, 3.0, 1e-9);
}

TEST(CrashBelief, ARobotStandingStillUnheardIsNotBelievedCrashedWithoutNewsOfItsSilence) {
  // An idle robot has nothing to say for long stretches: silence and stillness are no sign.
  const PerceptionParams params;
  CrashBelief belief;
  for (int t = 1; t <= 100; ++t) {
    belief.see(1, Vec2{2.0, 2.0}, t, params);
    belief.hear(news(t, 0), t);
  }
  EXPECT_FALSE(belief.crashed(1));
  EXPECT_TRUE(belief.crashed_robots().empty());
}

TEST(CrashBelief, ABodyLookedForAndNotSeenIsLostUntilSensedAgain) {
  const PerceptionParams params;
  CrashBelief belief = told_robot_2_silent_at(16.0);
  belief.lost(2);  // the camera looked at (4, 3): nothing there, others shoved it away
  EXPECT_TRUE(belief.crashed(2));
  EXPECT_FALSE(belief.located(2));
  EXPECT_TRUE(belief.crashed_robots().empty()) << "a body lost is planned around nowhere";
  // The bumper meets it 0.8 m further on: located there, exactly.
  belief.touch(2, Vec2{4.8, 3.0}, 20.0);
  EXPECT_TRUE(belief.located(2));
  EXPECT_EQ(belief.crashed_robots(), std::vector<coord::RobotId>{2});
  EXPECT_DOUBLE_EQ(belief.where(2).x, 4.8);
  // A noisy sighting beside it hardly moves it: a touch is worth many sightings.
  belief.see(2, Vec2{4.9, 3.0}, 21.0, params);
  EXPECT_LT(belief.where(2).x, 4.81);
}

}  // namespace
}  // namespace cobuild::physics::box2d::control
