// The phases of a push at one robot: to its waiting pose, turned to the push direction, waiting
// there (or holding the block) for its partners and the coalition's synchronisation, pushing,
// paused against the block, letting it settle in its slot, backing off.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "box2d/push_phases.hpp"
#include "box2d/touch.hpp"

namespace cobuild::physics::box2d {
namespace {

using coord::BodyTaskState;

// Behaviour tuning (shared by every robot kind; speeds are fractions of the kind's top speed).
constexpr double kPushSpeed = 0.8;    // of max_wheel_speed
constexpr double kPartnerWait = 6.0;  // s synchronised at the push pose before pushing alone
constexpr int kFreshNews = 1;         // steps: news this young of a partner is taken as it is now
constexpr int kStallsBeforeStuck = 3;
constexpr double kCloseUpGap = 0.05;  // m between bumper and block while a partner passes behind
constexpr double kPartnerPass = 1.2;  // m, a partner this close on its way in passes behind
constexpr double kArrived = 0.08;     // m from the slot: stop pushing
constexpr double kSettleTime = 2.0;   // s to come to rest in the slot before pushing again
constexpr double kNudgeSpeed = 0.8 * kRestingSpeed;  // m/s, a placed block pushed on stays placed
constexpr double kContactLead = 1.5;   // m, aim this far ahead while pressing: gentle lane keeping
constexpr double kGiveWayRange = 0.9;  // m, a robot of another task this close to a waiting pusher
constexpr double kGiveWay = 0.6;       // m the waiting pusher steps back to let it out
// rad off its push heading: pressing further askew, a pusher drives the block sideways harder
// than the slant within the push cone steers it back
constexpr double kAskew = 0.25;
// s pressing askew before the coalition re-grips (a swing at contact settles sooner)
constexpr double kAskewTime = kStallTime;

// The whole coalition stands in place at the block: this robot by its own phase, its partners
// by what their last messages said.
bool coalition_in_place(const RobotRuntime& robot, const coord::Task& task) {
  const int here = (in_place(robot.phase) ? 1 : 0) + robot.command.partners_in_place;
  return here >= std::max(task.required_robots, robot.command.coalition_size);
}

// A partner's latest news, fresh, says it is not at the block yet: pushing alone would only
// shove the block askew (or creep it on unsynchronised) before it gets there.
bool partner_on_its_way(const coord::Command& command) {
  return std::any_of(command.partners.begin(), command.partners.end(),
                     [](const coord::PartnerNews& news) {
                       return news.age <= kFreshNews && !news.status.in_place;
                     });
}

// Every robot the coalition needs presses on the block (presses_for_stall_clock): this one by
// its own state, its partners by their messages.
bool coalition_pressing(const BehaviourContext& ctx, const RobotRuntime& robot,
                        const coord::Task& task) {
  const bool self =
      presses_for_stall_clock(robot.phase, robot.in_contact, robot.pushing_since, ctx.time);
  const int pressing = (self ? 1 : 0) + robot.command.partners_pressing;
  return pressing >= std::max(task.required_robots, robot.command.coalition_size);
}

// Into the push phase (from the waiting pose or paused at the block): the progress and askew
// clocks count pushing time only. Contact counts afresh: a pusher paused at the block may have
// dropped back from it (or the block coasted on), and closes that gap gently, not at full speed.
void begin_pushing(RobotRuntime& robot, double time, Vec2 block) {
  robot.phase = PushPhase::push;
  robot.in_contact = false;
  robot.facing_at = time;
  robot.pushing_since = time;
  robot.progress_time = time;
  robot.progress_block = block;
}

void start_back_off(RobotRuntime& robot, double time, double duration) {
  robot.phase = PushPhase::back_off;
  robot.phase_until = time + duration;
}

// A pusher stuck for good reports stuck in any phase but waiting.
void set_push_state(RobotRuntime& robot, BodyTaskState state) {
  const bool stalled_out = robot.stalls >= kStallsBeforeStuck;
  robot.state = stalled_out && state != BodyTaskState::ready ? BodyTaskState::stuck : state;
}

// Waiting at the block (its waiting pose, or paused against it) until the partners are there
// too, or long enough to push alone: but not while fresh news says a partner is on its way.
bool partners_in_place(const BehaviourContext& ctx, const RobotRuntime& robot,
                       const coord::Task& task) {
  return coalition_in_place(robot, task) ||
         (ctx.time - robot.ready_since > kPartnerWait && !partner_on_its_way(robot.command));
}

}  // namespace

DriveCommand back_off(const RobotRuntime& robot) {
  return DriveCommand{-0.5 * robot.kind->max_wheel_speed, 0.0};
}

void call_regrip(RobotRuntime& robot, double time) {
  robot.regrip_at = time;
  if (robot.command.role == coord::ExecutionRole::leader) {
    ++robot.formation.regrip;
    ++robot.formation.revision;
  } else {
    robot.regrip_wanted = true;
  }
}

namespace {

// Robots standing at the block, to plan the way to the waiting pose around: the partners whose
// news says they stand at their poses, where it put them, and the other robots the camera sees by
// the block (a partner whose news the radio lost, another coalition's robot). A partner whose
// news says it is on its way is not planned around: it moves.
void robots_at_the_block(const BehaviourContext& ctx, const RobotRuntime& robot, int block,
                         std::vector<Vec2>& standing) {
  standing.clear();
  for (const coord::PartnerNews& news : robot.command.partners) {
    const auto phase = static_cast<PushPhase>(news.status.phase);
    if (phase != PushPhase::approach && phase != PushPhase::back_off && phase != PushPhase::done)
      standing.push_back({news.pose.x, news.pose.y});
  }
  const double by_the_block = kReadyGap + 2.0 * robot.kind->radius;  // m from its faces
  for (const Vec2 seen : robot.robots_seen) {
    if (!is_a_partner_or_a_body(ctx, robot, seen) &&
        distance_to_block(ctx, block, seen) < by_the_block)
      standing.push_back(seen);
  }
}

}  // namespace

// To its waiting pose. Robots already at the block stand on the far side's waiting line: the way
// to this robot's own pose goes around them, not through the gap between one and the block.
DriveCommand step_approach(BehaviourContext& ctx, RobotRuntime& robot, const PushGeometry& g) {
  set_push_state(robot, BodyTaskState::travelling);
  robots_at_the_block(ctx, robot, robot.plan.block, robot.at_the_block);
  DriveCommand out;
  if (navigate(ctx, robot, g.ready, 0.25, robot.plan.block, out, robot.at_the_block)) {
    robot.phase = PushPhase::align;
    reset_navigation(robot);
  }
  return out;
}

// At its waiting pose: turns to the push direction.
DriveCommand step_align(const BehaviourContext& ctx, RobotRuntime& robot, const PushGeometry& g,
                        const PusherPose& pose) {
  set_push_state(robot, BodyTaskState::travelling);
  if (dist(pose.p, g.ready) > 0.6) {
    robot.phase = PushPhase::approach;
    return DriveCommand{};
  }
  const double error = wrap(pose.push_heading - heading(robot));
  if (std::abs(error) < 0.15) {
    robot.phase = PushPhase::ready;
    robot.ready_since = ctx.time;
    return DriveCommand{};
  }
  return face(robot, pose.push_heading);
}

// Where a waiting pusher keeps station. A robot of another task close by (caught between the
// block and the waiting line, or on its way past): step away from it so it can get out or through
// instead of being boxed in, but no nearer the block than the contact pose. A partner still on
// its way to its lane close by: wait up against the block, so that the waiting line behind (which
// may lie along a wall) is free for it to pass.
Vec2 waiting_station(const BehaviourContext& ctx, const RobotRuntime& robot, const PushGeometry& g,
                     Vec2 p) {
  Vec2 station = g.ready;
  for (const coord::PartnerNews& news : robot.command.partners) {
    if (static_cast<PushPhase>(news.status.phase) == PushPhase::approach &&
        dist({news.pose.x, news.pose.y}, p) < kPartnerPass) {
      station = Vec2{g.contact.x - g.direction.x * kCloseUpGap,
                     g.contact.y - g.direction.y * kCloseUpGap};
    }
  }
  for (const Vec2 o : robot.robots_seen) {
    if (dist(o, p) < kGiveWayRange && !is_a_partner_or_a_body(ctx, robot, o)) {
      const double d = std::max(1e-6, dist(g.ready, o));
      Vec2 away{(g.ready.x - o.x) / d * kGiveWay, (g.ready.y - o.y) / d * kGiveWay};
      const double towards_block = away.x * g.direction.x + away.y * g.direction.y;
      if (towards_block > kReadyGap) {
        away.x -= (towards_block - kReadyGap) * g.direction.x;
        away.y -= (towards_block - kReadyGap) * g.direction.y;
      }
      station = Vec2{g.ready.x + away.x, g.ready.y + away.y};
      break;
    }
  }
  return station;
}

// Ready at its waiting pose, or holding the block for the earlier slots: waits for the
// synchronisation and its partners, then pushes.
DriveCommand step_waiting(const BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task,
                          const PushGeometry& g, const PusherPose& pose) {
  const bool waiting_for_sync = !robot.command.push_enabled;
  set_push_state(robot, waiting_for_sync ? BodyTaskState::ready : BodyTaskState::pushing);
  const Vec2 p = pose.p;
  const Vec2 station = waiting_station(ctx, robot, g, p);
  if (dist(p, station) > 0.8 || pose.behind > 0.0) {
    robot.phase = PushPhase::approach;
    return DriveCommand{};
  }
  if (!robot.command.push_enabled || robot.phase == PushPhase::hold) robot.ready_since = ctx.time;
  if (robot.command.push_enabled && !g.wait_for_deps && partners_in_place(ctx, robot, task)) {
    robot.push_started = ctx.time + ctx.dt * 0.5;
    begin_pushing(robot, ctx.time, g.block);
    return DriveCommand{};
  }
  // Keep station at the waiting pose, facing the push direction.
  if (dist(p, station) > 0.12) {
    DriveCommand out = steer_to(robot, station, 0.25);
    const double to_pose = std::atan2(station.y - p.y, station.x - p.x) - heading(robot);
    if (std::cos(to_pose) < 0.0) out = DriveCommand{-0.15, 0.0};
    return out;
  }
  return face(robot, pose.push_heading);
}

// Stopped against the block: it pushes again as soon as the synchronisation is back and its
// partners are at the block (as from the waiting pose), without first backing off to the waiting
// pose and closing the gap again.
DriveCommand step_paused(const BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task,
                         const PushGeometry& g, const PusherPose& pose) {
  set_push_state(robot, BodyTaskState::ready);
  if (pose.off_lane || pose.behind > -0.05 || robot.regrip_at >= robot.push_started) {
    start_back_off(robot, ctx.time, 0.5);
    return DriveCommand{};
  }
  if (g.wait_for_deps) {
    robot.phase = PushPhase::hold;
    return DriveCommand{};
  }
  if (!robot.command.push_enabled) robot.ready_since = ctx.time;
  if (!robot.command.push_enabled || !partners_in_place(ctx, robot, task)) return DriveCommand{};
  begin_pushing(robot, ctx.time, g.block);
  return DriveCommand{};
}

// Whether the push stops here: the synchronisation lost (it waits at the block), the block to
// wait for the earlier slots (it holds it), or the coalition re-gripping (it backs off).
bool push_interrupted(const BehaviourContext& ctx, RobotRuntime& robot, const PushGeometry& g,
                      const PusherPose& pose) {
  // Lost synchronisation, or pushing alone (after waiting long without news) when fresh news
  // says a partner is on its way: stop where it is; still at the block, it waits there.
  if (!robot.command.push_enabled || partner_on_its_way(robot.command)) {
    robot.phase = robot.in_contact ? PushPhase::paused : PushPhase::ready;
    robot.ready_since = ctx.time;
    // The wheel loops let go of the push at once: an integral wound up against the block
    // would go on pushing it unsynchronised.
    robot.drive = DriveState{};
    return true;
  }
  if (g.wait_for_deps) {
    robot.phase = PushPhase::hold;
    return true;
  }
  // A pusher that met the block askew and presses on at the angle (its wheels at their force
  // bound have nothing left to turn it with) drives the block off its lane.
  const bool askew =
      robot.in_contact && std::abs(wrap(pose.push_heading - heading(robot))) > kAskew;
  if (!askew || g.pushes_spacer) robot.facing_at = ctx.time;
  // Off its lane (the route turned, the block slewed), on the block's corner or pressing
  // askew: the coalition re-grips together. A partner stepping back is plain to see, so the
  // others stop and re-take their poses too.
  if (pose.off_lane || pose.behind > -0.05 || ctx.time - robot.facing_at > kAskewTime)
    call_regrip(robot, ctx.time);
  if (robot.regrip_at >= robot.push_started) {
    start_back_off(robot, ctx.time, 0.5);
    return true;
  }
  return false;
}

// The stall clock runs only while the whole coalition presses on the block: a pusher that is
// alone at it for a moment (its partner still closing in or re-gripping) waits for it instead of
// backing off, which would leave the partner alone in turn. Whether the push stalled: pressing
// without moving the block (too few pushers in contact) or not pressing at all (slid off its
// lane); both re-approach.
bool push_stalled(const BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task,
                  const PushPlan& plan, const PushGeometry& g) {
  if (!coalition_pressing(ctx, robot, task)) {
    robot.progress_time = ctx.time;
    robot.progress_block = g.block;
  }
  if (ctx.time - robot.progress_time <= kStallTime) return false;
  // A nudge (see drive_into_block) moves the block at under the resting speed: it makes less way.
  const double way = plan.nudging ? 0.5 * kNudgeSpeed * kStallTime : 0.1;  // m
  if (dist(g.block, robot.progress_block) < way) {
    // Stuck only when the whole coalition was there and still could not move it; a missing
    // partner is the coordination's business, not a physical dead end.
    if (coalition_in_place(robot, task)) ++robot.stalls;
    start_back_off(robot, ctx.time, 0.8);
    return true;
  }
  robot.stalls = 0;
  robot.progress_time = ctx.time;
  robot.progress_block = g.block;
  return false;
}

// Drives into the block along its lane, easing off towards the slot so that the block stops in
// it instead of sliding past (settling once it is there).
DriveCommand drive_into_block(BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task,
                              const PushPlan& plan, const PushGeometry& g, const PusherPose& pose) {
  // Pushing through a crashed robot, that body is what the bumper meets; in a row behind, the
  // partners ahead are.
  const b2Body* pushed =
      g.pushes_spacer ? ctx.robots[g.spacer].body : ctx.physics.blocks[plan.block];
  const bool touching = bumper_touches(*robot.body, g.row_depth > 0.0 ? nullptr : pushed);
  // Aim a little ahead of the contact point so lateral drift from the lane is corrected.
  const double lead = robot.in_contact ? kContactLead : 0.6;  // m
  const Vec2 aim{g.contact.x + g.direction.x * lead, g.contact.y + g.direction.y * lead};
  // Close the last gap gently: ramming a block nudges it even when it is too heavy to push.
  const double sweep = sweep_to_block(*pushed, pose.p, g.direction, robot.kind->radius);
  if (sweep >= kNoTouch) call_regrip(robot, ctx.time);  // it would slide past the block
  const double gap = sweep - g.row_depth;
  if (touching) robot.in_contact = true;
  const double full = kPushSpeed * robot.kind->max_wheel_speed;
  const double to_slot = dist(g.block, slot_position(ctx, task));
  if (to_slot < kArrived) {
    robot.phase = PushPhase::settle;
    robot.phase_until = ctx.time + kSettleTime;
    return DriveCommand{};
  }
  double speed = std::min(closing_speed(robot.in_contact, gap, full), 0.08 + 0.6 * to_slot);
  const std::size_t corner = static_cast<std::size_t>(plan.segment) + 1;
  if (corner + 1 < plan.route.points.size()) {
    speed = control::ease_at_corner(speed, dist(g.block, plan.route.points[corner]),
                                    robot.behaviour->push_pace);
  }
  // A placed block pushed on is nudged slowly enough to stay at rest: it stays placed.
  if (plan.nudging && robot.in_contact) speed = std::min(speed, kNudgeSpeed);
  return steer_to(robot, aim, speed);
}

DriveCommand step_pushing(BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task,
                          const PushPlan& plan, const PushGeometry& g, const PusherPose& pose) {
  set_push_state(robot, BodyTaskState::pushing);
  if (push_interrupted(ctx, robot, g, pose) || push_stalled(ctx, robot, task, plan, g))
    return DriveCommand{};
  return drive_into_block(ctx, robot, task, plan, g, pose);
}

// The block is at its slot: stand still and let it come to rest (then it is placed).
DriveCommand step_settle(const BehaviourContext& ctx, RobotRuntime& robot) {
  set_push_state(robot, BodyTaskState::pushing);
  if (ctx.time >= robot.phase_until) start_back_off(robot, ctx.time, 0.6);
  return DriveCommand{};
}

DriveCommand step_back_off(const BehaviourContext& ctx, RobotRuntime& robot) {
  set_push_state(robot, BodyTaskState::travelling);
  if (ctx.time >= robot.phase_until) {
    robot.phase = PushPhase::approach;
    reset_navigation(robot);
  }
  return back_off(robot);
}

}  // namespace cobuild::physics::box2d
