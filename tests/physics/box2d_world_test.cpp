// The Box2D world cobuild builds: a step makes no clock calls (Box2D's own profile timers are
// replaced, box2d_world.cpp), so stepping costs only the simulation; the shapes gathered around a
// robot give its rays the world's own nearest hits.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "box2d/box2d_world.hpp"
#include "box2d_test_world.hpp"

namespace cobuild::physics {
namespace {

using testing::add_block;
using testing::add_robot;
using testing::open_world;

TEST(Box2dWorld, AStepMakesNoClockCallsSoItsProfileReadsZero) {
  WorldModel model = open_world();
  for (int i = 0; i < 40; ++i) {
    add_robot(model, Pose2{1.0 + 0.6 * (i % 20), 2.0 + 0.6 * (i / 20), 0.0});
  }
  for (int i = 0; i < 12; ++i) {
    add_block(model, 1, Vec2{1.5 + 1.2 * i, 6.0}, Vec2{1.5 + 1.2 * i, 9.0});
  }
  std::vector<Vec2> starts;
  for (const ObjectSpec& object : model.objects)
    starts.push_back(object.region.center);
  box2d::PhysicsWorld physics = box2d::build_world(model, starts);
  ASSERT_GT(physics.world->GetBodyCount(), 50);
  for (int i = 0; i < 30; ++i) {
    for (const box2d::RobotBody& robot : physics.robots) {
      robot.body->ApplyForceToCenter(b2Vec2(40.0f, 5.0f), true);
    }
    physics.world->Step(1.0f / 60.0f, 8, 3);
  }
  // Box2D's own timers would have measured this step in milliseconds: tens of microseconds at
  // the least for 50 bodies in contact.
  const b2Profile& profile = physics.world->GetProfile();
  EXPECT_EQ(profile.step, 0.0f);
  EXPECT_EQ(profile.solve, 0.0f);
  EXPECT_EQ(profile.collide, 0.0f);
}

// 40 robots and 12 blocks of every kind, pushed for 20 sub-steps so that they jostle, turn and
// come to touch, beside the arena's walls.
box2d::PhysicsWorld jostled_crowd() {
  WorldModel model = open_world();
  for (int i = 0; i < 40; ++i) {
    add_robot(model, Pose2{1.0 + 0.6 * (i % 20), 2.0 + 0.6 * (i / 20), 0.3 * i});
  }
  for (int i = 0; i < 12; ++i) {
    add_block(model, i % 3, Vec2{1.5 + 1.2 * i, 6.0}, Vec2{1.5 + 1.2 * i, 9.0});
  }
  std::vector<Vec2> starts;
  for (const ObjectSpec& object : model.objects)
    starts.push_back(object.region.center);
  box2d::PhysicsWorld physics = box2d::build_world(model, starts);
  for (int i = 0; i < 20; ++i) {
    for (const box2d::RobotBody& robot : physics.robots) {
      robot.body->ApplyForceToCenter(b2Vec2(30.0f, 60.0f), true);
    }
    physics.world->Step(1.0f / 60.0f, 8, 3);
  }
  return physics;
}

// The sonar ring's rays are cast against the shapes gathered once around the robot: for any ray
// from inside that square, the first hit lies at exactly the distance the world's own ray cast
// finds, through a crowd of robots and blocks of every kind, turned and touching, and the walls.
TEST(Box2dWorld, NearbyShapesFindTheWorldRayCastsNearestHitExactly) {
  box2d::PhysicsWorld physics = jostled_crowd();
  box2d::NearbyShapes nearby;
  int hits = 0;
  int rays = 0;
  for (const box2d::RobotBody& robot : physics.robots) {
    const b2Vec2 centre = robot.body->GetPosition();
    nearby.gather(*physics.world, centre, 5.4f, robot.body);
    for (int k = 0; k < 96; ++k) {
      const double a = 2.0 * std::numbers::pi * k / 96.0 + 0.01;
      const b2Vec2 from = centre + b2Vec2(static_cast<float>(0.25 * std::cos(a)),
                                          static_cast<float>(0.25 * std::sin(a)));
      const b2Vec2 to = from + b2Vec2(static_cast<float>(5.0 * std::cos(a)),
                                      static_cast<float>(5.0 * std::sin(a)));
      const box2d::RayHit expected = box2d::cast_ray(*physics.world, from, to, robot.body);
      const box2d::RayHit got = nearby.nearest(from, to);
      ++rays;
      ASSERT_EQ(got.hit, expected.hit) << "ray " << k;
      if (!expected.hit) continue;
      ++hits;
      EXPECT_EQ(got.distance, expected.distance) << "ray " << k;
    }
  }
  EXPECT_GT(hits, rays / 2);  // a crowd: most rays meet something
  EXPECT_LT(hits, rays);      // and some reach out of it
}

// A sonar cone's rays after narrowing the gathered shapes to the cone's box: the same nearest
// hits, bit for bit, as the world's ray cast (and so as without narrowing), in the same crowd.
TEST(Box2dWorld, NarrowedToAConesBoxNearbyShapesStillFindTheWorldRayCastsNearestHit) {
  box2d::PhysicsWorld physics = jostled_crowd();
  box2d::NearbyShapes nearby;
  int hits = 0;
  int rays = 0;
  for (const box2d::RobotBody& robot : physics.robots) {
    const b2Vec2 centre = robot.body->GetPosition();
    nearby.gather(*physics.world, centre, 5.4f, robot.body);
    for (int cone = 0; cone < 16; ++cone) {
      const double heading = 2.0 * std::numbers::pi * cone / 16.0 + 0.01;
      const b2Vec2 mount = centre + b2Vec2(static_cast<float>(0.25 * std::cos(heading)),
                                           static_cast<float>(0.25 * std::sin(heading)));
      std::vector<b2Vec2> ends;
      b2Vec2 low = mount;
      b2Vec2 high = mount;
      for (double offset : {-0.13, 0.0, 0.13}) {
        const double a = heading + offset;
        ends.push_back(mount + b2Vec2(static_cast<float>(5.0 * std::cos(a)),
                                      static_cast<float>(5.0 * std::sin(a))));
        low = b2Min(low, ends.back());
        high = b2Max(high, ends.back());
      }
      nearby.narrow(low, high);
      for (const b2Vec2& end : ends) {
        const box2d::RayHit expected = box2d::cast_ray(*physics.world, mount, end, robot.body);
        const box2d::RayHit got = nearby.nearest(mount, end);
        ++rays;
        ASSERT_EQ(got.hit, expected.hit) << "cone " << cone;
        if (!expected.hit) continue;
        ++hits;
        EXPECT_EQ(got.distance, expected.distance) << "cone " << cone;
      }
    }
  }
  EXPECT_GT(hits, rays / 2);
  EXPECT_LT(hits, rays);
}

}  // namespace
}  // namespace cobuild::physics
