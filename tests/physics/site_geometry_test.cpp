// Sites and slots as data: placement respects a slot's orientation modulo the block's symmetry,
// a turned site contains points in its own frame, and box2d's entry lanes follow a turned site's
// axes or a slot's own entry direction.
#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "box2d/control/grid_planner.hpp"
#include "box2d/site.hpp"
#include "box2d_test_world.hpp"
#include "cobuild/physics/world_model.hpp"

namespace cobuild::physics {
namespace {

constexpr double kQuarter = std::numbers::pi / 2;

SiteSpec site_with_slot(double slot_angle) {
  SiteSpec site;
  site.area = Rect{{2.0, 6.0}, {1.0, 2.0}};
  SlotSpec slot;
  slot.position = {2.0, 6.0};
  slot.angle = slot_angle;
  site.slots.push_back(slot);
  return site;
}

TEST(SlotPlacement, ALongBlockFillsATurnedSlotOnlyTurnedModuloAHalfTurn) {
  const SiteSpec site = site_with_slot(kQuarter);
  const SlotSpec& slot = site.slots[0];
  const Vec2 beam{0.4, 0.8};
  EXPECT_TRUE(pose_in_slot(site, slot, beam, {2.0, 6.0, kQuarter}));
  EXPECT_TRUE(pose_in_slot(site, slot, beam, {2.0, 6.0, -kQuarter}));  // the same, end for end
  EXPECT_TRUE(pose_in_slot(site, slot, beam, {2.1, 6.1, kQuarter + 0.3}));
  EXPECT_FALSE(pose_in_slot(site, slot, beam, {2.0, 6.0, 0.0}));  // across the slot
  EXPECT_FALSE(pose_in_slot(site, slot, beam, {2.0, 6.0, kQuarter - 0.9}));
  EXPECT_FALSE(pose_in_slot(site, slot, beam, {2.3, 6.0, kQuarter}));  // beyond the tolerance
}

TEST(SlotPlacement, ASquareBlockFillsAnySlotOrientation) {
  const SiteSpec site = site_with_slot(kQuarter);
  for (const double angle : {0.0, 0.3, 0.78, -1.2, 3.0})
    EXPECT_TRUE(pose_in_slot(site, site.slots[0], {0.3, 0.3}, {2.0, 6.0, angle})) << angle;
}

TEST(SlotPlacement, AngleToleranceIsTheSites) {
  SiteSpec site = site_with_slot(0.0);
  site.angle_tolerance = 0.1;
  EXPECT_TRUE(pose_in_slot(site, site.slots[0], {0.4, 0.8}, {2.0, 6.0, 0.09}));
  EXPECT_FALSE(pose_in_slot(site, site.slots[0], {0.4, 0.8}, {2.0, 6.0, 0.11}));
  EXPECT_FALSE(pose_in_slot(site, site.slots[0], {0.3, 0.3}, {2.0, 6.0, 0.2}));
  EXPECT_TRUE(pose_in_slot(site, site.slots[0], {0.3, 0.3}, {2.0, 6.0, kQuarter + 0.05}));
}

TEST(SiteGeometry, ATurnedSiteContainsPointsInItsOwnFrame) {
  SiteSpec site = site_with_slot(0.0);
  site.angle = kQuarter;  // 4 m along x, 2 m along y
  EXPECT_TRUE(site_contains(site, {3.8, 6.0}));
  EXPECT_FALSE(site_contains(site, {2.0, 7.5}));
  EXPECT_TRUE(site_contains(site, {2.0, 7.5}, 0.6));
}

TEST(EntryLane, FollowsATurnedSitesAxesOrTheSlotsOwnEntry) {
  WorldModel world = testing::open_world();
  const box2d::GridMap map(world, 0.1, 0.5);
  SiteSpec site;
  site.area = Rect{{6.0, 6.0}, {1.0, 2.0}};
  site.angle = std::numbers::pi / 4;
  SlotSpec slot;
  slot.position = {6.0, 6.0};
  // The shortest way out of a 2 m x 4 m area turned by 45 degrees: along its turned x axis.
  const Vec2 out = box2d::slot_entry_direction(map, site, slot);
  EXPECT_NEAR(std::abs(out.x), std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(std::abs(out.y), std::sqrt(0.5), 1e-9);
  EXPECT_GT(out.x * out.y, 0.0) << "the turned x axis runs along (1, 1)";
  EXPECT_NEAR(box2d::entry_run(site, slot.position, out), 1.0 + box2d::kEntryRunUp, 1e-9);
  // A slot's own entry direction wins; the run in reaches the turned area's edge.
  slot.entry = {0.0, -1.0};
  const Vec2 given = box2d::slot_entry_direction(map, site, slot);
  EXPECT_EQ(given.x, 0.0);
  EXPECT_EQ(given.y, 1.0);
  EXPECT_NEAR(box2d::entry_run(site, slot.position, given), std::sqrt(2.0) + box2d::kEntryRunUp,
              1e-9);
}

TEST(SlotPlacement, ABuiltBlockBumpedWithinItsSlotStaysBuiltAndOneKnockedOutDoesNot) {
  const SiteSpec site = site_with_slot(0.0);
  const SlotSpec& slot = site.slots[0];
  const Vec2 half{0.3, 0.3};
  b2World world(b2Vec2(0.0f, 0.0f));
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.position.Set(2.1f, 6.0f);
  b2Body& block = *world.CreateBody(&def);
  block.SetLinearVelocity(b2Vec2(0.3f, 0.0f));  // a bump, faster than resting
  // Not yet built: it must come to rest in the slot first.
  EXPECT_FALSE(box2d::placed_in_slot(block, half, site, slot, false));
  // Built already: the bump leaves it within the tolerance, so it stays built.
  EXPECT_TRUE(box2d::placed_in_slot(block, half, site, slot, true));
  block.SetTransform(b2Vec2(2.3f, 6.0f), 0.0f);  // knocked 0.3 m off, past the 0.25 m tolerance
  EXPECT_FALSE(box2d::placed_in_slot(block, half, site, slot, true));
  block.SetTransform(b2Vec2(2.1f, 6.0f), 0.0f);
  block.SetLinearVelocity(b2Vec2(0.0f, 0.0f));
  EXPECT_TRUE(box2d::placed_in_slot(block, half, site, slot, false));  // at rest in it: built again
}

}  // namespace
}  // namespace cobuild::physics
