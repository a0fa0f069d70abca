// Crashed robots in a coalition's way: which body it has to shove (on its lanes, in a slot still
// to be built or on its run in, on the route of a block that waits), and how far a body has to go
// to be out of the way.
#include <cmath>

#include "box2d/behaviour_internal.hpp"

namespace cobuild::physics::box2d {
namespace {

constexpr double kShoveAhead =
    1.5;  // m before the block's front face a crashed robot is in the way

// Whether a crashed robot of radius `other_radius` at `q` stands on the formation's lanes
// (between the contact and the waiting poses) or just ahead of the block, in its way.
bool on_lanes(const RobotRuntime& robot, const PushGeometry& g, Vec2 q, double other_radius) {
  const Vec2 d{q.x - g.lane_origin.x, q.y - g.lane_origin.y};
  const double depth = d.x * g.face_out.x + d.y * g.face_out.y;
  const double along = d.x * g.face_normal.x + d.y * g.face_normal.y;
  const double clearance = robot.kind->radius + other_radius + kShoveClear;
  const double last_lane = g.first_lane + (g.lanes - 1) * g.lane;
  // Behind the block, where the pushers stand and wait.
  const double rear_face = -(g.reach - robot.kind->radius);
  if (depth > rear_face - other_radius && depth < kReadyGap + clearance &&
      along > g.first_lane - clearance && along < last_lane + clearance) {
    return true;
  }
  // Ahead of it, in the swath the block sweeps.
  return depth > -(2.0 * g.reach + kShoveAhead) && depth <= rear_face - other_radius &&
         std::abs(along) < g.half_width + other_radius + kShoveClear;
}

// Whether a disc of `radius` at `q` lies where another coalition at work on its block (not
// `task`, as the robot heard) stands or will: within its lanes' reach of the block. Those bodies
// are that coalition's to clear.
bool by_another_coalitions_block(const BehaviourContext& ctx, const RobotRuntime& robot,
                                 coord::TaskId task, Vec2 q, double radius) {
  const double pusher = ctx.model.robot_kinds[0].radius;
  for (const coord::BlockClaim& claim : robot.command.claims) {
    const bool known_block =
        claim.block >= 0 && claim.block < static_cast<int>(ctx.physics.blocks.size());
    if (claim.task == task || !known_block || ctx.block_in_site(claim.block)) continue;
    if (distance_to_block(ctx, claim.block, q) < radius + 2.0 * pusher + kReadyGap) return true;
  }
  return false;
}

// Whether crashed robot `body` at `q` lies on the route of a block waiting for the earlier slots,
// outside the site (inside it, the clearing of the unbuilt slots takes over). A block that can
// only be pushed along its lane, as a C, would otherwise meet it mid-push. A shove begun while the
// block waited goes on once it may set off.
bool on_waiting_route(const BehaviourContext& ctx, const PushGeometry& g, const PushPlan& plan,
                      const CoalitionPlan& coalition, int body, Vec2 q, double radius) {
  if (!(g.wait_for_deps || coalition.shove_robot == body) || !plan.route.valid) return false;
  if (in_a_site(ctx, q, radius)) return false;
  return route_passes_near(plan.route.points, block_spec(ctx, plan.block).half_extent, kShoveClear,
                           Rect{q, {radius, radius}});
}

}  // namespace

double way_out(const BehaviourContext& ctx, const RobotRuntime& robot, const PushGeometry& g,
               const PushPlan& plan, const CoalitionPlan& coalition, int body, Vec2 q, Vec2 way) {
  const double radius = ctx.robots[body].kind->radius;
  const auto in_the_way = [&](Vec2 at) {
    return on_lanes(robot, g, at, radius) || in_unbuilt_slot(ctx, robot, at, radius) ||
           on_unbuilt_entry_lane(ctx, robot, at, radius) ||
           on_waiting_route(ctx, g, plan, coalition, body, at, radius);
  };
  double travel = 0.0;
  while (travel < kShoveMaxTravel && in_the_way(along_line(q, way, travel)))
    travel += 0.05;
  return travel;
}

int crashed_robot_on_lanes(const BehaviourContext& ctx, const RobotRuntime& robot,
                           const coord::Task& task, const PushGeometry& g) {
  const CoalitionPlan& coalition = ctx.coalitions[task.id];
  for (std::size_t i = 0; i < ctx.robots.size(); ++i) {
    const RobotRuntime& other = ctx.robots[i];
    if (other.alive) continue;
    const Vec2 q = position(other);
    const double r = other.kind->radius;
    if (on_lanes(robot, g, q, r)) return static_cast<int>(i);
    // In the site, a slot's straight run in is as good as the slot: once its neighbours are built
    // there may be no room left to shove a body off it either.
    const bool in_slot_or_run_in = in_unbuilt_slot(ctx, robot, q, r) ||
                                   (in_a_site(ctx, q) && on_unbuilt_entry_lane(ctx, robot, q, r));
    if (!in_slot_or_run_in &&
        (!on_waiting_route(ctx, g, robot.plan, coalition, static_cast<int>(i), q, r) ||
         by_another_coalitions_block(ctx, robot, task.id, q, r))) {
      continue;
    }
    // Claimed by another coalition still at work on it. Two that claimed it in the same instant
    // leave it to the lower task id.
    const bool mine = coalition.shove_robot == static_cast<int>(i);
    bool claimed = false;
    for (const RobotRuntime& shover : ctx.robots) {
      claimed = claimed || (shover.alive && shover.task != task.id && shover.task != coord::kNone &&
                            ctx.coalitions[shover.task].shove_robot == static_cast<int>(i) &&
                            (!mine || shover.task < task.id));
    }
    if (!claimed) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace cobuild::physics::box2d
