#include "box2d/behaviours.hpp"
#include "box2d/touch.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace cobuild::physics::box2d {
namespace {

using coord::BodyTaskState;

// Behaviour tuning (shared by every robot kind; speeds are fractions of the kind's top speed).
constexpr double kPushSpeed = 0.8;     // of max_wheel_speed
constexpr double kCameraPeriod = 0.2;  // s, camera while searching
constexpr double kPartnerWait = 6.0;   // s synchronised at the push pose before pushing alone
constexpr int kFreshNews = 1;          // steps: news this young of a partner is taken as it is now
constexpr int kStallsBeforeStuck = 3;
constexpr double kReadyGap = 0.3;      // m between bumper and block while waiting for sync
constexpr double kCloseUpGap = 0.05;   // m, the same while a partner passes behind
constexpr double kPartnerPass = 1.2;   // m, a partner this close on its way in passes behind
constexpr double kKnownMatch = 1.2;    // m, a seen block this close to a known object is that one
constexpr double kBlockMemory = 30.0;  // s a block seen stays on the robot's map
constexpr double kArrived = 0.08;      // m from the slot: stop pushing
constexpr double kSettleTime = 2.0;    // s to come to rest in the slot before pushing again
constexpr double kWellPlaced = 0.5;    // of the site's tolerance: a placed block needs no more
constexpr double kNudgeSpeed = 0.8 * kRestingSpeed;  // m/s, a placed block pushed on stays placed
constexpr double kNudgeClear = 1.2;       // m from a placed block to a crashed robot: no nudge
constexpr double kFaceHysteresis = 0.35;  // cosine margin before the pushers change face
constexpr double kContactLead = 1.5;   // m, aim this far ahead while pressing: gentle lane keeping
constexpr double kPushCone = 0.2;      // rad off the face normal a pusher may push (friction 0.3)
constexpr double kTurnShift = 0.6;     // m of formation shift per radian the block must turn
constexpr double kCarrot = 0.8;        // m, how far ahead on its route a block is steered to
constexpr double kLaneSlip = 0.3;      // m off its lane before a pusher re-approaches
constexpr double kLaneTrade = 0.3;     // m both ways must shrink by for partners to trade lanes
constexpr double kSpinRate = 1.5;      // rad/s, looking around on the spot
constexpr double kGiveWayRange = 0.9;  // m, a robot of another task this close to a waiting pusher
constexpr double kGiveWay = 0.6;       // m the waiting pusher steps back to let it out
constexpr double kLaneWeight = 3.0;    // m of distance one metre off a slot's lane is worth
constexpr double kShoveClear = 0.08;   // m between a crashed robot and a lane once it is clear
constexpr double kShoveAhead =
    1.5;                           // m before the block's front face a crashed robot is in the way
constexpr double kShoveGap = 0.1;  // m between robots lining up in the shoving column
constexpr double kShoveMargin = 1.2;     // drive force over the dead robot's resistance to shove it
constexpr double kShoveMaxTravel = 3.0;  // m, a way out longer than this is no way out
constexpr double kShoveLookAhead = 0.3;  // m ahead of a shoved body kept clear of built blocks
constexpr double kNoShove = 1e9;
constexpr double kBodyMoved = 0.3;     // m a crashed robot moves before the routes are planned anew
constexpr double kSpacerMargin = 1.1;  // drive force over the load to push a block through a body
constexpr double kShoveRetry = 40.0;   // s before a given-up shove is tried again
constexpr double kPlaceSlack = 0.05;   // m a column's place may overlap a built block
constexpr double kRankWay = 1.0;       // m of way to the shoving column's head one rank is worth
// rad off its push heading: pressing further askew, a pusher drives the block sideways harder
// than the slant within kPushCone steers it back
constexpr double kAskew = 0.25;
// s pressing askew before the coalition re-grips (a swing at contact settles sooner)
constexpr double kAskewTime = kStallTime;

double dist(Vec2 a, Vec2 b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}
double wrap(double a) {
  return control::wrap_angle(a);
}
Vec2 position(const RobotRuntime& r) {
  return from_b2(r.body->GetPosition());
}
double heading(const RobotRuntime& r) {
  return r.body->GetAngle();
}
Vec2 block_position(const BehaviourContext& ctx, int block) {
  return from_b2(ctx.physics.blocks[block]->GetPosition());
}
const BlockKindSpec& block_spec(const BehaviourContext& ctx, int object) {
  return kind_of(ctx.model, ctx.model.objects[object]);
}
// Whether `p` lies in any site grown by `grow`.
bool in_a_site(const BehaviourContext& ctx, Vec2 p, double grow = 0.0) {
  return in_any_site(ctx.model, p, grow);
}
Vec2 slot_position(const BehaviourContext& ctx, const coord::Task& task) {
  return slot_of(ctx.model, ctx.model.objects[task.object]).position;
}

// Where member `j` of a shoving column stands (0: the head, up against the body at `body`), the
// column driving along the unit `way`: robots of `pusher_radius`, a body of `body_radius`.
Vec2 shove_column_place(Vec2 body, Vec2 way, double pusher_radius, double body_radius,
                        std::size_t j) {
  const double back = pusher_radius + body_radius + kShoveGap +
                      static_cast<double>(j) * (2.0 * pusher_radius + kShoveGap);
  return Vec2{body.x - way.x * back, body.y - way.y * back};
}

DriveCommand keep_clear(BehaviourContext& ctx, RobotRuntime& robot);
bool clear_of_blocks(const BehaviourContext& ctx, Vec2 at, double radius, bool built_only = false);
bool in_slot_of(const BehaviourContext& ctx, const ObjectSpec& object, Vec2 q, double radius);

Pose2 pose_of(const RobotRuntime& r) {
  return Pose2{r.body->GetPosition().x, r.body->GetPosition().y, r.body->GetAngle()};
}

// Turn towards `target` and drive at up to `speed`, slowing for large heading errors.
DriveCommand steer_to(const RobotRuntime& robot, Vec2 target, double speed) {
  return control::steer_to(pose_of(robot), *robot.kind, target, speed, robot.behaviour->drive);
}

DriveCommand face(const RobotRuntime& robot, double direction) {
  return control::face(pose_of(robot), *robot.kind, direction, robot.behaviour->drive);
}

// The robot's map for a new plan: known map, the target block, blocks the camera saw lately, the
// blocks in the site, crashed robots, and the robots in `standing` (a bit per id).
GridMap navigation_map(const BehaviourContext& ctx, const RobotRuntime& robot, int target_block,
                       bool with_robots, std::uint64_t standing) {
  GridMap map = ctx.robot_maps[robot.kind_index];
  const double margin = robot.kind->radius + 0.08;
  for (const RobotRuntime::SeenBlock& seen : robot.seen_blocks) {
    if (seen.index == target_block || ctx.time - seen.seen > kBlockMemory) continue;
    map.block_rect(Rect{seen.at, block_spec(ctx, seen.index).half_extent}, margin);
  }
  // Objects the team has found, where they were found (a block not yet moved is still there),
  // except the one this robot is going to push and those already built into the site.
  const Vec2 target = target_block >= 0 ? block_position(ctx, target_block) : Vec2{-1e9, -1e9};
  for (const coord::ObjectSighting& known : robot.command.known_objects) {
    const BlockKindSpec& spec = block_spec(ctx, known.object);
    if (in_a_site(ctx, known.position) || dist(known.position, target) < kKnownMatch) continue;
    map.block_rect(Rect{known.position, spec.half_extent}, margin);
  }
  // The target, and the blocks in the site (built or going in: driving into one would knock it
  // out of its slot).
  for (std::size_t b = 0; b < ctx.physics.blocks.size(); ++b) {
    const int block = static_cast<int>(b);
    if (block != target_block && !in_a_site(ctx, block_position(ctx, block))) continue;
    const b2AABB box = ctx.physics.blocks[b]->GetFixtureList()->GetAABB(0);
    const b2Vec2 c = box.GetCenter();
    const b2Vec2 e = box.GetExtents();
    map.block_rect(Rect{{c.x, c.y}, {e.x, e.y}}, margin);
  }
  // Crashed robots stand still where they died: the sonar has them, they are obstacles.
  for (const RobotRuntime& other : ctx.robots) {
    if (!other.alive) map.block_disc(position(other), other.kind->radius + margin);
  }
  // Robots standing at their poses (partners waiting at the block): planned around, passing
  // close, since they will not give way.
  for (const RobotRuntime& other : ctx.robots) {
    if (other.id != robot.id && (standing >> other.id & 1u) != 0) {
      map.block_disc(position(other), other.kind->radius + robot.kind->radius + 0.02);
    }
  }
  if (with_robots) {
    // After a jam: robots the sonar has been running into count as obstacles for this plan.
    const Vec2 me = position(robot);
    for (const RobotRuntime& other : ctx.robots) {
      if (other.id == robot.id) continue;
      const Vec2 p = position(other);
      if (dist(p, me) < 3.0) map.block_disc(p, other.kind->radius + margin);
    }
  }
  return map;
}

// Keeps the latest sighting of every block the camera sees (the blob's range is to the near face:
// the centre lies half the block's smaller size further on).
void remember_blocks(const BehaviourContext& ctx, RobotRuntime& robot) {
  for (const Sighting& s : robot.sightings) {
    if (s.tag != BodyTag::block) continue;
    const BlockKindSpec& spec = block_spec(ctx, s.index);
    const Vec2 at = estimate_position(*robot.body, *robot.kind, s.blob,
                                      std::min(spec.half_extent.x, spec.half_extent.y));
    auto it = std::find_if(robot.seen_blocks.begin(), robot.seen_blocks.end(),
                           [&](const RobotRuntime::SeenBlock& b) { return b.index == s.index; });
    if (it == robot.seen_blocks.end()) {
      robot.seen_blocks.push_back(RobotRuntime::SeenBlock{s.index, at, ctx.time});
    } else {
      *it = RobotRuntime::SeenBlock{s.index, at, ctx.time};
    }
  }
}

// The world side of a robot's controllers: its own sensors fired against the Box2D world, and
// paths on its map (navigation_map: what it knows, and still some world truth, see issue 18).
class BodyPort final : public control::ControlPort {
 public:
  BodyPort(const BehaviourContext& ctx, RobotRuntime& robot, int target_block)
      : ctx_(ctx), robot_(robot), target_block_(target_block) {}
  std::optional<std::vector<Vec2>> plan_path(Vec2 from, Vec2 goal, bool with_robots,
                                             std::uint64_t standing) override {
    return navigation_map(ctx_, robot_, target_block_, with_robots, standing).plan(from, goal);
  }
  std::vector<SonarReading> fire_front_sonar() override {
    std::vector<SonarReading> readings;
    for (double bearing : sonar_bearings(robot_.kind->sonar.transducers)) {
      if (std::abs(bearing) > 1.0) continue;
      readings.push_back(
          read_transducer(*ctx_.physics.world, *robot_.body, *robot_.kind, bearing, robot_.rng));
    }
    return readings;
  }
  std::vector<SonarReading> fire_sonar_ring() override {
    return read_sonar(*ctx_.physics.world, *robot_.body, *robot_.kind, robot_.rng);
  }

 private:
  const BehaviourContext& ctx_;
  RobotRuntime& robot_;
  int target_block_;
};

control::NavigationSelf self_of(RobotRuntime& robot) {
  return control::NavigationSelf{pose_of(robot), *robot.kind, robot.sonar, robot.next_front_sonar,
                                 robot.rng};
}

// Navigates towards `goal` (see control/navigator.hpp), the block `target_block` left off the map.
bool navigate(BehaviourContext& ctx, RobotRuntime& robot, Vec2 goal, double tolerance,
              int target_block, DriveCommand& out, std::uint64_t standing = 0) {
  BodyPort port(ctx, robot, target_block);
  control::NavigationSelf self = self_of(robot);
  return control::navigate(robot.nav, self, port, ctx.model.behaviour, ctx.time, goal, tolerance,
                           standing, out);
}

void reset_navigation(RobotRuntime& robot) {
  control::reset_navigation(robot.nav);
}

// ---- find -------------------------------------------------------------------------------------

// Whether a block rests in the slot of `object` (any block: those of a kind are interchangeable).
bool slot_built(const BehaviourContext& ctx, const ObjectSpec& object) {
  const Vec2 at = slot_of(ctx.model, object).position;
  const double tolerance = site_of(ctx.model, object).tolerance;
  for (std::size_t b = 0; b < ctx.physics.blocks.size(); ++b) {
    if (dist(block_position(ctx, static_cast<int>(b)), at) < tolerance) return true;
  }
  return false;
}

// A block seen at `p` is one the team already knows as another object than `sought`. An object
// whose slot is built no longer claims where it was seen: blocks of a kind are interchangeable,
// so its push may have built another block than the one its find reported.
bool known_as_other(const BehaviourContext& ctx, const RobotRuntime& robot, Vec2 p,
                    coord::ObjectId sought) {
  for (const coord::ObjectSighting& known : robot.command.known_objects) {
    if (known.object == sought || dist(known.position, p) >= kKnownMatch) continue;
    if (!slot_built(ctx, ctx.model.objects[known.object])) return true;
  }
  return false;
}

void look_for_object(BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task) {
  if (ctx.time < robot.next_camera) return;
  robot.next_camera = ctx.time + kCameraPeriod;
  robot.sightings =
      look(*ctx.physics.world, *robot.body, *robot.kind, ctx.camera_targets, robot.rng);
  remember_blocks(ctx, robot);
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

// ---- push -------------------------------------------------------------------------------------

// The block's route from where it is now, around the other blocks the robots can see.
// `deps_known`: the planning robot's agent knows the task's soft dependencies completed.
void replan_route(const BehaviourContext& ctx, const coord::Task& task, PushPlan& plan,
                  bool deps_known) {
  const ObjectSpec& object = ctx.model.objects[task.object];
  std::vector<Rect> others;
  for (std::size_t b = 0; b < ctx.model.objects.size(); ++b) {
    if (static_cast<int>(b) == plan.block) continue;
    others.push_back(Rect{block_position(ctx, static_cast<int>(b)),
                          block_spec(ctx, static_cast<int>(b)).half_extent});
  }
  // Around crashed robots out in the open; one in or near the site's mouth cannot be avoided
  // (the last run is straight in), so that one is shoved.
  std::vector<Rect> bodies;
  std::vector<Rect> unshovable;
  plan.planned_with_deps = deps_known;
  plan.crashed_at.clear();
  for (const RobotRuntime& robot : ctx.robots) {
    if (robot.alive) continue;
    const Vec2 q = position(robot);
    plan.crashed_at.push_back(q);
    const Rect body{q, {robot.kind->radius, robot.kind->radius}};
    if ((plan.route_around >> robot.id) & 1U) {
      unshovable.push_back(body);
    } else if (in_a_site(ctx, q, kEntryRunUp)) {
      continue;
    }
    bodies.push_back(body);
  }
  const BlockKindSpec& spec = block_spec(ctx, plan.block);
  const auto route = [&](const std::vector<Rect>& around) {
    return plan_block_route(
        ctx.block_maps[static_cast<std::size_t>(object.kind)], site_of(ctx.model, object),
        block_position(ctx, plan.block), slot_of(ctx.model, object), others, ctx.robot_maps[0],
        spec.half_extent, ctx.model.robot_kinds[0].radius, around, task.required_robots,
        around.empty() ? std::vector<Rect>{} : unshovable, ctx.model.behaviour.formation);
  };
  plan.route = route(bodies);
  plan.around_bodies = plan.route.valid;
  if (!plan.route.valid && !bodies.empty()) plan.route = route({});
  plan.segment = 0;
}

// A robot crashed since the route was planned, or a body was moved onto the route (shoved there
// by another coalition, say; not one this coalition shoves or pushes through or bulldozes).
bool crashed_robots_changed(const BehaviourContext& ctx, const PushPlan& plan) {
  const Vec2 half = block_spec(ctx, plan.block).half_extent;
  const Vec2 block = block_position(ctx, plan.block);
  std::size_t k = 0;
  for (const RobotRuntime& robot : ctx.robots) {
    if (robot.alive) continue;
    if (k >= plan.crashed_at.size()) return true;
    const Vec2 then = plan.crashed_at[k++];
    const Vec2 now = position(robot);
    const double r = robot.kind->radius;
    const bool at_block = std::abs(now.x - block.x) < r + half.x + kBodyMoved &&
                          std::abs(now.y - block.y) < r + half.y + kBodyMoved;
    if (robot.id == plan.shove_robot || robot.id == plan.spacer || at_block ||
        dist(now, then) < kBodyMoved) {
      continue;
    }
    if (body_moved_onto_route(plan.route.points, half, then, now, r)) return true;
  }
  return k != plan.crashed_at.size();
}

// Picks the physical block the task moves: of the object's kind, not built into the site, not
// moved by another task, nearest to where the object is believed to be.
void ensure_plan(BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task) {
  PushPlan& plan = ctx.plans[task.id];
  const ObjectSpec& object = ctx.model.objects[task.object];
  if (plan.block >= 0 &&
      !(ctx.block_in_site(plan.block) && !ctx.block_placed_for(task.id, plan.block))) {
    return;
  }
  const Vec2 believed = believed_object_position(ctx, robot, task.object);
  const Vec2 slot = slot_of(ctx.model, object).position;
  const Vec2 lane = ctx.entry_axes[static_cast<std::size_t>(task.object)];
  plan = PushPlan{};
  double best = 1e18;
  for (std::size_t b = 0; b < ctx.model.objects.size(); ++b) {
    if (ctx.model.objects[b].kind != object.kind) continue;
    const int block = static_cast<int>(b);
    if (ctx.block_in_site(block) && !ctx.block_placed_for(task.id, block)) continue;
    bool taken = false;
    for (std::size_t t = 0; t < ctx.plans.size(); ++t) {
      if (static_cast<int>(t) != task.id && ctx.plans[t].block == block) taken = true;
    }
    if (taken) continue;
    // Blocks of a kind are interchangeable: prefer the one already in line with this slot's
    // entry lane (a straight push that crosses no other block's lane), then the nearest.
    const Vec2 at = block_position(ctx, block);
    const double across = std::abs((at.x - slot.x) * lane.y - (at.y - slot.y) * lane.x);
    const double d = kLaneWeight * across + dist(at, believed);
    if (d < best) {
      best = d;
      plan.block = block;
    }
  }
  if (plan.block < 0) return;
  replan_route(ctx, task, plan, robot.command.soft_deps_completed);
}

struct PushGeometry {
  Vec2 block;
  Vec2 direction;  // unit, where the block should go now
  Vec2 contact;    // robot centre touching the block's rear face at its lane
  Vec2 ready;      // waiting pose, kReadyGap behind the contact pose
  bool wait_for_deps = false;
  // The formation's lanes: rank i's contact pose is lane_origin + face_normal * lane_offset(i),
  // its waiting pose further out along face_out.
  Vec2 lane_origin;
  Vec2 face_out;            // unit, outward normal of the pushed face
  Vec2 face_normal;         // unit, along the face
  double first_lane = 0.0;  // m, offset of rank 0 along face_normal
  double lane = 0.0;        // m between lanes
  int lanes = 1;
  double reach = 0.0;          // m from the lanes' contact poses to the block's centre
  double half_width = 0.0;     // m, half the pushed face's width
  bool pushes_spacer = false;  // this pusher's bumper meets the crashed robot pushed through
  double row_depth = 0.0;      // m, this pusher's row behind the front one (it pushes that row)
};

int lane_of(const PushPlan& plan, int rank, int size) {
  return static_cast<int>(plan.lanes.size()) == size ? plan.lanes[rank] : rank;
}

// Whether another coalition's shoving column stands, or lines up, in the slot of `task`'s block:
// built in now, the block would take the column's places, and the body it clears (out of a slot
// beside, say) could not be cleared any more. The block waits as for an earlier slot.
bool slot_kept_for_a_shove(const BehaviourContext& ctx, const coord::Task& task) {
  const ObjectSpec& object = ctx.model.objects[task.object];
  const double radius = ctx.model.robot_kinds[0].radius;
  // The other coalitions at work, through their live members (as for a shove's claim).
  for (const RobotRuntime& member : ctx.robots) {
    if (!member.alive || member.task == coord::kNone || member.task == task.id) continue;
    const PushPlan& other = ctx.plans[member.task];
    if (other.shove_robot < 0) continue;
    const RobotRuntime& dead = ctx.robots[other.shove_robot];
    for (std::size_t j = 0; j < other.shove_column; ++j) {
      const Vec2 place =
          shove_column_place(position(dead), other.shove_direction, radius, dead.kind->radius, j);
      if (in_slot_of(ctx, object, place, radius)) return true;
    }
  }
  return false;
}

PushGeometry push_geometry(const BehaviourContext& ctx, RobotRuntime& robot,
                           const coord::Task& task, PushPlan& plan) {
  PushGeometry g;
  const b2Body& block = *ctx.physics.blocks[plan.block];
  g.block = from_b2(block.GetPosition());
  const Vec2 slot = slot_position(ctx, task);
  // The block waits where it is until the robot's agent knows (by message) the soft dependencies
  // completed: parked near the mouth it would stand in the earlier blocks' way.
  const bool deps_filled = robot.command.soft_deps_completed;
  g.wait_for_deps = !deps_filled || slot_kept_for_a_shove(ctx, task);
  Vec2 carrot = segment_carrot(plan.route.points, plan.segment, g.block, kCarrot);
  if (dist(g.block, slot) < 1.0) carrot = slot;
  double dx = carrot.x - g.block.x;
  double dy = carrot.y - g.block.y;
  double length = std::hypot(dx, dy);
  if (length < 1e-6) {
    dx = slot.x - g.block.x;
    dy = slot.y - g.block.y;
    length = std::max(1e-6, std::hypot(dx, dy));
  }
  const Vec2 wanted{dx / length, dy / length};
  // Push on the rear face: the one whose outward normal points most against the wanted motion.
  // A pushed box moves along that face's normal, so the block is steered by turning it: the
  // formation shifts along the face, right of centre to turn the block left and vice versa.
  const BlockKindSpec& spec = block_spec(ctx, plan.block);
  const double angle = block.GetAngle();
  const Vec2 ex{std::cos(angle), std::sin(angle)};
  const Vec2 ey{-std::sin(angle), std::cos(angle)};
  const Vec2 outward_normals[4] = {ex, {-ex.x, -ex.y}, ey, {-ey.x, -ey.y}};
  const double depths[4] = {spec.half_extent.x, spec.half_extent.x, spec.half_extent.y,
                            spec.half_extent.y};
  const double widths[4] = {spec.half_extent.y, spec.half_extent.y, spec.half_extent.x,
                            spec.half_extent.x};
  const auto against = [&](int k) {
    return -(outward_normals[k].x * wanted.x + outward_normals[k].y * wanted.y);
  };
  const int size = std::max(1, robot.command.coalition_size);
  const FormationParams& formation = ctx.model.behaviour.formation;
  const double lane = 2.0 * robot.kind->radius + formation.lane_gap;
  const auto places = [&](int k) {
    return control::formation_places(size, widths[k], robot.kind->radius, formation);
  };
  // A face whose pushers would stand in another block or a wall cannot be pushed on (a block that
  // drifted up against a built one near its slot, or against one waiting outside the site): the
  // best face the pushers fit behind is, as long as it pushes towards the slot at all.
  const GridMap& map = ctx.robot_maps[robot.kind_index];
  int fit[4] = {-1, -1, -1, -1};  // per face: not looked at yet, no, yes
  const auto pushers_fit = [&](int k) {
    if (fit[k] >= 0) return fit[k] == 1;
    fit[k] = 0;
    const Vec2 o = outward_normals[k];
    const Vec2 along{-o.y, o.x};
    for (const control::FormationPlace& place : places(k)) {
      const double behind = depths[k] + robot.kind->radius + 0.02 + place.depth;
      const Vec2 at{g.block.x + o.x * behind + along.x * place.along,
                    g.block.y + o.y * behind + along.y * place.along};
      if (!map.free_at(at) || !clear_of_blocks(ctx, at, robot.kind->radius - kPlaceSlack))
        return false;
    }
    fit[k] = 1;
    return true;
  };
  int face = 0;
  for (int i = 1; i < 4; ++i) {
    if (against(i) > against(face)) face = i;
  }
  if (!pushers_fit(face)) {
    int fitting = -1;
    for (int i = 0; i < 4; ++i) {
      if (against(i) > 0.0 && pushers_fit(i) && (fitting < 0 || against(i) > against(fitting)))
        fitting = i;
    }
    if (fitting >= 0) face = fitting;
  }
  // The leader keeps its face until another is clearly better (no flipping on diagonals); a
  // member pushes on the face of its leader's formation, once it has heard one.
  if (robot.face >= 0 && against(robot.face) > against(face) - kFaceHysteresis &&
      (pushers_fit(robot.face) || !pushers_fit(face)))
    face = robot.face;
  const bool follows = robot.command.role == coord::ExecutionRole::member &&
                       robot.formation.revision != 0 && robot.formation.face >= 0;
  if (follows) face = robot.formation.face;
  robot.face = face;
  if (robot.command.role == coord::ExecutionRole::leader && robot.formation.face != face) {
    robot.formation.face = face;
    ++robot.formation.revision;
  }
  const Vec2 out = outward_normals[face];
  g.direction = Vec2{-out.x, -out.y};
  const Vec2 normal{-g.direction.y, g.direction.x};  // left of the push direction
  const double turn =
      wrap(std::atan2(wanted.y, wanted.x) - std::atan2(g.direction.y, g.direction.x));
  // The lane this robot takes, counted along the face (its rank's, unless partners traded).
  // The formation: side by side, or staggered rows on a face too narrow (control/formation.hpp).
  const int rank = lane_of(plan, std::clamp(robot.command.coalition_rank, 0, size - 1), size);
  const std::vector<control::FormationPlace> formation_places = places(face);
  const int front = control::abreast_on_face(widths[face], robot.kind->radius, formation);
  const int abreast = std::min(size, front);
  const double formation_half = (abreast - 1) / 2.0 * lane + 0.5 * robot.kind->radius;
  const double room = std::max(0.0, widths[face] - formation_half);
  const double shift = std::clamp(-kTurnShift * turn, -room, room);
  const double offset = shift + formation_places[static_cast<std::size_t>(rank)].along;
  const double back = depths[face] + robot.kind->radius + 0.02;
  g.row_depth = formation_places[static_cast<std::size_t>(rank)].depth;
  g.contact = Vec2{g.block.x + out.x * (back + g.row_depth) + normal.x * offset,
                   g.block.y + out.y * (back + g.row_depth) + normal.y * offset};
  g.lane_origin = Vec2{g.block.x + out.x * back, g.block.y + out.y * back};
  g.face_out = out;
  g.face_normal = normal;
  g.first_lane = shift - (abreast - 1) / 2.0 * lane;
  g.lane = lane;
  g.lanes = abreast;
  g.reach = back;
  g.half_width = widths[face];
  if (plan.spacer >= 0) {
    // Pushing through a crashed robot: it lies against the pushed face in one pusher's lane (the
    // formation shifts to put a lane on it), and that pusher's contact is behind the body.
    const RobotRuntime& dead = ctx.robots[plan.spacer];
    const Vec2 q = position(dead);
    const Vec2 d{q.x - g.lane_origin.x, q.y - g.lane_origin.y};
    const double depth = d.x * out.x + d.y * out.y;
    const double along = d.x * normal.x + d.y * normal.y;
    int spacer_rank = 0;
    for (int k = 1; k < size; ++k) {
      const double nominal = (k - (size - 1) / 2.0) * lane;
      if (std::abs(along - nominal) < std::abs(along - (spacer_rank - (size - 1) / 2.0) * lane)) {
        spacer_rank = k;
      }
    }
    // Every lane must still meet the face.
    const double first = along - spacer_rank * lane;
    const double last = first + (size - 1) * lane;
    const bool lanes_on_face = first > -widths[face] && last < widths[face];
    if (depth > -0.15 && depth < 2.0 * dead.kind->radius && lanes_on_face &&
        (size > 1 || std::abs(along - offset) < robot.kind->radius + dead.kind->radius)) {
      g.first_lane = size > 1 ? first : g.first_lane;
      const double mine = size > 1 ? first + rank * lane : offset;
      g.contact = Vec2{g.lane_origin.x + normal.x * mine, g.lane_origin.y + normal.y * mine};
      if (rank == spacer_rank) {
        const double behind_body = robot.kind->radius + dead.kind->radius + 0.02;
        g.contact = Vec2{q.x + out.x * behind_body, q.y + out.y * behind_body};
        g.pushes_spacer = true;
      }
    } else {
      plan.spacer = -1;
    }
  }
  // Within the contact's friction cone the pushers may push at an angle to the face: the block
  // then moves that way too, which corrects a lateral drift without turning the block first.
  const double slant = std::clamp(turn, -kPushCone, kPushCone);
  const double drive = std::atan2(g.direction.y, g.direction.x) + slant;
  g.direction = Vec2{std::cos(drive), std::sin(drive)};
  g.ready = Vec2{g.contact.x - g.direction.x * kReadyGap, g.contact.y - g.direction.y * kReadyGap};
  return g;
}

Vec2 along_line(Vec2 from, Vec2 direction, double length) {
  return Vec2{from.x + direction.x * length, from.y + direction.y * length};
}

// Two partners on their way to each other's waiting poses (the face changed under them, say)
// meet head on along the waiting line and jam there for good: once this robot has jammed, it
// trades lanes with a partner on its way when that makes both ways clearly shorter. Returns
// whether it traded.
bool trade_lanes(const BehaviourContext& ctx, const RobotRuntime& robot, const coord::Task& task,
                 PushPlan& plan, const PushGeometry& g) {
  if (g.lanes < 2 || g.lanes < robot.command.coalition_size || plan.spacer >= 0 ||
      robot.nav.jams == 0)
    return false;
  if (static_cast<int>(plan.lanes.size()) != g.lanes) {
    plan.lanes.resize(static_cast<std::size_t>(g.lanes));
    std::iota(plan.lanes.begin(), plan.lanes.end(), 0);
  }
  const auto ready_of = [&](int lane) {
    return along_line(along_line(g.lane_origin, g.face_normal, g.first_lane + lane * g.lane),
                      g.direction, -kReadyGap);
  };
  const int mine = std::clamp(robot.command.coalition_rank, 0, g.lanes - 1);
  const Vec2 p = position(robot);
  for (const RobotRuntime& other : ctx.robots) {
    if (other.id == robot.id || !other.alive || other.task != task.id ||
        other.phase != PushPhase::approach)
      continue;
    const int theirs = std::clamp(other.command.coalition_rank, 0, g.lanes - 1);
    if (theirs == mine) continue;
    const Vec2 q = position(other);
    const Vec2 my_pose = ready_of(plan.lanes[mine]);
    const Vec2 their_pose = ready_of(plan.lanes[theirs]);
    if (dist(p, their_pose) + dist(q, my_pose) + kLaneTrade <
        dist(p, my_pose) + dist(q, their_pose)) {
      std::swap(plan.lanes[mine], plan.lanes[theirs]);
      return true;
    }
  }
  return false;
}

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

// Whether a disc of `radius` at `q` overlaps where the block of `object` will rest in its slot.
bool in_slot_of(const BehaviourContext& ctx, const ObjectSpec& object, Vec2 q, double radius) {
  const SlotSpec& slot = slot_of(ctx.model, object);
  const Vec2 half = kind_of(ctx.model, object).half_extent;
  Vec2 d{q.x - slot.position.x, q.y - slot.position.y};
  if (slot.angle != 0.0) d = rotate(d, -slot.angle);  // in the frame of the block as placed
  return std::abs(d.x) < half.x + radius + 0.05 && std::abs(d.y) < half.y + radius + 0.05;
}

// Whether a disc at `q` overlaps a slot no block rests in yet.
bool in_unbuilt_slot(const BehaviourContext& ctx, Vec2 q, double radius) {
  for (const ObjectSpec& object : ctx.model.objects) {
    if (!slot_built(ctx, object) && in_slot_of(ctx, object, q, radius)) return true;
  }
  return false;
}

// Whether a disc at `q` lies on the straight run in of a slot no block rests in yet: the strip
// along its entry lane, from the slot out to where the run starts, as wide as the block or its
// coalition side by side, whichever is wider.
bool on_unbuilt_entry_lane(const BehaviourContext& ctx, Vec2 q, double radius) {
  const double pusher = ctx.model.robot_kinds[0].radius;
  for (const coord::Task& task : ctx.mission.tasks) {
    if (task.kind != coord::TaskKind::push) continue;
    const ObjectSpec& object = ctx.model.objects[task.object];
    if (slot_built(ctx, object)) continue;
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

// Distance from `at` to the outline of block `b` as it lies now (0 inside it).
double distance_to_block(const BehaviourContext& ctx, int b, Vec2 at) {
  const Vec2 half = block_spec(ctx, b).half_extent;
  const b2Vec2 local = ctx.physics.blocks[static_cast<std::size_t>(b)]->GetLocalPoint(to_b2(at));
  return std::hypot(std::max(0.0, std::abs(local.x) - half.x),
                    std::max(0.0, std::abs(local.y) - half.y));
}

// A disc of `radius` at `at` overlaps no block as they lie now (of those built into the site only,
// with `built_only`).
bool clear_of_blocks(const BehaviourContext& ctx, Vec2 at, double radius, bool built_only) {
  for (std::size_t b = 0; b < ctx.physics.blocks.size(); ++b) {
    if (built_only && !ctx.block_in_site(static_cast<int>(b))) continue;
    if (distance_to_block(ctx, static_cast<int>(b), at) < radius) return false;
  }
  return true;
}

// Whether a disc of `radius` at `q` lies where another coalition at work on its block (not `task`)
// stands or will: within its lanes' reach of the block. Those bodies are that coalition's to clear.
bool by_another_coalitions_block(const BehaviourContext& ctx, coord::TaskId task, Vec2 q,
                                 double radius) {
  const double pusher = ctx.model.robot_kinds[0].radius;
  for (const RobotRuntime& other : ctx.robots) {
    if (!other.alive || other.task == coord::kNone || other.task == task) continue;
    const PushPlan& plan = ctx.plans[other.task];
    if (plan.block < 0 || ctx.block_in_site(plan.block)) continue;
    if (distance_to_block(ctx, plan.block, q) < radius + 2.0 * pusher + kReadyGap) return true;
  }
  return false;
}

// Whether crashed robot `body` at `q` lies on the route of a block waiting for the earlier slots,
// outside the site (inside it, the clearing of the unbuilt slots takes over). A block that can
// only be pushed along its lane, as a C, would otherwise meet it mid-push. A shove begun while the
// block waited goes on once it may set off.
bool on_waiting_route(const BehaviourContext& ctx, const PushGeometry& g, const PushPlan& plan,
                      int body, Vec2 q, double radius) {
  if (!(g.wait_for_deps || plan.shove_robot == body) || !plan.route.valid) return false;
  if (in_a_site(ctx, q, radius)) return false;
  return route_passes_near(plan.route.points, block_spec(ctx, plan.block).half_extent, kShoveClear,
                           Rect{q, {radius, radius}});
}

// How far the crashed robot `body`, at `q`, has to go along `way` to be out of the way: off the
// lanes, out of every slot still to be built and off their straight runs in (a body shoved from
// one block's lane onto another's is shoved again). kShoveMaxTravel if it is farther.
double way_out(const BehaviourContext& ctx, const RobotRuntime& robot, const PushGeometry& g,
               const PushPlan& plan, int body, Vec2 q, Vec2 way) {
  const double radius = ctx.robots[body].kind->radius;
  const auto in_the_way = [&](Vec2 at) {
    return on_lanes(robot, g, at, radius) || in_unbuilt_slot(ctx, at, radius) ||
           on_unbuilt_entry_lane(ctx, at, radius) ||
           on_waiting_route(ctx, g, plan, body, at, radius);
  };
  double travel = 0.0;
  while (travel < kShoveMaxTravel && in_the_way(along_line(q, way, travel)))
    travel += 0.05;
  return travel;
}

// The first crashed robot on the lanes, or lying where a block will rest in a slot still to be
// built (the earlier the better: once the slots beside it are built there may be no room left to
// shove it out, so any coalition clears it, one at a time), or on the route of this block while
// it waits for the earlier slots (unless it lies by a block another coalition is moving: shoved
// off this route onto their lanes it would be shoved back); or -1.
int crashed_robot_on_lanes(const BehaviourContext& ctx, const RobotRuntime& robot,
                           const coord::Task& task, const PushGeometry& g) {
  for (std::size_t i = 0; i < ctx.robots.size(); ++i) {
    const RobotRuntime& other = ctx.robots[i];
    if (other.alive) continue;
    const Vec2 q = position(other);
    const double r = other.kind->radius;
    if (on_lanes(robot, g, q, r)) return static_cast<int>(i);
    // In the site, a slot's straight run in is as good as the slot: once its neighbours are built
    // there may be no room left to shove a body off it either.
    const bool in_slot_or_run_in =
        in_unbuilt_slot(ctx, q, r) || (in_a_site(ctx, q) && on_unbuilt_entry_lane(ctx, q, r));
    if (!in_slot_or_run_in &&
        (!on_waiting_route(ctx, g, ctx.plans[task.id], static_cast<int>(i), q, r) ||
         by_another_coalitions_block(ctx, task.id, q, r))) {
      continue;
    }
    // Claimed by another coalition still at work on it. Two that claimed it in the same instant
    // leave it to the lower task id.
    const bool mine = ctx.plans[task.id].shove_robot == static_cast<int>(i);
    bool claimed = false;
    for (const RobotRuntime& shover : ctx.robots) {
      claimed = claimed || (shover.alive && shover.task != task.id && shover.task != coord::kNone &&
                            ctx.plans[shover.task].shove_robot == static_cast<int>(i) &&
                            (!mine || shover.task < task.id));
    }
    if (!claimed) return static_cast<int>(i);
  }
  return -1;
}

// Force that slides a crashed robot along the unit vector `s`: its unpowered wheels roll along
// its heading against the gearboxes' back-drive force, its tyres resist sideways up to their grip.
// A body whose wheels would roll it into a block (`can_roll` false) is dragged along `s` itself,
// down the block's face: its wheels roll their share of the way, its tyres skid the rest.
double shove_resistance(const RobotRuntime& dead, Vec2 s, bool can_roll = true) {
  const double h = heading(dead);
  const double along = std::abs(s.x * std::cos(h) + s.y * std::sin(h));
  const double across = std::sqrt(std::max(0.0, 1.0 - along * along));
  if (!can_roll) return 2.0 * dead.kind->backdrive_force * along + dead.kind->lateral_grip * across;
  // It gives way where that is easiest: its wheels roll once the push's share along its heading
  // beats the gearboxes, its tyres skid once the share across beats their grip.
  const double roll = along > 1e-9 ? 2.0 * dead.kind->backdrive_force / along : 1e18;
  const double skid = across > 1e-9 ? dead.kind->lateral_grip / across : 1e18;
  return std::min(roll, skid);
}

// Pushes the disc at `target` (centres `reach` apart when touching) along `s`. A disc pushed
// off-centre slides off to the side, so the pusher swings further than its bearing to the disc,
// which turns the disc back in front of the bumper. Returns false once it has slipped off.
bool push_disc(const RobotRuntime& robot, Vec2 target, double reach, Vec2 s, DriveCommand& out) {
  const Vec2 p = position(robot);
  const double way = std::atan2(s.y, s.x);
  const double bearing = wrap(std::atan2(target.y - p.y, target.x - p.x) - way);
  if (std::abs(bearing) > 0.6 || dist(p, target) > reach + 0.6) return false;
  const double aim = way + std::clamp(2.5 * bearing, -0.9, 0.9);
  out = steer_to(robot, along_line(p, Vec2{std::cos(aim), std::sin(aim)}, 1.0),
                 0.5 * robot.kind->max_wheel_speed);
  return true;
}

}  // namespace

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

bool pinned_against_block(const b2Body& body, Vec2 s) {
  for (const b2ContactEdge* edge = body.GetContactList(); edge != nullptr; edge = edge->next) {
    if (!edge->contact->IsTouching() || body_ref(edge->other).tag != BodyTag::block) continue;
    b2WorldManifold manifold;
    edge->contact->GetWorldManifold(&manifold);
    // Box2D's normal points from fixture A's body to fixture B's.
    const double sign = edge->contact->GetFixtureA()->GetBody() == &body ? 1.0 : -1.0;
    if (sign * (manifold.normal.x * s.x + manifold.normal.y * s.y) > 0.5) return true;
  }
  return false;
}

bool may_join_shove(PushPhase phase) {
  return phase == PushPhase::approach || phase == PushPhase::align || phase == PushPhase::ready ||
         phase == PushPhase::push || phase == PushPhase::paused;
}

namespace {

// The coalition shoves a crashed robot off its lanes: the live members line up in a column
// behind it (the one with the shortest way to its head first) and drive into it together. The
// way out is along the pushed face, or along the dead robot's own heading, where its unpowered
// wheels roll and one robot can shove it;
// of the ways the column is strong enough for and the map leaves free, the shortest. Returns
// false when there is nothing to shove or no way the coalition can shove it.
bool step_shove(BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task, PushPlan& plan,
                const PushGeometry& g, DriveCommand& out) {
  const int blocker = crashed_robot_on_lanes(ctx, robot, task, g);
  const bool given_up =
      blocker >= 0 && blocker == plan.shove_given_up && ctx.time < plan.shove_retry_at;
  if (blocker < 0 || blocker == plan.spacer || given_up) {
    plan.shove_robot = -1;
    robot.shoving = false;
    return false;
  }
  bool engaged = false;
  for (const RobotRuntime& other : ctx.robots)
    engaged = engaged || (other.alive && other.task == task.id && other.shoving);
  if (plan.shove_robot != blocker) {
    tend_without_shove(plan.shove_clock, ctx.time);
  } else if (plan.shove_clock.tended_at != ctx.time &&  // once a step, for the whole column
             shove_gets_nowhere(
                 plan.shove_clock, ctx.time,
                 way_out(ctx, robot, g, plan, blocker, position(ctx.robots[blocker]),
                         plan.shove_direction),
                 engaged, pinned_against_block(*ctx.robots[blocker].body, plan.shove_direction))) {
    // It does not come off (pinned against a block or a wall): push as well as it goes.
    plan.shove_given_up = blocker;
    plan.shove_retry_at = ctx.time + kShoveRetry;
    plan.shove_robot = -1;
    robot.shoving = false;
    return false;
  }
  const RobotRuntime& dead = ctx.robots[blocker];
  std::vector<const RobotRuntime*> column;
  for (const RobotRuntime& other : ctx.robots) {
    if (other.alive && other.task == task.id && may_join_shove(other.phase))
      column.push_back(&other);
  }
  // In the order the shove fixed when it began (nearest to the head of the column first), then
  // rank order for robots that joined later.
  const auto order_of = [&](const RobotRuntime* r) {
    const auto it = std::find(plan.shove_order.begin(), plan.shove_order.end(), r->id);
    return plan.shove_robot == blocker && it != plan.shove_order.end()
               ? static_cast<int>(it - plan.shove_order.begin())
               : static_cast<int>(plan.shove_order.size()) + r->command.coalition_rank;
  };
  std::sort(column.begin(), column.end(), [&](const RobotRuntime* a, const RobotRuntime* b) {
    return order_of(a) != order_of(b) ? order_of(a) < order_of(b) : a->id < b->id;
  });
  double drive_force = 0.0;
  for (const RobotRuntime* member : column)
    drive_force += 2.0 * member->kind->max_wheel_force;
  const Vec2 q = position(dead);
  // The whole coalition behind it, strong enough for the body and the block together, pushes
  // the block with one pusher's bumper on the body: no line-up, and the body rolls along its
  // heading when it died pushing this way.
  const auto behind_the_block = [&] {
    const Vec2 d{q.x - g.lane_origin.x, q.y - g.lane_origin.y};
    const double depth = d.x * g.face_out.x + d.y * g.face_out.y;
    return depth > -0.15 && depth < 2.0 * dead.kind->radius;
  };
  // Every member the coalition needs is here (a missing one may yet come and make it strong
  // enough, so nothing is given up for good without it).
  const bool whole = column.size() >= static_cast<std::size_t>(std::max(
                                          task.required_robots, robot.command.coalition_size));
  const auto can_push_through = [&] {
    const BlockKindSpec& spec = block_spec(ctx, plan.block);
    // Its wheels roll (it faces the block), the block slides, the pushers' own wheels roll.
    const double load =
        shove_resistance(dead, Vec2{-g.face_out.x, -g.face_out.y}) +
        spec.friction * spec.mass * kGravity +
        static_cast<double>(column.size()) * kRollingResistance * robot.kind->mass * kGravity;
    return whole && behind_the_block() && drive_force >= kSpacerMargin * load;
  };
  // The body drifts off the line it is shoved along: once it is about to run into a block built
  // since (or beside) that line, the way is chosen again, not the block knocked out of its slot.
  const bool shove_was_on = plan.shove_robot == blocker;
  const Vec2 shove_was = plan.shove_direction;
  // The column must find room between the blocks as they lie, built or not (in the site with its
  // full width: it has to get in there between them).
  const GridMap& map = ctx.robot_maps[robot.kind_index];
  const bool in_site = in_a_site(ctx, q);
  const auto room = [&](Vec2 at, double radius) {
    return map.free_at(at) && clear_of_blocks(ctx, at, in_site ? radius : 0.9 * radius);
  };
  const auto column_place = [&](Vec2 way, std::size_t j) {
    return shove_column_place(q, way, robot.kind->radius, dead.kind->radius, j);
  };
  if (shove_was_on) {
    for (double t = 0.05; t <= kShoveLookAhead + 1e-9; t += 0.05) {
      if (!clear_of_blocks(ctx, along_line(q, plan.shove_direction, t), 0.9 * dead.kind->radius,
                           true)) {
        plan.shove_robot = -1;
        break;
      }
    }
  }
  if (plan.shove_robot == blocker) {
    // A block built since the way was chosen may stand where the column's tail lines up: the
    // column leaves those places, as long as it stays strong enough. (A place the body's drift
    // takes a few centimetres into a block is no reason to.)
    std::size_t fits = 0;
    while (fits < plan.shove_column &&
           clear_of_blocks(ctx, column_place(plan.shove_direction, fits),
                           robot.kind->radius - kPlaceSlack, true)) {
      ++fits;
    }
    if (fits < plan.shove_needed) {
      plan.shove_robot = -1;
    } else {
      plan.shove_column = fits;
    }
  }
  if (plan.shove_robot != blocker) {
    const double h = heading(dead);
    const Vec2 own{std::cos(h), std::sin(h)};
    std::vector<Vec2> ways = {g.face_normal, Vec2{-g.face_normal.x, -g.face_normal.y}};
    // Along its heading too, unless that drives it into the block or away from the lanes'
    // block side, where the column would have to stand.
    if (std::abs(own.x * g.face_out.x + own.y * g.face_out.y) < 0.7) {
      ways.push_back(own);
      ways.push_back(Vec2{-own.x, -own.y});
    }
    // Each way needs as many members in the column as it takes to beat the body's resistance
    // (the weakest counted first); the column takes as many more as there is room for.
    std::vector<double> forces;
    for (const RobotRuntime* member : column)
      forces.push_back(2.0 * member->kind->max_wheel_force);
    std::sort(forces.begin(), forces.end());
    double best_travel = kNoShove;
    for (const Vec2 way : ways) {
      const double travel = way_out(ctx, robot, g, plan, blocker, q, way);
      if (travel >= kShoveMaxTravel || travel >= best_travel) continue;
      // Rolling it that far along its heading must not run it into a block, or it has to skid.
      const double along_own = way.x * own.x + way.y * own.y;
      const Vec2 roll{along_own < 0.0 ? -own.x : own.x, along_own < 0.0 ? -own.y : own.y};
      const double roll_length =
          std::min(kShoveMaxTravel, travel / std::max(1e-9, std::abs(along_own)));
      bool can_roll = true;
      for (double t = 0.05; t <= roll_length + 1e-9 && can_roll; t += 0.05) {
        can_roll = clear_of_blocks(ctx, along_line(q, roll, t), 0.9 * dead.kind->radius);
      }
      const double resistance = kShoveMargin * shove_resistance(dead, way, can_roll);
      std::size_t needed = 0;
      double force = 0.0;
      while (needed < forces.size() && force < resistance)
        force += forces[needed++];
      if (force < resistance) continue;
      bool free = room(along_line(q, way, travel), dead.kind->radius);
      // Not along a path into a block (a built one would be knocked out of its slot).
      for (double t = 0.05; t <= travel + 1e-9 && free; t += 0.05) {
        free = clear_of_blocks(ctx, along_line(q, way, t), 0.9 * dead.kind->radius);
      }
      std::size_t fits = 0;
      while (free && fits < column.size() && room(column_place(way, fits), robot.kind->radius)) {
        ++fits;
      }
      if (!free || fits < needed) continue;
      best_travel = travel;
      plan.shove_direction = way;
      plan.shove_column = fits;
      plan.shove_needed = needed;
    }
    if (best_travel >= kNoShove) {
      robot.shoving = false;
      const bool routed_around = (plan.route_around >> dead.id) & 1U;
      if (can_push_through()) {
        plan.spacer = blocker;
      } else if (!routed_around && whole) {
        // The whole coalition is too weak for either: the block goes around it.
        plan.route_around |= std::uint64_t{1} << dead.id;
        replan_route(ctx, task, plan, robot.command.soft_deps_completed);
      } else if (routed_around && !plan.around_bodies && whole && behind_the_block()) {
        // No way around it either: push through it as well as the coalition can (the stall
        // check tells when it cannot).
        plan.spacer = blocker;
      }
      return false;
    }
    plan.shove_robot = blocker;
    // The same way chosen again keeps its stall clock: a body it cannot move is still given up.
    if (!shove_was_on || dist(shove_was, plan.shove_direction) > 1e-9) {
      restart_shove_clock(plan.shove_clock, ctx.time, best_travel);
    }
    // The robot nearest (by its way there) to the head of the column leads it, and so on: in plain
    // rank order, a leader on the far side of the block would have to squeeze past its partners.
    const GridMap around = navigation_map(ctx, robot, plan.block, false, 0);
    const std::vector<float> field = around.distance_field(column_place(plan.shove_direction, 0));
    std::vector<std::pair<double, const RobotRuntime*>> by_way;
    for (const RobotRuntime* member : column) {
      const double way = around.field_length(field, position(*member));
      // Rank order unless a partner is clearly nearer: each rank counts as a metre more.
      by_way.emplace_back((way < 0.0 ? 1e9 : way) + kRankWay * member->command.coalition_rank,
                          member);
    }
    std::stable_sort(by_way.begin(), by_way.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    plan.shove_order.clear();
    column.clear();
    for (const auto& [way, member] : by_way) {
      plan.shove_order.push_back(member->id);
      column.push_back(member);
    }
  }
  if (column.size() > plan.shove_column) column.resize(plan.shove_column);
  const std::size_t place =
      static_cast<std::size_t>(std::find(column.begin(), column.end(), &robot) - column.begin());
  // A member the column has no room for (or no need of) goes on at the block: alone it is too
  // weak to move it.
  if (place == column.size()) return false;
  const Vec2 s = plan.shove_direction;
  const Vec2 p = position(robot);
  const Vec2 line_normal{-s.y, s.x};
  const double off_line = (p.x - q.x) * line_normal.x + (p.y - q.y) * line_normal.y;
  const double ahead = (p.x - q.x) * s.x + (p.y - q.y) * s.y;
  if (robot.shoving && (std::abs(off_line) > 0.35 || ahead > 0.0)) robot.shoving = false;
  robot.state = BodyTaskState::travelling;
  if (robot.shoving) {
    // The head pushes the body, each robot behind it the one ahead.
    const RobotRuntime* next = place > 0 ? column[place - 1] : nullptr;
    const bool pushed =
        next != nullptr
            ? push_disc(robot, position(*next), robot.kind->radius + next->kind->radius, s, out)
            : push_disc(robot, q, robot.kind->radius + dead.kind->radius, s, out);
    if (pushed) return true;
    robot.shoving = false;  // slipped off: line up again
    reset_navigation(robot);
  }
  const Vec2 start = column_place(s, place);
  // An idle robot stands in this place (one just released, say): it keeps clear of robots that
  // come close, so go up to it and wait for it to go, rather than drive it into whatever lies
  // beyond (a built block perhaps).
  for (const RobotRuntime& other : ctx.robots) {
    if (!other.alive || other.task != coord::kNone) continue;
    const double touching = robot.kind->radius + other.kind->radius;
    if (dist(position(other), start) < touching &&
        dist(position(other), position(robot)) < touching + ctx.model.behaviour.keep_clear.range) {
      out = DriveCommand{};
      return true;
    }
  }
  if (!navigate(ctx, robot, start, 0.15, plan.block, out)) return true;
  const double shove_heading = std::atan2(s.y, s.x);
  if (std::abs(wrap(shove_heading - heading(robot))) > 0.15) {
    out = face(robot, shove_heading);
    return true;
  }
  // Line up behind the partners already in the column: they go first.
  bool ahead_engaged = true;
  for (std::size_t j = 0; j < place; ++j)
    ahead_engaged = ahead_engaged && column[j]->shoving;
  out = DriveCommand{};
  if (ahead_engaged) {
    robot.shoving = true;
    reset_navigation(robot);
  }
  return true;
}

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

DriveCommand back_off(const RobotRuntime& robot) {
  return DriveCommand{-0.5 * robot.kind->max_wheel_speed, 0.0};
}

// Into the push phase (from the waiting pose or paused at the block): the progress and askew
// clocks count pushing time only.
// Off its lane, on a corner or pressing askew: this robot re-grips at once, and the coalition
// follows by radio (a leader raises its formation's re-grip count, a member asks its leader).
void call_regrip(RobotRuntime& robot, double time) {
  robot.regrip_at = time;
  if (robot.command.role == coord::ExecutionRole::leader) {
    ++robot.formation.regrip;
    ++robot.formation.revision;
  } else {
    robot.regrip_wanted = true;
  }
}

void begin_pushing(RobotRuntime& robot, double time, Vec2 block) {
  robot.phase = PushPhase::push;
  robot.facing_at = time;
  robot.pushing_since = time;
  robot.progress_time = time;
  robot.progress_block = block;
}

DriveCommand step_push(BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task) {
  ensure_plan(ctx, robot, task);
  PushPlan& plan = ctx.plans[task.id];
  // No route (other blocks in the way, say): tried again now and then, as things move.
  const double retry = robot.behaviour->block_route.retry_period;
  if (retry > 0.0 && plan.block >= 0 && !plan.route.valid && ctx.time >= plan.route_retry_at) {
    replan_route(ctx, task, plan, robot.command.soft_deps_completed);
    plan.route_retry_at = ctx.time + retry;
  }
  if (plan.block < 0 || !plan.route.valid) {
    robot.state = BodyTaskState::stuck;
    return DriveCommand{};
  }
  // Placed is resting within the site's tolerance; the coalition still pushes a block that stopped
  // near the tolerance's edge (a pause in the push) on towards the slot's centre, where a nudge
  // will not take it out again: but only on further in along the slot's entry lane (a correction
  // across it would need room beside the slot that its neighbours may fill, one back out a pusher
  // on the far side), and not once pushing has stalled there.
  if (ctx.block_placed_for(task.id, plan.block) && robot.phase != PushPhase::done) {
    const Vec2 at = block_position(ctx, plan.block);
    const Vec2 slot_at = slot_position(ctx, task);
    const Vec2 off{slot_at.x - at.x, slot_at.y - at.y};
    const Vec2 lane = ctx.entry_axes[static_cast<std::size_t>(task.object)];
    // Further in (the lane points out of the site); a block that went too deep stays.
    const double along = -(off.x * lane.x + off.y * lane.y);
    const double across = std::abs(off.x * lane.y - off.y * lane.x);
    // Nor with a crashed robot beside it: the nudge would push through or into the body.
    bool body_beside = false;
    for (const RobotRuntime& other : ctx.robots) {
      body_beside = body_beside || (!other.alive && dist(position(other), at) < kNudgeClear);
    }
    if (dist(at, slot_at) <
            kWellPlaced * site_of(ctx.model, ctx.model.objects[task.object]).tolerance ||
        robot.stalls > 0 || along <= across || body_beside) {
      robot.phase = PushPhase::done;
      robot.phase_until = ctx.time + 1.0;
    } else {
      plan.nudging = true;
    }
  }
  if (robot.phase == PushPhase::done) {
    robot.state = BodyTaskState::done;
    return ctx.time < robot.phase_until ? back_off(robot) : keep_clear(ctx, robot);
  }
  const PushGeometry g = push_geometry(ctx, robot, task, plan);
  const Vec2 p = position(robot);
  const Vec2 normal{-g.direction.y, g.direction.x};
  const double lateral_error =
      std::abs((p.x - g.contact.x) * normal.x + (p.y - g.contact.y) * normal.y);
  const double lane_along =
      (g.contact.x - g.block.x) * g.face_normal.x + (g.contact.y - g.block.y) * g.face_normal.y;
  const double along = (p.x - g.block.x) * g.face_normal.x + (p.y - g.block.y) * g.face_normal.y;
  const bool off_face =
      rides_the_corner(along, lane_along, g.half_width, robot.in_contact, plan.spacer >= 0);
  const bool off_lane = lateral_error > kLaneSlip || off_face;
  const double behind = (p.x - g.block.x) * g.direction.x + (p.y - g.block.y) * g.direction.y;
  const double push_heading = std::atan2(g.direction.y, g.direction.x);
  const bool stalled_out = robot.stalls >= kStallsBeforeStuck;
  const auto set_state = [&](BodyTaskState state) {
    robot.state = stalled_out && state != BodyTaskState::ready ? BodyTaskState::stuck : state;
  };
  // Waiting at the block (its waiting pose, or paused against it) until the partners are there
  // too, or long enough to push alone: but not while fresh news says a partner is on its way.
  const auto partners_in_place = [&] {
    return coalition_in_place(robot, task) ||
           (ctx.time - robot.ready_since > kPartnerWait && !partner_on_its_way(robot.command));
  };
  // Blocks moving near the slot: the route may have drifted; replan when far from it. A robot
  // that crashed, or a body moved, since the route was planned may lie on it. And a block that
  // waited for the earlier slots sets off along a route planned as things lie now: the earlier
  // blocks that stood in its way then are in their slots.
  if (dist(route_carrot(plan.route.points, g.block, 0.0), g.block) > 1.0 ||
      crashed_robots_changed(ctx, plan) || (!plan.planned_with_deps && !g.wait_for_deps)) {
    replan_route(ctx, task, plan, robot.command.soft_deps_completed);
  }

  // A crashed robot on the lanes first, before anyone takes a pose or pushes.
  // A pusher joins a shove its partners began (one robot alone may be too weak for it), and
  // stops to shove a body the block has run into: bulldozed along, it slows the block to a crawl
  // and would not fit in the site.
  const auto bulldozing = [&] {
    const int blocker = crashed_robot_on_lanes(ctx, robot, task, g);
    return blocker >= 0 && blocker != plan.spacer &&
           bumper_touches(*ctx.robots[blocker].body, ctx.physics.blocks[plan.block]);
  };
  if (robot.phase == PushPhase::approach || robot.phase == PushPhase::align ||
      robot.phase == PushPhase::ready ||
      ((robot.phase == PushPhase::push || robot.phase == PushPhase::paused) &&
       (plan.shove_robot >= 0 || bulldozing()))) {
    DriveCommand out;
    if (step_shove(ctx, robot, task, plan, g, out)) {
      robot.phase = PushPhase::approach;
      return out;
    }
  }
  if (robot.shoving) {
    robot.shoving = false;
    reset_navigation(robot);
  }

  switch (robot.phase) {
    case PushPhase::approach: {
      set_state(BodyTaskState::travelling);
      // Partners already at the block stand on the far side's waiting line: the way to this
      // robot's own pose goes around them, not through the gap between one and the block.
      std::uint64_t partners_standing = 0;
      for (const RobotRuntime& other : ctx.robots) {
        if (other.id != robot.id && other.alive && other.task == task.id &&
            other.phase != PushPhase::approach && other.phase != PushPhase::back_off &&
            other.phase != PushPhase::done) {
          partners_standing |= std::uint64_t{1} << other.id;
        }
      }
      if (trade_lanes(ctx, robot, task, plan, g)) {
        reset_navigation(robot);
        return DriveCommand{};
      }
      DriveCommand out;
      if (navigate(ctx, robot, g.ready, 0.25, plan.block, out, partners_standing)) {
        robot.phase = PushPhase::align;
        reset_navigation(robot);
      }
      return out;
    }
    case PushPhase::align: {
      set_state(BodyTaskState::travelling);
      if (dist(p, g.ready) > 0.6) {
        robot.phase = PushPhase::approach;
        return DriveCommand{};
      }
      const double error = wrap(push_heading - heading(robot));
      if (std::abs(error) < 0.15) {
        robot.phase = PushPhase::ready;
        robot.ready_since = ctx.time;
        return DriveCommand{};
      }
      return face(robot, push_heading);
    }
    case PushPhase::ready:
    case PushPhase::hold: {
      const bool waiting_for_sync = !robot.command.push_enabled;
      set_state(waiting_for_sync ? BodyTaskState::ready : BodyTaskState::pushing);
      // A robot of another task close by (caught between the block and the waiting line, or on
      // its way past): step away from it so it can get out or through instead of being boxed
      // in, but no nearer the block than the contact pose. A partner still on its way to its
      // lane close by: wait up against the block, so that the waiting line behind (which may lie
      // along a wall) is free for it to pass.
      Vec2 station = g.ready;
      for (const RobotRuntime& other : ctx.robots) {
        if (other.id != robot.id && other.alive && other.task == task.id &&
            other.phase == PushPhase::approach && dist(position(other), p) < kPartnerPass) {
          station = Vec2{g.contact.x - g.direction.x * kCloseUpGap,
                         g.contact.y - g.direction.y * kCloseUpGap};
        }
      }
      for (const RobotRuntime& other : ctx.robots) {
        if (other.id == robot.id || other.task == task.id || !other.alive) continue;
        const Vec2 o = position(other);
        if (dist(o, p) < kGiveWayRange) {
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
      if (dist(p, station) > 0.8 || behind > 0.0) {
        robot.phase = PushPhase::approach;
        return DriveCommand{};
      }
      if (!robot.command.push_enabled || robot.phase == PushPhase::hold)
        robot.ready_since = ctx.time;
      if (robot.command.push_enabled && !g.wait_for_deps && partners_in_place()) {
        robot.push_started = ctx.time + ctx.dt * 0.5;
        robot.in_contact = false;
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
      return face(robot, push_heading);
    }
    case PushPhase::paused: {
      // Stopped against the block: it pushes again as soon as the synchronisation is back and
      // its partners are at the block (as from the waiting pose), without first backing off to
      // the waiting pose and closing the gap again.
      set_state(BodyTaskState::ready);
      if (off_lane || behind > -0.05 || robot.regrip_at >= robot.push_started) {
        robot.phase = PushPhase::back_off;
        robot.phase_until = ctx.time + 0.5;
        return DriveCommand{};
      }
      if (g.wait_for_deps) {
        robot.phase = PushPhase::hold;
        return DriveCommand{};
      }
      if (!robot.command.push_enabled) robot.ready_since = ctx.time;
      if (!robot.command.push_enabled || !partners_in_place()) return DriveCommand{};
      begin_pushing(robot, ctx.time, g.block);
      return DriveCommand{};
    }
    case PushPhase::push: {
      set_state(BodyTaskState::pushing);
      if (!robot.command.push_enabled) {
        // Lost synchronisation: stop where it is; still at the block, it waits there.
        robot.phase = robot.in_contact ? PushPhase::paused : PushPhase::ready;
        robot.ready_since = ctx.time;
        // The wheel loops let go of the push at once: an integral wound up against the block
        // would go on pushing it unsynchronised.
        robot.drive = DriveState{};
        return DriveCommand{};
      }
      if (g.wait_for_deps) {
        robot.phase = PushPhase::hold;
        return DriveCommand{};
      }
      // A pusher that met the block askew and presses on at the angle (its wheels at their force
      // bound have nothing left to turn it with) drives the block off its lane.
      const bool askew = robot.in_contact && std::abs(wrap(push_heading - heading(robot))) > kAskew;
      if (!askew || g.pushes_spacer) robot.facing_at = ctx.time;
      // Off its lane (the route turned, the block slewed), on the block's corner or pressing
      // askew: the coalition re-grips together. A partner stepping back is plain to see, so the
      // others stop and re-take their poses too.
      if (off_lane || behind > -0.05 || ctx.time - robot.facing_at > kAskewTime)
        call_regrip(robot, ctx.time);
      if (robot.regrip_at >= robot.push_started) {
        robot.phase = PushPhase::back_off;
        robot.phase_until = ctx.time + 0.5;
        return DriveCommand{};
      }
      // Pushing through a crashed robot, that body is what the bumper meets; in a row behind, the
      // partners ahead are.
      const b2Body* pushed =
          g.pushes_spacer ? ctx.robots[plan.spacer].body : ctx.physics.blocks[plan.block];
      const bool touching = bumper_touches(*robot.body, g.row_depth > 0.0 ? nullptr : pushed);
      // The stall clock runs only while the whole coalition presses on the block: a pusher that
      // is alone at it for a moment (its partner still closing in or re-gripping) waits for it
      // instead of backing off, which would leave the partner alone in turn.
      if (!coalition_pressing(ctx, robot, task)) {
        robot.progress_time = ctx.time;
        robot.progress_block = g.block;
      }
      if (ctx.time - robot.progress_time > kStallTime) {
        // No progress: either pressing without moving it (too few pushers in contact) or not
        // pressing at all (slid off its lane); both re-approach.
        // A nudge (see below) moves the block at under the resting speed: it makes less way.
        const double way = plan.nudging ? 0.5 * kNudgeSpeed * kStallTime : 0.1;  // m
        if (dist(g.block, robot.progress_block) < way) {
          // Stuck only when the whole coalition was there and still could not move it; a
          // missing partner is the coordination's business, not a physical dead end.
          if (coalition_in_place(robot, task)) ++robot.stalls;
          robot.phase = PushPhase::back_off;
          robot.phase_until = ctx.time + 0.8;
          return DriveCommand{};
        }
        robot.stalls = 0;
        robot.progress_time = ctx.time;
        robot.progress_block = g.block;
      }
      // Aim a little ahead of the contact point so lateral drift from the lane is corrected.
      const double lead = robot.in_contact ? kContactLead : 0.6;  // m
      const Vec2 aim{g.contact.x + g.direction.x * lead, g.contact.y + g.direction.y * lead};
      // Close the last gap gently: ramming a block nudges it even when it is too heavy to push.
      const double sweep = sweep_to_block(*pushed, p, g.direction, robot.kind->radius);
      if (sweep >= kNoTouch) call_regrip(robot, ctx.time);  // it would slide past the block
      const double gap = sweep - g.row_depth;
      if (touching) robot.in_contact = true;
      const double full = kPushSpeed * robot.kind->max_wheel_speed;
      // Ease off towards the slot so the block stops in it instead of sliding past.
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
    case PushPhase::settle: {
      // The block is at its slot: stand still and let it come to rest (then it is placed).
      set_state(BodyTaskState::pushing);
      if (ctx.time >= robot.phase_until) {
        robot.phase = PushPhase::back_off;
        robot.phase_until = ctx.time + 0.6;
      }
      return DriveCommand{};
    }
    case PushPhase::back_off: {
      set_state(BodyTaskState::travelling);
      if (ctx.time >= robot.phase_until) {
        robot.phase = PushPhase::approach;
        reset_navigation(robot);
      }
      return back_off(robot);
    }
    case PushPhase::done:
      break;
  }
  return DriveCommand{};
}

// Idle robots keep clear (see control/keep_clear.hpp).
DriveCommand keep_clear(BehaviourContext& ctx, RobotRuntime& robot) {
  BodyPort port(ctx, robot, -1);
  control::NavigationSelf self = self_of(robot);
  return control::keep_clear(robot.nav, self, port, ctx.model, ctx.robot_maps[robot.kind_index],
                             ctx.time);
}

}  // namespace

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
