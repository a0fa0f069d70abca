// The push: the coalition's state machine (PushPhase) at one robot. It takes its pose on the
// block's face, waits there for its partners and the coalition's synchronisation, pushes the
// block along its route, re-grips when it slips off its lane, and backs off once the block is in
// its slot (push_phases.cpp). A crashed robot in the way is shoved first (shove.cpp).
#include <cmath>

#include "box2d/push_phases.hpp"
#include "box2d/touch.hpp"

namespace cobuild::physics::box2d {
namespace {

using coord::BodyTaskState;

constexpr double kWellPlaced = 0.5;  // of the site's tolerance: a placed block needs no more
constexpr double kNudgeClear = 1.2;  // m from a placed block to a crashed robot: no nudge
constexpr double kLaneSlip = 0.3;    // m off its lane before a pusher re-approaches

PusherPose pusher_pose(const RobotRuntime& robot, const PushGeometry& g) {
  PusherPose pose;
  const Vec2 p = position(robot);
  pose.p = p;
  const Vec2 normal{-g.direction.y, g.direction.x};
  const double lateral_error =
      std::abs((p.x - g.contact.x) * normal.x + (p.y - g.contact.y) * normal.y);
  const double lane_along =
      (g.contact.x - g.block.x) * g.face_normal.x + (g.contact.y - g.block.y) * g.face_normal.y;
  const double along = (p.x - g.block.x) * g.face_normal.x + (p.y - g.block.y) * g.face_normal.y;
  const bool off_face =
      rides_the_corner(along, lane_along, g.half_width, robot.in_contact, g.spacer >= 0);
  pose.off_lane = lateral_error > kLaneSlip || off_face;
  pose.behind = (p.x - g.block.x) * g.direction.x + (p.y - g.block.y) * g.direction.y;
  pose.push_heading = std::atan2(g.direction.y, g.direction.x);
  return pose;
}

// A plan with a block and a route: one that has none (other blocks in the way, say) is tried
// again now and then, as things move (by a robot that plans its own).
bool has_route(const BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task,
               PushPlan& plan) {
  const double retry = robot.behaviour->block_route.retry_period;
  if (retry > 0.0 && plan.block >= 0 && !plan.route.valid && ctx.time >= plan.route_retry_at &&
      !plan.follows_leader) {
    replan_route(ctx, robot, task);
    plan.route_retry_at = ctx.time + retry;
  }
  return plan.block >= 0 && plan.route.valid;
}

// Placed is resting within the site's tolerance; the coalition still pushes a block that stopped
// near the tolerance's edge (a pause in the push) on towards the slot's centre, where a nudge
// will not take it out again: but only on further in along the slot's entry lane (a correction
// across it would need room beside the slot that its neighbours may fill, one back out a pusher
// on the far side), and not once pushing has stalled there. Otherwise the push is done.
void finish_if_placed(const BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task,
                      PushPlan& plan) {
  if (!ctx.block_placed_for(task.id, plan.block) || robot.phase == PushPhase::done) return;
  const Vec2 at = block_position(ctx, plan.block);
  const Vec2 slot_at = slot_position(ctx, task);
  const Vec2 off{slot_at.x - at.x, slot_at.y - at.y};
  const Vec2 lane = ctx.entry_axes[static_cast<std::size_t>(task.object)];
  // Further in (the lane points out of the site); a block that went too deep stays.
  const double along = -(off.x * lane.x + off.y * lane.y);
  const double across = std::abs(off.x * lane.y - off.y * lane.x);
  // Nor with a crashed robot beside it: the nudge would push through or into the body.
  bool body_beside = false;
  for (RobotId id : robot.crashes.crashed_robots())
    body_beside = body_beside || dist(robot.crashes.where(id), at) < kNudgeClear;
  if (dist(at, slot_at) <
          kWellPlaced * site_of(ctx.model, ctx.model.objects[task.object]).tolerance ||
      robot.stalls > 0 || along <= across || body_beside) {
    robot.phase = PushPhase::done;
    robot.phase_until = ctx.time + 1.0;
  } else {
    plan.nudging = true;
  }
}

// Blocks moving near the slot: the route may have drifted; replan when far from it. A robot
// that crashed, or a body moved, since the route was planned may lie on it. And a block that
// waited for the earlier slots sets off along a route planned as things lie now: the earlier
// blocks that stood in its way then are in their slots. A member following its leader's route
// leaves that to the leader.
void replan_if_stale(const BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task,
                     const PushGeometry& g) {
  const PushPlan& plan = robot.plan;
  if (plan.follows_leader) return;
  if (dist(route_carrot(plan.route.points, g.block, 0.0), g.block) > 1.0 ||
      crashed_robots_changed(ctx, robot, ctx.coalitions[task.id]) ||
      (!plan.planned_with_deps && !g.wait_for_deps) ||
      plan.planned_around != ctx.coalitions[task.id].route_around.ids().size()) {
    replan_route(ctx, robot, task);
  }
}

// A crashed robot on the lanes first, before anyone takes a pose or pushes. A pusher joins a
// shove its partners began (one robot alone may be too weak for it), and stops to shove a body
// the block has run into: bulldozed along, it slows the block to a crawl and would not fit in
// the site.
bool shove_comes_first(const BehaviourContext& ctx, const RobotRuntime& robot,
                       const coord::Task& task, const PushPlan& plan,
                       const CoalitionPlan& coalition, const PushGeometry& g) {
  const auto bulldozing = [&] {
    const int blocker = crashed_robot_on_lanes(ctx, robot, task, g);
    return blocker >= 0 && blocker != coalition.spacer &&
           bumper_touches(*ctx.robots[blocker].body, ctx.physics.blocks[plan.block]);
  };
  return robot.phase == PushPhase::approach || robot.phase == PushPhase::align ||
         robot.phase == PushPhase::ready ||
         ((robot.phase == PushPhase::push || robot.phase == PushPhase::paused) &&
          (coalition.shove_robot >= 0 || bulldozing()));
}

}  // namespace

DriveCommand step_push(BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task) {
  ensure_plan(ctx, robot, task);
  PushPlan& plan = robot.plan;
  CoalitionPlan& coalition = ctx.coalitions[task.id];
  if (!has_route(ctx, robot, task, plan)) {
    robot.state = BodyTaskState::stuck;
    return DriveCommand{};
  }
  finish_if_placed(ctx, robot, task, plan);
  if (robot.phase == PushPhase::done) {
    robot.state = BodyTaskState::done;
    return ctx.time < robot.phase_until ? back_off(robot) : keep_clear(ctx, robot);
  }
  const PushGeometry g = push_geometry(ctx, robot, task, plan, coalition);
  const PusherPose pose = pusher_pose(robot, g);
  replan_if_stale(ctx, robot, task, g);
  if (shove_comes_first(ctx, robot, task, plan, coalition, g)) {
    DriveCommand out;
    if (step_shove(ctx, robot, task, coalition, g, out)) {
      robot.phase = PushPhase::approach;
      return out;
    }
  }
  if (robot.shoving) {
    robot.shoving = false;
    reset_navigation(robot);
  }
  if (trade_lanes(robot, coalition, g) && robot.phase == PushPhase::approach) {
    reset_navigation(robot);
    return DriveCommand{};
  }
  switch (robot.phase) {
    case PushPhase::approach:
      return step_approach(ctx, robot, g);
    case PushPhase::align:
      return step_align(ctx, robot, g, pose);
    case PushPhase::ready:
    case PushPhase::hold:
      return step_waiting(ctx, robot, task, g, pose);
    case PushPhase::paused:
      return step_paused(ctx, robot, task, g, pose);
    case PushPhase::push:
      return step_pushing(ctx, robot, task, plan, g, pose);
    case PushPhase::settle:
      return step_settle(ctx, robot);
    case PushPhase::back_off:
      return step_back_off(ctx, robot);
    case PushPhase::done:
      break;
  }
  return DriveCommand{};
}

}  // namespace cobuild::physics::box2d
