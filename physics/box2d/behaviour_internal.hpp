#pragma once
// What the behaviour files (find, push, shove, navigation) share and nothing outside them uses:
// the robot's pose and the world's blocks read through the context, the geometry of a push, the
// tests that keep robots and bodies out of slots and lanes, and the steps one behaviour lends
// another.
#include <cmath>
#include <cstdint>
#include <vector>

#include "box2d/behaviours.hpp"

namespace cobuild::physics::box2d {

// Tuning several behaviour files share (the rest stays in the file that uses it).
inline constexpr double kReadyGap = 0.3;     // m between bumper and block while waiting for sync
inline constexpr double kKnownMatch = 1.2;   // m, a seen block this close to a known object is it
inline constexpr double kShoveClear = 0.08;  // m between a crashed robot and a lane once clear
inline constexpr double kShoveMaxTravel = 3.0;  // m, a way out longer than this is no way out
inline constexpr double kPlaceSlack = 0.05;     // m a column's place may overlap a built block

inline double dist(Vec2 a, Vec2 b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}
inline double wrap(double a) {
  return control::wrap_angle(a);
}
inline Vec2 position(const RobotRuntime& r) {
  return from_b2(r.body->GetPosition());
}
inline double heading(const RobotRuntime& r) {
  return r.body->GetAngle();
}
inline Pose2 pose_of(const RobotRuntime& r) {
  return Pose2{r.body->GetPosition().x, r.body->GetPosition().y, r.body->GetAngle()};
}
inline double robot_radius(const BehaviourContext& ctx, RobotId id) {
  return ctx.model.robot_kinds[ctx.model.robots[static_cast<std::size_t>(id)].kind].radius;
}
inline Vec2 block_position(const BehaviourContext& ctx, int block) {
  return from_b2(ctx.physics.blocks[block]->GetPosition());
}
inline const BlockKindSpec& block_spec(const BehaviourContext& ctx, int object) {
  return kind_of(ctx.model, ctx.model.objects[object]);
}
// Whether `p` lies in any site grown by `grow`.
inline bool in_a_site(const BehaviourContext& ctx, Vec2 p, double grow = 0.0) {
  return in_any_site(ctx.model, p, grow);
}
inline Vec2 slot_position(const BehaviourContext& ctx, const coord::Task& task) {
  return slot_of(ctx.model, ctx.model.objects[task.object]).position;
}
inline Vec2 along_line(Vec2 from, Vec2 direction, double length) {
  return Vec2{from.x + direction.x * length, from.y + direction.y * length};
}

// Turn towards `target` and drive at up to `speed`, slowing for large heading errors.
inline DriveCommand steer_to(const RobotRuntime& robot, Vec2 target, double speed) {
  return control::steer_to(pose_of(robot), *robot.kind, target, speed, robot.behaviour->drive);
}
inline DriveCommand face(const RobotRuntime& robot, double direction) {
  return control::face(pose_of(robot), *robot.kind, direction, robot.behaviour->drive);
}

// ---- perception memory and navigation (behaviour_navigation.cpp) --------------------------------

// The blocks `robot` knows of but `target_block`, as boxes: those its camera saw lately (where it
// saw them), the objects its agent knows of outside the sites (where they were found), and the
// blocks its agent knows built (in their slots, as placed).
std::vector<Rect> known_blocks(const BehaviourContext& ctx, const RobotRuntime& robot,
                               int target_block);

// The robot's map for a new plan: known map, the target block, blocks the camera saw lately, the
// blocks in the site, crashed robots, and the robots in `standing`.
GridMap navigation_map(const BehaviourContext& ctx, const RobotRuntime& robot, int target_block,
                       bool with_robots, const std::vector<Vec2>& standing);

// Keeps the latest sighting of every block the camera sees, and where it saw robots (estimated as
// if of its own size: a robot's blob does not say which robot it is).
void remember_sightings(const BehaviourContext& ctx, RobotRuntime& robot);

// Navigates towards `goal` (see control/navigator.hpp), the block `target_block` left off the map.
bool navigate(BehaviourContext& ctx, RobotRuntime& robot, Vec2 goal, double tolerance,
              int target_block, DriveCommand& out, const std::vector<Vec2>& standing = {});

void reset_navigation(RobotRuntime& robot);

// Whether a robot sensed at `at` is, as far as the robot knows, one of its partners (near where
// their latest news put them, allowing for how far they may have driven since) or a crashed body
// it believes lies there.
bool is_a_partner_or_a_body(const BehaviourContext& ctx, const RobotRuntime& robot, Vec2 at);

// Idle robots keep clear (see control/keep_clear.hpp).
DriveCommand keep_clear(BehaviourContext& ctx, RobotRuntime& robot);

// ---- blocks and slots as they lie (block_space.cpp) ---------------------------------------------

// Whether `robot` knows the slot of `object` built: its agent knows the push of the object
// completed, or its camera saw a block resting there lately (any block: those of a kind are
// interchangeable).
bool slot_built(const BehaviourContext& ctx, const RobotRuntime& robot, const ObjectSpec& object);

// Whether a disc of `radius` at `q` overlaps where the block of `object` will rest in its slot.
bool in_slot_of(const BehaviourContext& ctx, const ObjectSpec& object, Vec2 q, double radius);

// Whether a disc at `q` overlaps a slot `robot` does not know built.
bool in_unbuilt_slot(const BehaviourContext& ctx, const RobotRuntime& robot, Vec2 q, double radius);

// Whether a disc at `q` lies on the straight run in of a slot `robot` does not know built: the
// strip along its entry lane, from the slot out to where the run starts, as wide as the block or
// its coalition side by side, whichever is wider.
bool on_unbuilt_entry_lane(const BehaviourContext& ctx, const RobotRuntime& robot, Vec2 q,
                           double radius);

// Distance from `at` to the outline of block `b` as it lies now (0 inside it).
double distance_to_block(const BehaviourContext& ctx, int b, Vec2 at);

// A disc of `radius` at `at` overlaps no block as they lie now (of those built into the site only,
// with `built_only`).
bool clear_of_blocks(const BehaviourContext& ctx, Vec2 at, double radius, bool built_only = false);

// ---- the find (find_behaviour.cpp) --------------------------------------------------------------

DriveCommand step_find(BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task);

// ---- the geometry of a push (push_geometry.cpp) -------------------------------------------------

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
  int spacer = -1;             // the crashed robot the coalition pushes the block through, -1 none
};

// Where this robot pushes the plan's block from, and which way, as things lie now. The leader's
// choice of face goes into its formation; a member takes its leader's.
PushGeometry push_geometry(const BehaviourContext& ctx, RobotRuntime& robot,
                           const coord::Task& task, PushPlan& plan, CoalitionPlan& coalition);

// ---- the push plan and its route (push_plan.cpp) ------------------------------------------------

// The robot's plan's block's route from where it is now, around the other blocks, and, as a
// leader, into its formation.
void replan_route(const BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task);

// A robot crashed since the route was planned, or a body was moved onto the route (shoved there
// by another coalition, say; not one this coalition shoves or pushes through or bulldozes).
bool crashed_robots_changed(const BehaviourContext& ctx, const RobotRuntime& robot,
                            const CoalitionPlan& coalition);

// Picks the physical block the task moves: of the object's kind, not built into the site, not
// moved by another task, nearest to where the object is believed to be; and plans its route. A
// member that heard its leader's formation takes the leader's block and route instead.
void ensure_plan(BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task);

// The lane of coalition `rank` (of `size`) in a formation: its lanes, or rank order if it has none.
int lane_of(const coord::Formation& formation, int rank, int size);

// Two partners on their way to each other's waiting poses (the face changed under them, say)
// meet head on along the waiting line and jam there for good: once one of them has jammed, the
// leader trades their lanes in its formation when that makes both ways clearly shorter. It knows
// its partners by their news (pose, phase, jammed), and they take the trade when its
// synchronisation brings it. Returns whether the leader's own lane changed.
bool trade_lanes(RobotRuntime& robot, const CoalitionPlan& coalition, const PushGeometry& g);

// ---- crashed robots in the way, and the shove (shove_target.cpp, shove.cpp) ---------------------

// How far the crashed robot `body`, at `q`, has to go along `way` to be out of the way: off the
// lanes, out of every slot still to be built and off their straight runs in (a body shoved from
// one block's lane onto another's is shoved again). kShoveMaxTravel if it is farther.
double way_out(const BehaviourContext& ctx, const RobotRuntime& robot, const PushGeometry& g,
               const PushPlan& plan, const CoalitionPlan& coalition, int body, Vec2 q, Vec2 way);

// The first crashed robot on the lanes, or lying where a block will rest in a slot still to be
// built (the earlier the better: once the slots beside it are built there may be no room left to
// shove it out, so any coalition clears it, one at a time), or on the route of this block while
// it waits for the earlier slots (unless it lies by a block another coalition is moving: shoved
// off this route onto their lanes it would be shoved back); or -1.
int crashed_robot_on_lanes(const BehaviourContext& ctx, const RobotRuntime& robot,
                           const coord::Task& task, const PushGeometry& g);

// Where member `j` of a shoving column stands (0: the head, up against the body at `body`), the
// column driving along the unit `way`: robots of `pusher_radius`, a body of `body_radius`.
Vec2 shove_column_place(Vec2 body, Vec2 way, double pusher_radius, double body_radius,
                        std::size_t j);

// This robot's part in shoving a crashed robot off the coalition's lanes (see shove.cpp): true
// with `out` its drive command, false when there is nothing to shove or no way to shove it.
bool step_shove(BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task,
                CoalitionPlan& coalition, const PushGeometry& g, DriveCommand& out);

// ---- the push (push_behaviour.cpp, push_phases.cpp) ---------------------------------------------

// Off its lane, on a corner or pressing askew: this robot re-grips at once, and the coalition
// follows by radio (a leader raises its formation's re-grip count, a member asks its leader).
void call_regrip(RobotRuntime& robot, double time);

DriveCommand step_push(BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task);

}  // namespace cobuild::physics::box2d
