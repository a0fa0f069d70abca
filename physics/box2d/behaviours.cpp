// The behaviours' entry points: a new task, a new formation heard, one step of the current task
// (find, push, or keeping clear when idle), full-rate sensing; and what a pusher's agent reports
// of it. The behaviours themselves: find_behaviour.cpp, push_behaviour.cpp, shove.cpp.
#include <algorithm>
#include <cmath>

#include "box2d/behaviour_internal.hpp"

namespace cobuild::physics::box2d {

using coord::BodyTaskState;

bool rides_the_corner(double along, double lane_along, double half_width, bool at_block,
                      bool pushing_through) {
  return at_block && !pushing_through && std::abs(lane_along) <= half_width &&
         std::abs(along) > half_width + kCornerSlip;
}

coord::BodyStatus body_status(const RobotRuntime& robot, bool pushes, double time) {
  coord::BodyStatus status;
  if (!pushes) return status;
  status.phase = static_cast<std::uint8_t>(robot.phase);
  status.in_place = in_place(robot.phase);
  status.pressing =
      presses_for_stall_clock(robot.phase, robot.in_contact, robot.pushing_since, time);
  status.shoving = robot.shoving;
  return status;
}

bool in_place(PushPhase phase) {
  return phase == PushPhase::ready || phase == PushPhase::push || phase == PushPhase::paused ||
         phase == PushPhase::hold;
}

double closing_speed(bool in_contact, double gap, double full) {
  if (in_contact && gap <= kRejoinGap) return full;
  return std::min(full, 0.06 + 0.8 * gap);
}

bool presses_for_stall_clock(PushPhase phase, bool in_contact, double pushing_since, double time) {
  return phase == PushPhase::push && (in_contact || time - pushing_since > kStallTime);
}

Vec2 believed_object_position(const BehaviourContext& ctx, const RobotRuntime& robot,
                              coord::ObjectId object) {
  for (const coord::ObjectSighting& known : robot.command.known_objects) {
    if (known.object == object) return known.position;
  }
  return ctx.model.objects[object].region.center;
}

void absorb_formation(RobotRuntime& robot, double time) {
  const coord::Command& c = robot.command;
  if (c.role == coord::ExecutionRole::leader) {
    // Handed the coalition: go on from the formation it followed.
    if (c.formation.revision > robot.formation.revision) robot.formation = c.formation;
    if (c.regrip_requested) call_regrip(robot, time);
  } else if (c.role == coord::ExecutionRole::member && c.formation.revision != 0) {
    // Joined: the re-grips before it came are not its own.
    if (robot.formation.revision == 0) robot.regrip_seen = c.formation.regrip;
    if (c.formation.regrip > robot.regrip_seen) robot.regrip_at = time;
    robot.regrip_seen = std::max(robot.regrip_seen, c.formation.regrip);
    robot.formation = c.formation;
  }
}

void start_task(BehaviourContext& ctx, RobotRuntime& robot) {
  robot.task = robot.command.task;
  robot.plan = PushPlan{};
  robot.formation = coord::Formation{};
  robot.face = -1;
  robot.regrip_at = -1.0;
  robot.regrip_seen = 0;
  robot.regrip_wanted = false;
  robot.task_start = ctx.time;
  robot.state = robot.task == coord::kNone ? BodyTaskState::idle : BodyTaskState::travelling;
  robot.has_estimate = false;
  robot.explore.clear();
  robot.explore_next = 0;
  robot.spin_left = 0.0;
  robot.spun = false;
  robot.phase = PushPhase::approach;
  robot.stalls = 0;
  robot.shoving = false;
  robot.nav = Navigation{};
  if (robot.task == coord::kNone) return;
  const coord::Task& task = ctx.mission.tasks[robot.task];
  if (task.kind == coord::TaskKind::find) {
    // The declared search region first (centre, then a sweep), then the arena.
    const Rect& region = ctx.model.objects[task.object].region;
    robot.explore.push_back(region.center);
    const double spacing = std::max(1.5, robot.kind->camera.max_range * 0.8);
    for (const Vec2& w : sweep_waypoints(region, spacing, 0.5, position(robot))) {
      robot.explore.push_back(w);
    }
  }
}

DriveCommand step_behaviour(BehaviourContext& ctx, RobotRuntime& robot) {
  if (robot.task == coord::kNone) return keep_clear(ctx, robot);
  const coord::Task& task = ctx.mission.tasks[robot.task];
  return task.kind == coord::TaskKind::find ? step_find(ctx, robot, task)
                                            : step_push(ctx, robot, task);
}

void sense_all(BehaviourContext& ctx, RobotRuntime& robot) {
  robot.sonar = read_sonar(*ctx.physics.world, *robot.body, *robot.kind, robot.rng);
  robot.sightings =
      look(*ctx.physics.world, *robot.body, *robot.kind, ctx.camera_targets, robot.rng);
  remember_blocks(ctx, robot);
}

}  // namespace cobuild::physics::box2d
