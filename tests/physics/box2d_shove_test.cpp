// How the survivors shove a crashed robot off their block's lanes (issue 3, "A crashed robot
// stops dead and stays as an obstacle"): who comes to the shove, and when it is given up (the
// shove's clocks, driven step by step).
#include <gtest/gtest.h>

#include <cmath>

#include "box2d/behaviours.hpp"
#include "box2d/box2d_world.hpp"
#include "box2d_test_world.hpp"

namespace cobuild::physics::box2d {
namespace {

constexpr double kStep = 1.0 / 60.0;  // s, one physics step

// Runs `clock` from `from` to `to` with a member at work every step, the body `way_left` from out
// of the way, and the column driving into it when `engaged(t)`. Returns when the shove got
// nowhere, or -1 if it never did in that time.
template <typename Engaged>
double gets_nowhere_at(ShoveClock& clock, double from, double to, double way_left,
                       Engaged engaged) {
  for (double t = from; t < to; t += kStep) {
    if (shove_gets_nowhere(clock, t, way_left, engaged(t))) return t;
  }
  return -1.0;
}

// A shove begun at 0 s whose body stays 1 m from out of the way: when it is given up (-1: not
// within `until` s).
template <typename Engaged>
double still_body_given_up_at(double until, Engaged engaged) {
  ShoveClock clock;
  restart_shove_clock(clock, 0.0, 1.0);
  return gets_nowhere_at(clock, 0.0, until, 1.0, engaged);
}

TEST(Box2dShoveClock, ColumnDrivingIntoABodyThatDoesNotMoveGivesUpAfterTheStallTime) {
  const double at = still_body_given_up_at(100.0, [](double) { return true; });
  EXPECT_NEAR(at, kShoveStall, 2.0 * kStep);
}

TEST(Box2dShoveClock, StallClockStandsWhileTheColumnMakesItsWayToTheBody) {
  // 15 s on the way, then driving into it: given up after the stall time of driving.
  const double at = still_body_given_up_at(100.0, [](double t) { return t >= 15.0; });
  EXPECT_NEAR(at, 15.0 + kShoveStall, 2.0 * kStep);
}

TEST(Box2dShoveClock, ShoveWhoseColumnNeverGetsThereIsGivenUpAfterTheLineUpTime) {
  const double at = still_body_given_up_at(100.0, [](double) { return false; });
  EXPECT_NEAR(at, kShoveLineUp, 2.0 * kStep);
}

TEST(Box2dShoveClock, ShoveThatGetsNowhereIsGivenUpThoughTheColumnTouchesTheBodyNowAndThen) {
  // The column's head cannot get to its place (seen in a run: the body had slid along the
  // coalition's own block, and the head's place lay in the block's corner). It drives into the
  // body for a second in every ten. Given up once the line-up time has gone by without progress.
  // (The stall clock alone ran a tenth as fast, and the shove went on for the rest of the run.)
  const double at =
      still_body_given_up_at(200.0, [](double t) { return std::fmod(t, 10.0) < 1.0; });
  EXPECT_NEAR(at, kShoveLineUp, 2.0 * kStep);
}

TEST(Box2dShoveClock, BodyThatKeepsComingOffIsNeverGivenUp) {
  // Its way out shrinks by 0.1 m every 15 s while the column drives into it: both clocks restart
  // each time.
  ShoveClock clock;
  restart_shove_clock(clock, 0.0, 2.0);
  for (double t = 0.0; t < 200.0; t += kStep) {
    const double way_left = 2.0 - 0.101 * std::floor(t / 15.0);
    ASSERT_FALSE(shove_gets_nowhere(clock, t, way_left, true)) << "given up at " << t << " s";
  }
}

TEST(Box2dShoveClock, BodyWhoseWayOutGrowsMakesNoProgress) {
  // Driven the wrong way, or dragged along a block's face: its way out grows, never shrinks.
  ShoveClock clock;
  restart_shove_clock(clock, 0.0, 0.5);
  double at = -1.0;
  for (double t = 0.0; t < 100.0 && at < 0.0; t += kStep) {
    if (shove_gets_nowhere(clock, t, 0.5 + 0.01 * t, true)) at = t;
  }
  EXPECT_NEAR(at, kShoveStall, 2.0 * kStep);
}

TEST(Box2dShoveClock, CoalitionBackAtTheShoveAfterABreakStartsItsClocksAfresh) {
  // 15 s of driving into it, away for 30 s, then back: given up only after the stall time more.
  ShoveClock clock;
  restart_shove_clock(clock, 0.0, 1.0);
  const auto driving = [](double) { return true; };
  ASSERT_LT(gets_nowhere_at(clock, 0.0, 15.0, 1.0, driving), 0.0);
  const double at = gets_nowhere_at(clock, 45.0, 200.0, 1.0, driving);
  EXPECT_NEAR(at, 45.0 + kShoveStall, 2.0 * kStep);
}

TEST(Box2dShoveClock, MemberAtTheTaskWithNoShoveOnKeepsTheClockTended) {
  // The coalition worked at the task (no shove on) until the shove began: nothing restarts then,
  // so a shove begun with the body still keeps its start.
  ShoveClock clock;
  for (double t = 0.0; t < 10.0; t += kStep)
    tend_without_shove(clock, t);
  restart_shove_clock(clock, 10.0, 1.0);
  const double at = gets_nowhere_at(clock, 10.0, 100.0, 1.0, [](double) { return true; });
  EXPECT_NEAR(at, 10.0 + kShoveStall, 2.0 * kStep);
}

TEST(Box2dShoveClock, BodyPinnedAgainstABlockIsGivenUpAfterThePushStallTime) {
  // Seen in 0.5/2/91: a column shoved a body north past a B's corner; rolling as it went, the
  // body drifted onto the corner and stuck there, and the column drove into it for the full
  // stall time (20 s) before it gave up, while the B behind it stood.
  ShoveClock clock;
  restart_shove_clock(clock, 0.0, 1.0);
  double at = -1.0;
  for (double t = 0.0; t < 100.0 && at < 0.0; t += kStep) {
    if (shove_gets_nowhere(clock, t, 1.0, true, true)) at = t;
  }
  EXPECT_NEAR(at, kPinnedStall, 2.0 * kStep);
  EXPECT_LT(kPinnedStall, kShoveStall);
  // The clock stands while the column makes its way there, pinned body or not.
  ShoveClock waiting;
  restart_shove_clock(waiting, 0.0, 1.0);
  at = -1.0;
  for (double t = 0.0; t < 100.0 && at < 0.0; t += kStep) {
    if (shove_gets_nowhere(waiting, t, 1.0, t >= 10.0, true)) at = t;
  }
  EXPECT_NEAR(at, 10.0 + kPinnedStall, 2.0 * kStep);
}

TEST(Box2dShoveClock, BodyIsPinnedOnlyWhenPressedAgainstABlockAlongTheShove) {
  // A crashed robot resting against a B's south face: pinned for a shove north (into the B) or
  // north-east, not for one south or east (along the face), and not with no block touching.
  WorldModel world = testing::open_world();
  testing::add_robot(world, Pose2{6.0, 5.0 - 0.4 - 0.25, 0.0});
  testing::add_robot(world, Pose2{9.0, 3.0, 0.0});  // touches nothing
  testing::add_block(world, kBlockB, Vec2{6.0, 5.0}, Vec2{1.0, 5.0});
  PhysicsWorld physics = build_world(world, {Vec2{6.0, 5.0}});
  physics.world->Step(1.0f / 60.0f, 8, 3);
  const b2Body& against = *physics.robots[0].body;
  ASSERT_TRUE(pinned_against_block(against, Vec2{0.0, 1.0}));
  EXPECT_TRUE(pinned_against_block(against, Vec2{std::sqrt(0.5), std::sqrt(0.5)}));
  EXPECT_FALSE(pinned_against_block(against, Vec2{0.0, -1.0}));
  EXPECT_FALSE(pinned_against_block(against, Vec2{1.0, 0.0}));
  EXPECT_FALSE(pinned_against_block(*physics.robots[1].body, Vec2{0.0, 1.0}));
}

TEST(Box2dShoveColumn, MemberHoldingTheBlockForItsPartnersDoesNotCountForTheColumn) {
  // Seen in a run (0.2 loss, 2 crashes, seed 91): a B's pusher held the B for its partner, who
  // counted it for the column, set off alone to shove a body in the site that takes two, and
  // drove into it for the shove's stall time while the B stood.
  EXPECT_FALSE(may_join_shove(PushPhase::hold));
  EXPECT_FALSE(may_join_shove(PushPhase::settle));
  EXPECT_FALSE(may_join_shove(PushPhase::back_off));
  EXPECT_FALSE(may_join_shove(PushPhase::done));
  for (PushPhase phase : {PushPhase::approach, PushPhase::align, PushPhase::ready, PushPhase::push,
                          PushPhase::paused}) {
    EXPECT_TRUE(may_join_shove(phase)) << static_cast<int>(phase);
  }
}

}  // namespace
}  // namespace cobuild::physics::box2d
