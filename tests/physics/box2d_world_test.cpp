// The Box2D world cobuild builds: a step makes no clock calls (Box2D's own profile timers are
// replaced, box2d_world.cpp), so stepping costs only the simulation.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace cobuild::physics
