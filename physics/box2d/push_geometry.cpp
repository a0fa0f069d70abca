// The geometry of a push: the face the coalition pushes on, where each pusher stands on it (its
// lane in the formation, its contact and waiting poses), and which way it drives.
#include <algorithm>
#include <cmath>
#include <vector>

#include "box2d/behaviour_internal.hpp"

namespace cobuild::physics::box2d {
namespace {

constexpr double kFaceHysteresis = 0.35;  // cosine margin before the pushers change face
constexpr double kPushCone = 0.2;   // rad off the face normal a pusher may push (friction 0.3)
constexpr double kTurnShift = 0.6;  // m of formation shift per radian the block must turn
constexpr double kCarrot = 0.8;     // m, how far ahead on its route a block is steered to

// Whether another coalition's shoving column stands, or lines up, in the slot of `task`'s block:
// built in now, the block would take the column's places, and the body it clears (out of a slot
// beside, say) could not be cleared any more. The block waits as for an earlier slot.
bool slot_kept_for_a_shove(const BehaviourContext& ctx, const coord::Task& task) {
  const ObjectSpec& object = ctx.model.objects[task.object];
  const double radius = ctx.model.robot_kinds[0].radius;
  // The other coalitions at work, through their live members (as for a shove's claim).
  for (const RobotRuntime& member : ctx.robots) {
    if (!member.alive || member.task == coord::kNone || member.task == task.id) continue;
    const CoalitionPlan& other = ctx.coalitions[member.task];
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

// Where the block should go now: towards its carrot on the route, or its slot once near it.
Vec2 wanted_direction(PushPlan& plan, Vec2 block, Vec2 slot) {
  Vec2 carrot = segment_carrot(plan.route.points, plan.segment, block, kCarrot);
  if (dist(block, slot) < 1.0) carrot = slot;
  double dx = carrot.x - block.x;
  double dy = carrot.y - block.y;
  double length = std::hypot(dx, dy);
  if (length < 1e-6) {
    dx = slot.x - block.x;
    dy = slot.y - block.y;
    length = std::max(1e-6, std::hypot(dx, dy));
  }
  return Vec2{dx / length, dy / length};
}

// The block's four faces as it lies (body frame: +x, -x, +y, -y).
struct BlockFaces {
  Vec2 outward[4];       // unit, the face's outward normal
  double depth[4];       // m from the block's centre to the face
  double half_width[4];  // m, half the face's width
};

BlockFaces faces_of(const b2Body& block, const BlockKindSpec& spec) {
  const double angle = block.GetAngle();
  const Vec2 ex{std::cos(angle), std::sin(angle)};
  const Vec2 ey{-std::sin(angle), std::cos(angle)};
  return BlockFaces{
      {ex, {-ex.x, -ex.y}, ey, {-ey.x, -ey.y}},
      {spec.half_extent.x, spec.half_extent.x, spec.half_extent.y, spec.half_extent.y},
      {spec.half_extent.y, spec.half_extent.y, spec.half_extent.x, spec.half_extent.x}};
}

// Push on the rear face: the one whose outward normal points most against the wanted motion.
// A face whose pushers would stand in another block or a wall cannot be pushed on (a block that
// drifted up against a built one near its slot, or against one waiting outside the site): the
// best face the pushers fit behind is, as long as it pushes towards the slot at all. The leader
// keeps its face until another is clearly better (no flipping on diagonals); a member pushes on
// the face of its leader's formation, once it has heard one. The choice is the robot's face, and
// a leader's goes into its formation.
int choose_face(const BehaviourContext& ctx, RobotRuntime& robot, const BlockFaces& faces,
                Vec2 block, Vec2 wanted, int size) {
  const auto against = [&](int k) {
    return -(faces.outward[k].x * wanted.x + faces.outward[k].y * wanted.y);
  };
  const FormationParams& formation = ctx.model.behaviour.formation;
  const GridMap& map = ctx.robot_maps[robot.kind_index];
  int fit[4] = {-1, -1, -1, -1};  // per face: not looked at yet, no, yes
  const auto pushers_fit = [&](int k) {
    if (fit[k] >= 0) return fit[k] == 1;
    fit[k] = 0;
    const Vec2 o = faces.outward[k];
    const Vec2 along{-o.y, o.x};
    for (const control::FormationPlace& place :
         control::formation_places(size, faces.half_width[k], robot.kind->radius, formation)) {
      const double behind = faces.depth[k] + robot.kind->radius + 0.02 + place.depth;
      const Vec2 at{block.x + o.x * behind + along.x * place.along,
                    block.y + o.y * behind + along.y * place.along};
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
  return face;
}

// Pushing through a crashed robot: it lies against the pushed face in one pusher's lane (the
// formation shifts to put a lane on it), and that pusher's contact is behind the body. `rank` is
// this robot's lane, `offset` its place along the face without the body. A body that no longer
// lies so is no spacer any more.
void place_at_spacer(const BehaviourContext& ctx, const RobotRuntime& robot, CoalitionPlan& plan,
                     int size, int rank, double offset, PushGeometry& g) {
  const Vec2 out = g.face_out;
  const Vec2 normal = g.face_normal;
  const double lane = g.lane;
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
  const bool lanes_on_face = first > -g.half_width && last < g.half_width;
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
    g.spacer = plan.spacer;
  } else {
    plan.spacer = -1;
  }
}

}  // namespace

int lane_of(const coord::Formation& formation, int rank, int size) {
  return static_cast<int>(formation.lanes.size()) == size ? formation.lanes[rank] : rank;
}

PushGeometry push_geometry(const BehaviourContext& ctx, RobotRuntime& robot,
                           const coord::Task& task, PushPlan& plan, CoalitionPlan& coalition) {
  PushGeometry g;
  const b2Body& block = *ctx.physics.blocks[plan.block];
  g.block = from_b2(block.GetPosition());
  const Vec2 slot = slot_position(ctx, task);
  // The block waits where it is until the robot's agent knows (by message) the soft dependencies
  // completed: parked near the mouth it would stand in the earlier blocks' way.
  const bool deps_filled = robot.command.soft_deps_completed;
  g.wait_for_deps = !deps_filled || slot_kept_for_a_shove(ctx, task);
  const Vec2 wanted = wanted_direction(plan, g.block, slot);
  // A pushed box moves along its face's normal, so the block is steered by turning it: the
  // formation shifts along the face, right of centre to turn the block left and vice versa.
  const BlockFaces faces = faces_of(block, block_spec(ctx, plan.block));
  const int size = std::max(1, robot.command.coalition_size);
  const FormationParams& formation = ctx.model.behaviour.formation;
  const double lane = 2.0 * robot.kind->radius + formation.lane_gap;
  const int face = choose_face(ctx, robot, faces, g.block, wanted, size);
  const Vec2 out = faces.outward[face];
  g.direction = Vec2{-out.x, -out.y};
  const Vec2 normal{-g.direction.y, g.direction.x};  // left of the push direction
  const double turn =
      wrap(std::atan2(wanted.y, wanted.x) - std::atan2(g.direction.y, g.direction.x));
  // The lane this robot takes, counted along the face (its rank's, unless partners traded).
  // The formation: side by side, or staggered rows on a face too narrow (control/formation.hpp).
  const int rank =
      lane_of(robot.formation, std::clamp(robot.command.coalition_rank, 0, size - 1), size);
  const std::vector<control::FormationPlace> formation_places =
      control::formation_places(size, faces.half_width[face], robot.kind->radius, formation);
  const int front = control::abreast_on_face(faces.half_width[face], robot.kind->radius, formation);
  const int abreast = std::min(size, front);
  const double formation_half = (abreast - 1) / 2.0 * lane + 0.5 * robot.kind->radius;
  const double room = std::max(0.0, faces.half_width[face] - formation_half);
  const double shift = std::clamp(-kTurnShift * turn, -room, room);
  const double offset = shift + formation_places[static_cast<std::size_t>(rank)].along;
  const double back = faces.depth[face] + robot.kind->radius + 0.02;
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
  g.half_width = faces.half_width[face];
  if (coalition.spacer >= 0) place_at_spacer(ctx, robot, coalition, size, rank, offset, g);
  // Within the contact's friction cone the pushers may push at an angle to the face: the block
  // then moves that way too, which corrects a lateral drift without turning the block first.
  const double slant = std::clamp(turn, -kPushCone, kPushCone);
  const double drive = std::atan2(g.direction.y, g.direction.x) + slant;
  g.direction = Vec2{std::cos(drive), std::sin(drive)};
  g.ready = Vec2{g.contact.x - g.direction.x * kReadyGap, g.contact.y - g.direction.y * kReadyGap};
  return g;
}

}  // namespace cobuild::physics::box2d
