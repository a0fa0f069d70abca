// The sensors' shortcuts give what the world's own ray casts give: the camera's probe cast at its
// target (cast_ray_at), and the sonar ring of a robot standing still, which reuses the echoes of
// cones whose nearby shapes have not changed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "box2d/box2d_world.hpp"
#include "box2d/sensors.hpp"
#include "box2d_test_world.hpp"

namespace cobuild::physics {
namespace {

using testing::add_block;
using testing::add_robot;
using testing::open_world;

// 30 robots and 9 blocks pushed for 20 sub-steps, so that they jostle, turn and touch.
struct Crowd {
  WorldModel model;
  box2d::PhysicsWorld physics;
};
Crowd crowd() {
  Crowd c;
  c.model = open_world();
  for (int i = 0; i < 30; ++i) {
    add_robot(c.model, Pose2{1.0 + 0.6 * (i % 15), 2.0 + 0.6 * (i / 15), 0.3 * i});
  }
  for (int i = 0; i < 9; ++i) {
    add_block(c.model, i % 3, Vec2{1.5 + 1.2 * i, 4.2}, Vec2{1.5 + 1.2 * i, 9.0});
  }
  std::vector<Vec2> starts;
  for (const ObjectSpec& object : c.model.objects)
    starts.push_back(object.region.center);
  c.physics = box2d::build_world(c.model, starts);
  for (int i = 0; i < 20; ++i) {
    for (const box2d::RobotBody& robot : c.physics.robots) {
      robot.body->ApplyForceToCenter(b2Vec2(30.0f, 60.0f), true);
    }
    c.physics.world->Step(1.0f / 60.0f, 8, 3);
  }
  return c;
}

// From every robot towards every other body, through their centres and past their sides: where
// the world's ray cast first hits the target, cast_ray_at gives that very hit; where it does not,
// cast_ray_at gives no hit on the target.
TEST(Box2dSensingShortcut, ACastAtATargetGivesTheWorldsHitWhenThatIsTheTarget) {
  Crowd c = crowd();
  std::vector<b2Body*> targets;
  for (const box2d::RobotBody& robot : c.physics.robots)
    targets.push_back(robot.body);
  targets.insert(targets.end(), c.physics.blocks.begin(), c.physics.blocks.end());
  int seen = 0;
  int hidden = 0;
  for (const box2d::RobotBody& robot : c.physics.robots) {
    const b2Vec2 eye = robot.body->GetPosition();
    for (b2Body* target : targets) {
      if (target == robot.body) continue;
      const box2d::BodyRef ref = box2d::body_ref(target);
      const b2Vec2 d = target->GetPosition() - eye;
      for (float side : {-0.3f, -0.1f, 0.0f, 0.1f, 0.3f}) {
        const b2Vec2 aim = d + side * b2Vec2(-d.y, d.x);
        const b2Vec2 end = eye + (6.0f / aim.Length()) * aim;
        const box2d::RayHit world = box2d::cast_ray(*c.physics.world, eye, end, robot.body);
        const box2d::RayHit at =
            box2d::cast_ray_at(*c.physics.world, eye, end, robot.body, *target);
        const bool on_target =
            world.hit && world.what.tag == ref.tag && world.what.index == ref.index;
        if (on_target) {
          ++seen;
          ASSERT_TRUE(at.hit);
          EXPECT_EQ(at.distance, world.distance);
          EXPECT_EQ(at.what.tag, ref.tag);
          EXPECT_EQ(at.what.index, ref.index);
        } else {
          ++hidden;
          EXPECT_FALSE(at.hit && at.what.tag == ref.tag && at.what.index == ref.index);
        }
      }
    }
  }
  EXPECT_GT(seen, 100);
  EXPECT_GT(hidden, 100);
}

// Each transducer's echo as the world's ray casts find it: the nearest first hit of its cone's
// rays from the rim (no noise, no dropouts).
std::vector<double> world_ring(const b2World& world, const b2Body& body, const RobotKind& kind) {
  std::vector<double> ranges;
  for (double bearing : box2d::sonar_bearings(kind.sonar.transducers)) {
    const double heading = body.GetAngle() + bearing;
    const b2Vec2 mount =
        body.GetPosition() + b2Vec2(static_cast<float>(kind.radius * std::cos(heading)),
                                    static_cast<float>(kind.radius * std::sin(heading)));
    double nearest = kind.sonar.max_range;
    const int rays = kind.sonar.rays_per_cone;
    for (int i = 0; i < rays; ++i) {
      const double a = heading + kind.sonar.cone * (static_cast<double>(i) / (rays - 1) - 0.5);
      const b2Vec2 end = mount + b2Vec2(static_cast<float>(kind.sonar.max_range * std::cos(a)),
                                        static_cast<float>(kind.sonar.max_range * std::sin(a)));
      const box2d::RayHit hit = box2d::cast_ray(world, mount, end, &body);
      if (hit.hit) nearest = std::min(nearest, hit.distance);
    }
    ranges.push_back(std::clamp(nearest, kind.sonar.min_range, kind.sonar.max_range));
  }
  return ranges;
}

// A robot held in its pose fires its ring while the crowd around it moves: every ring reads what
// the world's ray casts find at that moment, the cones towards moved bodies as well as the rest.
TEST(Box2dSensingShortcut, ARingFiredStandingStillFollowsTheCrowdMovingAroundIt) {
  Crowd c = crowd();
  RobotKind kind = c.model.robot_kinds[0];
  kind.sonar.noise_stddev = 0.0;
  kind.sonar.dropout = 0.0;
  b2Body& still = *c.physics.robots[7].body;
  const b2Vec2 position = still.GetPosition();
  const float angle = still.GetAngle();
  coord::Rng rng(5);
  int changed = 0;
  std::vector<double> before;
  for (int round = 0; round < 12; ++round) {
    const std::vector<double> expected = world_ring(*c.physics.world, still, kind);
    const std::vector<SonarReading> ring = box2d::read_sonar(*c.physics.world, still, kind, rng);
    ASSERT_EQ(ring.size(), expected.size());
    for (std::size_t i = 0; i < ring.size(); ++i) {
      EXPECT_EQ(ring[i].range, expected[i]) << "round " << round << ", transducer " << i;
    }
    if (!before.empty() && before != expected) ++changed;
    before = expected;
    // Every other round the others move; the still robot is put back exactly where it was.
    if (round % 2 == 1) {
      for (const box2d::RobotBody& robot : c.physics.robots) {
        if (robot.body != &still) robot.body->ApplyForceToCenter(b2Vec2(-80.0f, 40.0f), true);
      }
      for (int i = 0; i < 10; ++i)
        c.physics.world->Step(1.0f / 60.0f, 8, 3);
      still.SetTransform(position, angle);
      still.SetLinearVelocity(b2Vec2(0.0f, 0.0f));
      still.SetAngularVelocity(0.0f);
    }
  }
  EXPECT_GT(changed, 2);  // the crowd's moves did change what the ring hears
}

}  // namespace
}  // namespace cobuild::physics
