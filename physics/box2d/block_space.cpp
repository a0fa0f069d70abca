// Blocks and slots: whether a robot knows a slot built, and whether a disc (a robot, a crashed
// robot's body) overlaps a block, a slot still to be built or its straight run in.
#include <algorithm>
#include <cmath>

#include "box2d/behaviour_internal.hpp"

namespace cobuild::physics::box2d {

void note_known_built(const BehaviourContext& ctx, RobotRuntime& robot) {
  robot.known_built.assign(ctx.model.objects.size(), false);
  for (coord::TaskId id : robot.command.completed) {
    const coord::Task& task = ctx.mission.tasks[static_cast<std::size_t>(id)];
    if (task.kind == coord::TaskKind::push) robot.known_built[task.object] = true;
  }
}

bool slot_built(const BehaviourContext& ctx, const RobotRuntime& robot, const ObjectSpec& object) {
  const auto index = static_cast<std::size_t>(object.id);
  if (index < robot.known_built.size() && robot.known_built[index]) return true;
  const Vec2 at = slot_of(ctx.model, object).position;
  const double tolerance = site_of(ctx.model, object).tolerance;
  for (const RobotRuntime::SeenBlock& seen : robot.seen_blocks) {
    if (ctx.time - seen.seen <= robot.behaviour->perception.block_memory &&
        dist(seen.at, at) < tolerance)
      return true;
  }
  return false;
}

bool in_slot_of(const BehaviourContext& ctx, const ObjectSpec& object, Vec2 q, double radius) {
  const SlotSpec& slot = slot_of(ctx.model, object);
  const Vec2 half = kind_of(ctx.model, object).half_extent;
  Vec2 d{q.x - slot.position.x, q.y - slot.position.y};
  if (slot.angle != 0.0) d = rotate(d, -slot.angle);  // in the frame of the block as placed
  return std::abs(d.x) < half.x + radius + 0.05 && std::abs(d.y) < half.y + radius + 0.05;
}

bool in_unbuilt_slot(const BehaviourContext& ctx, const RobotRuntime& robot, Vec2 q,
                     double radius) {
  for (const ObjectSpec& object : ctx.model.objects) {
    if (!slot_built(ctx, robot, object) && in_slot_of(ctx, object, q, radius)) return true;
  }
  return false;
}

bool on_unbuilt_entry_lane(const BehaviourContext& ctx, const RobotRuntime& robot, Vec2 q,
                           double radius) {
  const double pusher = ctx.model.robot_kinds[0].radius;
  for (const coord::Task& task : ctx.mission.tasks) {
    if (task.kind != coord::TaskKind::push) continue;
    const ObjectSpec& object = ctx.model.objects[task.object];
    if (slot_built(ctx, robot, object)) continue;
    const Vec2 slot = slot_of(ctx.model, object).position;
    const BlockKindSpec& spec = kind_of(ctx.model, object);
    const Vec2 axis = ctx.entry_axes[static_cast<std::size_t>(task.object)];
    const double run = entry_run(site_of(ctx.model, object), slot, axis);
    const double across_half =
        std::abs(axis.x) * spec.half_extent.y + std::abs(axis.y) * spec.half_extent.x;
    const double formation_half = (task.required_robots - 1) / 2.0 * (2.0 * pusher + 0.06) + pusher;
    const double half_width = std::max(across_half, formation_half) + radius + kShoveClear;
    const double along = (q.x - slot.x) * axis.x + (q.y - slot.y) * axis.y;
    const double across = std::abs((q.x - slot.x) * axis.y - (q.y - slot.y) * axis.x);
    if (along > 0.0 && along < run && across < half_width) return true;
  }
  return false;
}

namespace {

// How far `at` lies beyond block `b`'s outline along each of the block's own axes (m, >= 0).
Vec2 gaps_to_block(const BehaviourContext& ctx, int b, Vec2 at) {
  const Vec2 half = block_spec(ctx, b).half_extent;
  const b2Vec2 local = ctx.physics.blocks[static_cast<std::size_t>(b)]->GetLocalPoint(to_b2(at));
  return Vec2{std::max(0.0, std::abs(local.x) - half.x), std::max(0.0, std::abs(local.y) - half.y)};
}

}  // namespace

double distance_to_block(const BehaviourContext& ctx, int b, Vec2 at) {
  const Vec2 gap = gaps_to_block(ctx, b, at);
  return std::hypot(gap.x, gap.y);
}

bool clear_of_blocks(const BehaviourContext& ctx, Vec2 at, double radius, bool built_only) {
  // The distance is at least the larger gap, so a gap clearly beyond the radius (by far more than
  // hypot's rounding) decides without the square root; the rest take the same hypot as
  // distance_to_block.
  const double beyond = radius + std::abs(radius) * 1e-9 + 1e-12;  // m
  for (std::size_t b = 0; b < ctx.physics.blocks.size(); ++b) {
    if (built_only && !ctx.block_in_site(static_cast<int>(b))) continue;
    const Vec2 gap = gaps_to_block(ctx, static_cast<int>(b), at);
    if (gap.x > beyond || gap.y > beyond) continue;
    if (std::hypot(gap.x, gap.y) < radius) return false;
  }
  return true;
}

}  // namespace cobuild::physics::box2d
