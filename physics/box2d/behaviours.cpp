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
  status.jammed = robot.phase == PushPhase::approach && robot.nav.jams > 0;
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

double impulse_towards(Vec2 impulse, Vec2 from, Vec2 to) {
  const double d = std::max(1e-6, dist(from, to));
  return (impulse.x * (to.x - from.x) + impulse.y * (to.y - from.y)) / d;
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
    // The leader traded this robot's lane: it sets out for its new one afresh.
    if (lane_of(c.formation, c.coalition_rank, c.coalition_size) !=
        lane_of(robot.formation, c.coalition_rank, c.coalition_size))
      reset_navigation(robot);
    robot.formation = c.formation;
  }
}

void hear_crashes(RobotRuntime& robot, double time) {
  robot.crashes.hear(robot.command, time);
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

// The bumper ring: a robot body it touches lies one radius beyond the point of contact, along the
// line from its own centre (how a pusher keeps track of a body it shoves or pushes through, which
// its camera no longer sees once they touch).
void feel_robots(const BehaviourContext& ctx, RobotRuntime& robot) {
  const b2Vec2 me = robot.body->GetPosition();
  for (b2ContactEdge* edge = robot.body->GetContactList(); edge != nullptr; edge = edge->next) {
    if (!edge->contact->IsTouching()) continue;
    const BodyRef other = body_ref(edge->other);
    if (other.tag != BodyTag::robot) continue;
    b2WorldManifold manifold;
    edge->contact->GetWorldManifold(&manifold);
    const b2Vec2 d = manifold.points[0] - me;
    const double length = d.Length();
    if (length < 1e-6) continue;
    const double reach = robot.kind->radius + robot_radius(ctx, other.index);
    const Vec2 at{me.x + d.x / length * reach, me.y + d.y / length * reach};
    robot.crashes.touch(other.index, at, ctx.time);
  }
}

DriveCommand step_behaviour(BehaviourContext& ctx, RobotRuntime& robot) {
  if (robot.task == coord::kNone) return keep_clear(ctx, robot);
  feel_robots(ctx, robot);
  const coord::Task& task = ctx.mission.tasks[robot.task];
  return task.kind == coord::TaskKind::find ? step_find(ctx, robot, task)
                                            : step_push(ctx, robot, task);
}

namespace {

constexpr double kOverlapSlack = 0.05;  // m a believed body overlaps the robot's before it counts

// Where the camera looks, with nothing nearer on its line of sight, and sees no robot at a body's
// believed place, or where the body would overlap the robot's own and its bumper feels nothing,
// the body is not there any more (others shoved it): it is lost until sensed again.
void look_for_bodies(const BehaviourContext& ctx, RobotRuntime& robot) {
  const BlobFinderSpec& spec = robot.kind->camera;
  const double h = heading(robot);
  const Vec2 me = position(robot);
  const Vec2 eye{me.x + robot.kind->radius * std::cos(h), me.y + robot.kind->radius * std::sin(h)};
  std::vector<RobotId> lost;
  for (RobotId id : robot.crashes.crashed_robots()) {
    const Vec2 p = robot.crashes.where(id);
    const double range = dist(eye, p);
    const double radius = robot_radius(ctx, id);
    const double bearing = wrap(std::atan2(p.y - eye.y, p.x - eye.x) - h);
    const bool felt_lately = robot.crashes.seen_since(id, ctx.time - 2.0 * ctx.dt);
    if (dist(me, p) < robot.kind->radius + radius - kOverlapSlack && !felt_lately) {
      lost.push_back(id);
      continue;
    }
    const bool in_view = range > 2.0 * radius && range < 0.8 * spec.max_range &&
                         std::abs(bearing) < 0.8 * spec.field_of_view / 2.0;
    if (!in_view || robot.crashes.seen_since(id, ctx.time)) continue;
    const RayHit hit = cast_ray(*ctx.physics.world, to_b2(eye), to_b2(p), robot.body);
    const bool there = hit.hit && hit.what.tag == BodyTag::robot && hit.what.index == id;
    const bool hidden = hit.hit && hit.distance < range - radius - 0.05;
    if (!there && !hidden) lost.push_back(id);
  }
  for (RobotId id : lost)
    robot.crashes.lost(id);
}

}  // namespace

void sense_all(BehaviourContext& ctx, RobotRuntime& robot) {
  robot.sonar = read_sonar(*ctx.physics.world, *robot.body, *robot.kind, robot.rng);
  robot.sightings =
      look(*ctx.physics.world, *robot.body, *robot.kind, ctx.camera_targets, robot.rng);
  remember_sightings(ctx, robot);
  // A robot's blob cut off by the image's edge (within the pixel noise of it) has its centre, and
  // so its bearing, wrong.
  const int edge = static_cast<int>(std::ceil(3.0 * robot.kind->camera.noise_px));
  const int last_column = static_cast<int>(robot.kind->camera.image_width) - 1;
  for (const Sighting& s : robot.sightings) {
    if (s.tag != BodyTag::robot || s.blob.left <= edge || s.blob.right >= last_column - edge)
      continue;
    const Vec2 at = estimate_position(*robot.body, *robot.kind, s.blob, robot_radius(ctx, s.index));
    robot.crashes.see(s.index, at, ctx.time, robot.behaviour->perception);
  }
  look_for_bodies(ctx, robot);
}

}  // namespace cobuild::physics::box2d
