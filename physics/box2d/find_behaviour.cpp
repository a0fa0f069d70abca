// The find: a robot sweeps its object's declared region, then the arena, looking around on the
// spot at each waypoint, until its camera sees a block of the object's kind that no other find
// has claimed.
#include <algorithm>
#include <numbers>

#include "box2d/behaviour_internal.hpp"

namespace cobuild::physics::box2d {
namespace {

using coord::BodyTaskState;

constexpr double kCameraPeriod = 0.2;  // s, camera while searching
constexpr double kSpinRate = 1.5;      // rad/s, looking around on the spot

// A block seen at `p` is one the team already knows as another object than `sought`. An object
// whose slot is built no longer claims where it was seen: blocks of a kind are interchangeable,
// so its push may have built another block than the one its find reported.
bool known_as_other(const BehaviourContext& ctx, const RobotRuntime& robot, Vec2 p,
                    coord::ObjectId sought) {
  for (const coord::ObjectSighting& known : robot.command.known_objects) {
    if (known.object == sought || dist(known.position, p) >= kKnownMatch) continue;
    if (!slot_built(ctx, robot, ctx.model.objects[known.object])) return true;
  }
  return false;
}

void look_for_object(BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task) {
  if (ctx.time < robot.next_camera) return;
  robot.next_camera = ctx.time + kCameraPeriod;
  robot.sightings =
      look(*ctx.physics.world, *robot.body, *robot.kind, ctx.camera_targets, robot.rng);
  remember_sightings(ctx, robot);
  const BlockKindSpec& spec = block_spec(ctx, task.object);
  for (const Sighting& s : robot.sightings) {
    if (s.tag != BodyTag::block || s.blob.channel != spec.channel) continue;
    const Vec2 estimate = estimate_position(*robot.body, *robot.kind, s.blob,
                                            std::min(spec.half_extent.x, spec.half_extent.y));
    // Blocks already in the site are built, not found; known ones belong to other finds.
    if (in_a_site(ctx, estimate) || known_as_other(ctx, robot, estimate, task.object)) continue;
    robot.estimate = estimate;
    // Soft dependencies hold for finds too: found, it reports `ready` and waits until its agent
    // knows them completed (has_estimate, and so the world's found flag, only then).
    robot.has_estimate = robot.command.soft_deps_completed;
    robot.state = robot.has_estimate ? BodyTaskState::done : BodyTaskState::ready;
    return;
  }
}

}  // namespace

DriveCommand step_find(BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task) {
  if (robot.state == BodyTaskState::done) return keep_clear(ctx, robot);
  if (robot.state == BodyTaskState::ready) {  // found, waiting for its soft dependencies
    if (robot.command.soft_deps_completed) {
      robot.has_estimate = true;
      robot.state = BodyTaskState::done;
    } else {
      look_for_object(ctx, robot, task);  // keeps the estimate fresh while it can see it
    }
    return DriveCommand{};
  }
  look_for_object(ctx, robot, task);
  if (robot.state == BodyTaskState::done || robot.state == BodyTaskState::ready) {
    return DriveCommand{};
  }
  if (robot.spin_left > 0.0) {
    robot.spin_left -= kSpinRate * ctx.dt;
    return DriveCommand{0.0, kSpinRate};
  }
  if (robot.explore_next >= robot.explore.size()) {
    // Region and arena swept without a sighting: sweep the arena again, lanes shifted.
    const Rect arena{{ctx.model.width / 2, ctx.model.height / 2},
                     {ctx.model.width / 2, ctx.model.height / 2}};
    robot.explore = sweep_waypoints(arena, 3.0, 1.0 + robot.rng.uniform(0.0, 1.5), position(robot));
    robot.explore_next = 0;
  }
  DriveCommand out;
  if (navigate(ctx, robot, robot.explore[robot.explore_next], 0.4, -1, out)) {
    if (!robot.spun) {
      robot.spun = true;
      robot.spin_left = 2.0 * std::numbers::pi;
      robot.state = BodyTaskState::searching;
    }
    ++robot.explore_next;
    reset_navigation(robot);
  } else if (robot.nav.jams > 4) {
    // Waypoint unreachable in practice: skip it.
    ++robot.explore_next;
    reset_navigation(robot);
    robot.nav.jams = 0;
  }
  return out;
}

}  // namespace cobuild::physics::box2d
