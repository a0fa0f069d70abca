// The box2d robots' controllers on synthetic percepts (physics/box2d/control): no Box2D world,
// a fake port that hands out paths and sonar readings and records what was asked.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "box2d/control/keep_clear.hpp"
#include "box2d/control/navigator.hpp"
#include "box2d/control/robot_set.hpp"
#include "box2d_test_world.hpp"
#include "cobuild/physics/backend.hpp"

namespace cobuild::physics::box2d::control {
namespace {

RobotKind pioneer() {
  RobotKind kind;
  kind.radius = 0.25;
  kind.wheel_base = 0.4;
  kind.max_wheel_speed = 0.5;
  return kind;
}

SonarReading echo(double angle, double range) {
  SonarReading r;
  r.angle = angle;
  r.range = range;
  r.hit = true;
  return r;
}

class FakePort final : public ControlPort {
 public:
  std::optional<std::vector<Vec2>> path;
  std::vector<SonarReading> front;
  std::vector<SonarReading> ring;
  int plans = 0;
  int plans_with_robots = 0;
  int front_firings = 0;
  int ring_firings = 0;
  std::optional<std::vector<Vec2>> plan_path(Vec2 from, Vec2 goal, bool with_robots,
                                             const std::vector<Vec2>&) override {
    ++plans;
    plans_with_robots += with_robots ? 1 : 0;
    if (!path) return std::nullopt;
    std::vector<Vec2> p = *path;
    p.insert(p.begin(), from);
    p.push_back(goal);
    return p;
  }
  std::vector<SonarReading> fire_front_sonar() override {
    ++front_firings;
    return front;
  }
  std::vector<SonarReading> fire_sonar_ring() override {
    ++ring_firings;
    return ring;
  }
};

struct Robot {
  RobotKind kind = pioneer();
  std::vector<SonarReading> sonar;
  double next_sonar = 0.0;
  coord::Rng rng{7};
  Navigation nav;
  NavigationSelf self(Pose2 pose) { return NavigationSelf{pose, kind, sonar, next_sonar, rng}; }
};

constexpr double kDt = 1.0 / 60.0;  // s

TEST(Navigator, SteersForTheNextWaypointOfItsPlannedPathAndArrives) {
  Robot robot;
  FakePort port;
  port.path = std::vector<Vec2>{{0.0, 2.0}};  // an L: up first, then across
  const BehaviourParams params;
  DriveCommand out;
  NavigationSelf self = robot.self(Pose2{0.0, 0.0, 0.0});
  EXPECT_FALSE(navigate(robot.nav, self, port, params, 0.0, {2.0, 2.0}, 0.2, {}, out));
  EXPECT_EQ(port.plans, 1);
  EXPECT_GT(out.turn, 0.0) << "facing east, the first waypoint is north: it turns left";
  // Past the corner, it heads for the goal.
  NavigationSelf at_corner = robot.self(Pose2{0.0, 1.9, 0.0});
  navigate(robot.nav, at_corner, port, params, 0.1, {2.0, 2.0}, 0.2, {}, out);
  EXPECT_GT(out.forward, 0.0);
  EXPECT_NEAR(out.turn, 0.0, 0.2);
  EXPECT_EQ(port.plans, 1) << "the goal did not move: no new plan";
  NavigationSelf there = robot.self(Pose2{1.9, 2.0, 0.0});
  EXPECT_TRUE(navigate(robot.nav, there, port, params, 0.2, {2.0, 2.0}, 0.2, {}, out));
  EXPECT_EQ(out.forward, 0.0);
}

TEST(Navigator, JammedForTheJamTimeBacksOffThenPlansAroundRobots) {
  Robot robot;
  FakePort port;
  port.path = std::vector<Vec2>{};
  BehaviourParams params;
  params.navigation.jam_time = 2.0;
  DriveCommand out;
  double t = 0.0;
  // Pressed against something unseen: it never gets nearer.
  for (; t < 2.0 + 2 * kDt; t += kDt) {
    NavigationSelf self = robot.self(Pose2{0.0, 0.0, 0.0});
    navigate(robot.nav, self, port, params, t, {5.0, 0.0}, 0.2, {}, out);
  }
  EXPECT_EQ(robot.nav.jams, 1);
  NavigationSelf self = robot.self(Pose2{0.0, 0.0, 0.0});
  navigate(robot.nav, self, port, params, t, {5.0, 0.0}, 0.2, {}, out);
  EXPECT_LT(out.forward, 0.0) << "it reverses out of the jam";
  EXPECT_LE(std::abs(out.turn), params.navigation.backoff_turn);
  EXPECT_EQ(port.plans_with_robots, 0);
  // After the back-off it plans again, with the robots close by on its map.
  t += params.navigation.backoff_time;
  navigate(robot.nav, self, port, params, t, {5.0, 0.0}, 0.2, {}, out);
  EXPECT_EQ(port.plans_with_robots, 1);
  EXPECT_GT(out.forward, 0.0);
}

TEST(Navigator, TheSceneJamTimeIsTheOneItWaits) {
  for (const double jam_time : {1.0, 4.0}) {
    Robot robot;
    FakePort port;
    port.path = std::vector<Vec2>{};
    BehaviourParams params;
    params.navigation.jam_time = jam_time;
    DriveCommand out;
    double jammed_at = -1.0;
    for (double t = 0.0; t < 6.0 && jammed_at < 0.0; t += kDt) {
      NavigationSelf self = robot.self(Pose2{0.0, 0.0, 0.0});
      navigate(robot.nav, self, port, params, t, {5.0, 0.0}, 0.2, {}, out);
      if (robot.nav.jams > 0) jammed_at = t;
    }
    EXPECT_NEAR(jammed_at, jam_time, 2 * kDt) << "jam_time " << jam_time;
  }
}

TEST(Navigator, BendsAwayFromAForwardEchoAndFiresItsSonarAtItsOwnRate) {
  Robot robot;
  FakePort port;
  port.path = std::vector<Vec2>{};
  port.front = {echo(0.3, 0.2)};  // close, a little to the left
  const BehaviourParams params;
  DriveCommand out;
  for (double t = 0.0; t < 1.0 - 1e-9; t += kDt) {
    NavigationSelf self = robot.self(Pose2{0.0, 0.0, 0.0});
    navigate(robot.nav, self, port, params, t, {5.0, 0.0}, 0.2, {}, out);
  }
  EXPECT_LT(out.turn, 0.0) << "the echo is on the left: it turns right";
  EXPECT_LT(out.forward, params.drive.travel_speed * robot.kind.max_wheel_speed * 0.9);
  // 1 s of steps at a 0.2 s period.
  EXPECT_EQ(port.front_firings, 5);
}

TEST(Navigator, IgnoresEchoesNearItsGoal) {
  Robot robot;
  FakePort port;
  port.path = std::vector<Vec2>{};
  port.front = {echo(0.3, 0.2)};
  const BehaviourParams params;
  DriveCommand out;
  NavigationSelf self = robot.self(Pose2{0.0, 0.0, 0.0});
  navigate(robot.nav, self, port, params, 0.0, {0.8, 0.0}, 0.2, {}, out);
  EXPECT_EQ(port.front_firings, 0);
  EXPECT_NEAR(out.turn, 0.0, 1e-9);
}

TEST(KeepClear, BacksAwayFromAnEchoAndStandsStillWhenNothingIsClose) {
  Robot robot;
  FakePort port;
  WorldModel model;
  const GridMap map(model, 0.1, 0.3);
  port.ring = {echo(std::numbers::pi, 0.2)};  // something closing in from behind
  NavigationSelf behind = robot.self({5.0, 5.0, 0.0});
  DriveCommand out = keep_clear(robot.nav, behind, port, model, map, 0.0);
  EXPECT_GT(out.forward, 0.0) << "it drives forwards, away from the echo behind";
  EXPECT_EQ(port.ring_firings, 1);
  // Nothing close: it stands still (and fires its ring again only after the period).
  port.ring = {echo(0.0, 2.0)};
  robot.next_sonar = 0.0;
  NavigationSelf self = robot.self({5.0, 5.0, 0.0});
  out = keep_clear(robot.nav, self, port, model, map, 0.1);
  EXPECT_EQ(out.forward, 0.0);
  EXPECT_EQ(out.turn, 0.0);
  out = keep_clear(robot.nav, self, port, model, map, 0.2);
  EXPECT_EQ(port.ring_firings, 2);
}

TEST(KeepClear, LeavesASiteForItsNearestFreeCornerFirst) {
  Robot robot;
  FakePort port;
  port.path = std::vector<Vec2>{};
  WorldModel model;
  SiteSpec site;
  site.area = Rect{{10.0, 10.0}, {1.0, 1.0}};
  model.sites.push_back(site);
  const GridMap map(model, 0.1, 0.3);
  // Inside the site, nearest its north-east corner: it heads there, not away from echoes.
  NavigationSelf self = robot.self({10.5, 10.5, std::numbers::pi / 4});
  const DriveCommand out = keep_clear(robot.nav, self, port, model, map, 0.0);
  EXPECT_EQ(port.plans, 1);
  EXPECT_EQ(port.ring_firings, 0);
  EXPECT_GT(out.forward, 0.0);
  EXPECT_NEAR(robot.nav.goal.x, 10.0 + 1.0 + 1.0 + 0.5, 1e-9);
  EXPECT_NEAR(robot.nav.goal.y, 10.0 + 1.0 + 1.0 + 0.5, 1e-9);
}

TEST(RobotSet, HoldsAnyIdsOnceInAscendingOrder) {
  RobotSet set;
  EXPECT_TRUE(set.empty());
  for (coord::RobotId id : {999, 70, 6, 70, 0, 1023})
    set.insert(id);
  EXPECT_EQ(set.ids(), (std::vector<coord::RobotId>{0, 6, 70, 999, 1023}));
  EXPECT_TRUE(set.contains(70));
  EXPECT_TRUE(set.contains(6));
  // 6 + 64 and 70 - 64: a 64-bit mask would alias them.
  EXPECT_FALSE(set.contains(134));
  RobotSet seventy;
  seventy.insert(70);
  RobotSet six;
  six.insert(6);
  EXPECT_NE(seventy, six);
  EXPECT_FALSE(six.contains(70));
}

TEST(Navigator, PlansAgainWhenTheRobotsStandingChangeButNotForTheirNoise) {
  Robot robot;
  FakePort port;
  port.path = std::vector<Vec2>{{0.0, 2.0}};
  const BehaviourParams params;
  DriveCommand out;
  const std::vector<Vec2> standing{{1.0, 1.0}, {2.0, 1.0}};
  NavigationSelf self = robot.self(Pose2{0.0, 0.0, 0.0});
  navigate(robot.nav, self, port, params, 0.0, {2.0, 2.0}, 0.2, standing, out);
  // The same robots sensed again, a few centimetres off and in the other order.
  navigate(robot.nav, self, port, params, 0.1, {2.0, 2.0}, 0.2, {{2.05, 1.0}, {1.0, 0.97}}, out);
  EXPECT_EQ(port.plans, 1) << "the same robots standing: no new plan";
  const std::vector<Vec2> moved{{1.0, 1.0}, {2.0, 2.0}};
  navigate(robot.nav, self, port, params, 0.2, {2.0, 2.0}, 0.2, moved, out);
  EXPECT_EQ(port.plans, 2) << "one of them a metre on: a new plan";
  navigate(robot.nav, self, port, params, 0.3, {2.0, 2.0}, 0.2, {{1.0, 1.0}}, out);
  EXPECT_EQ(port.plans, 3) << "one fewer: a new plan";
  EXPECT_EQ(robot.nav.standing.size(), 1u);
}

TEST(Navigator, StandingRobotsChangeByCountOrByOneOutOfReachOfTheOthers) {
  using cobuild::physics::box2d::control::standing_changed;
  EXPECT_FALSE(standing_changed({}, {}, 0.4));
  EXPECT_TRUE(standing_changed({}, {{0.0, 0.0}}, 0.4));
  EXPECT_FALSE(standing_changed({{0.0, 0.0}, {1.0, 0.0}}, {{1.1, 0.0}, {0.0, 0.1}}, 0.4));
  EXPECT_TRUE(standing_changed({{0.0, 0.0}, {1.0, 0.0}}, {{0.0, 0.0}, {1.5, 0.0}}, 0.4));
}

TEST(DriveControl, WrapsAnyAngleIntoAHalfTurnEitherWay) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.5), 0.5);
  EXPECT_NEAR(wrap_angle(3.0 * std::numbers::pi + 0.25), -std::numbers::pi + 0.25, 1e-12);
  EXPECT_NEAR(wrap_angle(-9.0 * std::numbers::pi - 0.5), std::numbers::pi - 0.5, 1e-9);
  const double huge = wrap_angle(1e9);
  EXPECT_LE(std::abs(huge), std::numbers::pi);
  EXPECT_NEAR(std::sin(huge), std::sin(1e9), 1e-6);
}

}  // namespace
}  // namespace cobuild::physics::box2d::control

namespace cobuild::physics {
namespace {

using testing::add_block;
using testing::add_robot;
using testing::distance;
using testing::open_world;
using testing::push_command;

// Distance robot 0 covers in `steps` steps going to push an A across an open world, its travel
// speed `travel_speed` of its top speed.
double covered_at_travel_speed(double travel_speed, int steps) {
  WorldModel world = open_world();
  add_block(world, kBlockA, Vec2{12.0, 6.0}, Vec2{2.5, 6.0});
  add_robot(world, Pose2{3.0, 6.0, 0.0});
  world.behaviour.drive.travel_speed = travel_speed;
  const coord::Mission mission = testing::find_and_push_mission(world);
  auto backend = make_box2d_backend(world, mission, 5);
  std::vector<coord::Command> commands = {push_command(1, 1, 0, 0, Vec2{12.0, 6.0})};
  for (int step = 0; step < steps; ++step) {
    testing::relay(*backend, mission, commands);
    backend->act(commands, nullptr);
  }
  return distance(Vec2{3.0, 6.0}, backend->snapshot().robots[0].pose);
}

TEST(Box2dBehaviourParams, TheScenesTravelSpeedIsTheSpeedItsRobotsTravelAt) {
  const double slow = covered_at_travel_speed(0.3, 6);
  const double fast = covered_at_travel_speed(0.9, 6);
  EXPECT_GT(slow, 0.5) << "it did not set off";
  EXPECT_GT(fast, 2.0 * slow);
}

}  // namespace
}  // namespace cobuild::physics
