// The shove: a coalition clears a crashed robot off its lanes. The live members line up in a
// column behind the body (the one with the shortest way to its head first) and drive into it
// together. The way out is along the pushed face, or along the dead robot's own heading, where
// its unpowered wheels roll and one robot can shove it; of the ways the column is strong enough
// for and the map leaves free, the shortest. With no way out, the coalition pushes its block
// through the body or routes the block around it.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "box2d/behaviour_internal.hpp"

namespace cobuild::physics::box2d {
namespace {

using coord::BodyTaskState;

constexpr double kShoveGap = 0.1;        // m between robots lining up in the shoving column
constexpr double kShoveMargin = 1.2;     // drive force over the dead robot's resistance to shove it
constexpr double kShoveLookAhead = 0.3;  // m ahead of a shoved body kept clear of built blocks
constexpr double kNoShove = 1e9;
constexpr double kSpacerMargin = 1.1;  // drive force over the load to push a block through a body
constexpr double kShoveRetry = 40.0;   // s before a given-up shove is tried again
constexpr double kRankWay = 1.0;       // m of way to the shoving column's head one rank is worth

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

// The shove of one crashed robot, as this step finds it.
struct Shove {
  int blocker = -1;  // the crashed robot's index
  const RobotRuntime& dead;
  Vec2 q;                                   // m, where the body lies
  bool in_site = false;                     // it lies in a site
  std::vector<const RobotRuntime*> column;  // the members who come, in the column's order
};

void stop_shoving(CoalitionPlan& coalition, RobotRuntime& robot) {
  coalition.shove_robot = -1;
  robot.shoving = false;
}

// Nothing to shove (no body in the way, the one pushed through, or one given up on until its
// retry), or the shove under way gets nowhere and is given up now: the coalition pushes on.
bool shove_called_off(const BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task,
                      CoalitionPlan& coalition, const PushGeometry& g, int blocker) {
  const bool given_up =
      blocker >= 0 && blocker == coalition.shove_given_up && ctx.time < coalition.shove_retry_at;
  if (blocker < 0 || blocker == coalition.spacer || given_up) {
    stop_shoving(coalition, robot);
    return true;
  }
  bool engaged = false;
  for (const RobotRuntime& other : ctx.robots)
    engaged = engaged || (other.alive && other.task == task.id && other.shoving);
  if (coalition.shove_robot != blocker) {
    tend_without_shove(coalition.shove_clock, ctx.time);
  } else if (coalition.shove_clock.tended_at != ctx.time &&  // once a step, for the whole column
             shove_gets_nowhere(
                 coalition.shove_clock, ctx.time,
                 way_out(ctx, robot, g, robot.plan, coalition, blocker,
                         position(ctx.robots[blocker]), coalition.shove_direction),
                 engaged,
                 pinned_against_block(*ctx.robots[blocker].body, coalition.shove_direction))) {
    // It does not come off (pinned against a block or a wall): push as well as it goes.
    coalition.shove_given_up = blocker;
    coalition.shove_retry_at = ctx.time + kShoveRetry;
    stop_shoving(coalition, robot);
    return true;
  }
  return false;
}

// The live members who come to the shove, in the order the shove fixed when it began (nearest to
// the head of the column first), then rank order for robots that joined later.
std::vector<const RobotRuntime*> members_for_column(const BehaviourContext& ctx,
                                                    const coord::Task& task,
                                                    const CoalitionPlan& coalition, int blocker) {
  std::vector<const RobotRuntime*> column;
  for (const RobotRuntime& other : ctx.robots) {
    if (other.alive && other.task == task.id && may_join_shove(other.phase))
      column.push_back(&other);
  }
  const auto order_of = [&](const RobotRuntime* r) {
    const auto it = std::find(coalition.shove_order.begin(), coalition.shove_order.end(), r->id);
    return coalition.shove_robot == blocker && it != coalition.shove_order.end()
               ? static_cast<int>(it - coalition.shove_order.begin())
               : static_cast<int>(coalition.shove_order.size()) + r->command.coalition_rank;
  };
  std::sort(column.begin(), column.end(), [&](const RobotRuntime* a, const RobotRuntime* b) {
    return order_of(a) != order_of(b) ? order_of(a) < order_of(b) : a->id < b->id;
  });
  return column;
}

Vec2 column_place(const RobotRuntime& robot, const Shove& shove, Vec2 way, std::size_t j) {
  return shove_column_place(shove.q, way, robot.kind->radius, shove.dead.kind->radius, j);
}

// The column must find room between the blocks as they lie, built or not (in the site with its
// full width: it has to get in there between them).
bool room_at(const BehaviourContext& ctx, const RobotRuntime& robot, const Shove& shove, Vec2 at,
             double radius) {
  return ctx.robot_maps[robot.kind_index].free_at(at) &&
         clear_of_blocks(ctx, at, shove.in_site ? radius : 0.9 * radius);
}

// The body lies against the pushed face, in the lanes' depth.
bool behind_the_block(const PushGeometry& g, const Shove& shove) {
  const Vec2 d{shove.q.x - g.lane_origin.x, shove.q.y - g.lane_origin.y};
  const double depth = d.x * g.face_out.x + d.y * g.face_out.y;
  return depth > -0.15 && depth < 2.0 * shove.dead.kind->radius;
}

// The whole coalition behind the body, strong enough for it and the block together, pushes the
// block with one pusher's bumper on the body: no line-up, and the body rolls along its heading
// when it died pushing this way.
bool can_push_through(const BehaviourContext& ctx, const RobotRuntime& robot, const PushGeometry& g,
                      const Shove& shove, bool whole) {
  double drive_force = 0.0;
  for (const RobotRuntime* member : shove.column)
    drive_force += 2.0 * member->kind->max_wheel_force;
  const BlockKindSpec& spec = block_spec(ctx, robot.plan.block);
  // Its wheels roll (it faces the block), the block slides, the pushers' own wheels roll.
  const double load =
      shove_resistance(shove.dead, Vec2{-g.face_out.x, -g.face_out.y}) +
      spec.friction * spec.mass * kGravity +
      static_cast<double>(shove.column.size()) * kRollingResistance * robot.kind->mass * kGravity;
  return whole && behind_the_block(g, shove) && drive_force >= kSpacerMargin * load;
}

// The body drifts off the line it is shoved along: once it is about to run into a block built
// since (or beside) that line, the way is chosen again, not the block knocked out of its slot.
// A block built since the way was chosen may stand where the column's tail lines up: the column
// leaves those places, as long as it stays strong enough. (A place the body's drift takes a few
// centimetres into a block is no reason to.)
void recheck_way(const BehaviourContext& ctx, const RobotRuntime& robot, CoalitionPlan& coalition,
                 const Shove& shove) {
  if (coalition.shove_robot != shove.blocker) return;
  for (double t = 0.05; t <= kShoveLookAhead + 1e-9; t += 0.05) {
    if (!clear_of_blocks(ctx, along_line(shove.q, coalition.shove_direction, t),
                         0.9 * shove.dead.kind->radius, true)) {
      coalition.shove_robot = -1;
      return;
    }
  }
  std::size_t fits = 0;
  while (fits < coalition.shove_column &&
         clear_of_blocks(ctx, column_place(robot, shove, coalition.shove_direction, fits),
                         robot.kind->radius - kPlaceSlack, true)) {
    ++fits;
  }
  if (fits < coalition.shove_needed) {
    coalition.shove_robot = -1;
  } else {
    coalition.shove_column = fits;
  }
}

// Rolling the body `travel` m along `way` on its wheels (along its heading `own`, either way)
// runs it into no block: else it has to skid.
bool rolls_clear(const BehaviourContext& ctx, const Shove& shove, Vec2 own, Vec2 way,
                 double travel) {
  const double along_own = way.x * own.x + way.y * own.y;
  const Vec2 roll{along_own < 0.0 ? -own.x : own.x, along_own < 0.0 ? -own.y : own.y};
  const double roll_length =
      std::min(kShoveMaxTravel, travel / std::max(1e-9, std::abs(along_own)));
  bool can_roll = true;
  for (double t = 0.05; t <= roll_length + 1e-9 && can_roll; t += 0.05) {
    can_roll = clear_of_blocks(ctx, along_line(shove.q, roll, t), 0.9 * shove.dead.kind->radius);
  }
  return can_roll;
}

// How many members the column takes to beat the body's resistance along `way` (the weakest
// counted first, `forces` sorted so), or none when all of them together are too weak.
std::optional<std::size_t> members_to_beat(const Shove& shove, Vec2 way, bool can_roll,
                                           const std::vector<double>& forces) {
  const double resistance = kShoveMargin * shove_resistance(shove.dead, way, can_roll);
  std::size_t needed = 0;
  double force = 0.0;
  while (needed < forces.size() && force < resistance)
    force += forces[needed++];
  if (force < resistance) return std::nullopt;
  return needed;
}

// How many places of the column have room when the body is shoved `travel` m along `way`, or
// none when the body's path is not free (it runs into a block: a built one would be knocked out
// of its slot) or it would end where there is no room for it.
std::optional<std::size_t> column_room(const BehaviourContext& ctx, const RobotRuntime& robot,
                                       const Shove& shove, Vec2 way, double travel) {
  bool free = room_at(ctx, robot, shove, along_line(shove.q, way, travel), shove.dead.kind->radius);
  for (double t = 0.05; t <= travel + 1e-9 && free; t += 0.05) {
    free = clear_of_blocks(ctx, along_line(shove.q, way, t), 0.9 * shove.dead.kind->radius);
  }
  if (!free) return std::nullopt;
  std::size_t fits = 0;
  while (fits < shove.column.size() &&
         room_at(ctx, robot, shove, column_place(robot, shove, way, fits), robot.kind->radius)) {
    ++fits;
  }
  return fits;
}

// Chooses the shortest way out the column is strong enough for and has room for: the plan's
// shove direction, column and members needed. Returns its length, kNoShove if there is none.
double choose_way(const BehaviourContext& ctx, const RobotRuntime& robot, CoalitionPlan& coalition,
                  const PushGeometry& g, const Shove& shove) {
  const double h = heading(shove.dead);
  const Vec2 own{std::cos(h), std::sin(h)};
  std::vector<Vec2> ways = {g.face_normal, Vec2{-g.face_normal.x, -g.face_normal.y}};
  // Along its heading too, unless that drives it into the block or away from the lanes'
  // block side, where the column would have to stand.
  if (std::abs(own.x * g.face_out.x + own.y * g.face_out.y) < 0.7) {
    ways.push_back(own);
    ways.push_back(Vec2{-own.x, -own.y});
  }
  // Each way needs as many members in the column as it takes to beat the body's resistance; the
  // column takes as many more as there is room for.
  std::vector<double> forces;
  for (const RobotRuntime* member : shove.column)
    forces.push_back(2.0 * member->kind->max_wheel_force);
  std::sort(forces.begin(), forces.end());
  double best_travel = kNoShove;
  for (const Vec2 way : ways) {
    const double travel =
        way_out(ctx, robot, g, robot.plan, coalition, shove.blocker, shove.q, way);
    if (travel >= kShoveMaxTravel || travel >= best_travel) continue;
    const bool can_roll = rolls_clear(ctx, shove, own, way, travel);
    const std::optional<std::size_t> needed = members_to_beat(shove, way, can_roll, forces);
    if (!needed) continue;
    const std::optional<std::size_t> fits = column_room(ctx, robot, shove, way, travel);
    if (!fits || *fits < *needed) continue;
    best_travel = travel;
    coalition.shove_direction = way;
    coalition.shove_column = *fits;
    coalition.shove_needed = *needed;
  }
  return best_travel;
}

// No way out the coalition can shove the body along: it pushes its block through the body if it
// is strong enough, else routes the block around it, else (no way around either) pushes through
// it as well as it can (the stall check tells when it cannot).
void without_a_way_out(BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task,
                       CoalitionPlan& coalition, const PushGeometry& g, const Shove& shove,
                       bool whole) {
  const bool routed_around = coalition.route_around.contains(shove.dead.id);
  if (can_push_through(ctx, robot, g, shove, whole)) {
    coalition.spacer = shove.blocker;
  } else if (!routed_around && whole) {
    coalition.route_around.insert(shove.dead.id);
    replan_route(ctx, robot, task);
  } else if (routed_around && !robot.plan.around_bodies && whole && behind_the_block(g, shove)) {
    coalition.spacer = shove.blocker;
  }
}

// The robot nearest (by its way there) to the head of the column leads it, and so on: in plain
// rank order, a leader on the far side of the block would have to squeeze past its partners.
// Fixes the plan's shove order and the column's.
void order_column(const BehaviourContext& ctx, const RobotRuntime& robot, CoalitionPlan& coalition,
                  Shove& shove) {
  const GridMap around = navigation_map(ctx, robot, robot.plan.block, false, {});
  const std::vector<float> field =
      around.distance_field(column_place(robot, shove, coalition.shove_direction, 0));
  std::vector<std::pair<double, const RobotRuntime*>> by_way;
  for (const RobotRuntime* member : shove.column) {
    const double way = around.field_length(field, position(*member));
    // Rank order unless a partner is clearly nearer: each rank counts as a metre more.
    by_way.emplace_back((way < 0.0 ? 1e9 : way) + kRankWay * member->command.coalition_rank,
                        member);
  }
  std::stable_sort(by_way.begin(), by_way.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  coalition.shove_order.clear();
  shove.column.clear();
  for (const auto& [way, member] : by_way) {
    coalition.shove_order.push_back(member->id);
    shove.column.push_back(member);
  }
}

// In the column and driving: the head pushes the body, each robot behind it the one ahead.
// Returns false once it has slipped off (it lines up again).
bool drive_in_column(RobotRuntime& robot, const Shove& shove, std::size_t place, Vec2 s,
                     DriveCommand& out) {
  const RobotRuntime* next = place > 0 ? shove.column[place - 1] : nullptr;
  return next != nullptr
             ? push_disc(robot, position(*next), robot.kind->radius + next->kind->radius, s, out)
             : push_disc(robot, shove.q, robot.kind->radius + shove.dead.kind->radius, s, out);
}

// To its place in the column, facing the way out, and waits there until the partners ahead of it
// drive: then it drives too.
void line_up(BehaviourContext& ctx, RobotRuntime& robot, const Shove& shove, std::size_t place,
             Vec2 s, DriveCommand& out) {
  const Vec2 start = column_place(robot, shove, s, place);
  // An idle robot stands in this place (one just released, say): it keeps clear of robots that
  // come close, so go up to it and wait for it to go, rather than drive it into whatever lies
  // beyond (a built block perhaps).
  for (const RobotRuntime& other : ctx.robots) {
    if (!other.alive || other.task != coord::kNone) continue;
    const double touching = robot.kind->radius + other.kind->radius;
    if (dist(position(other), start) < touching &&
        dist(position(other), position(robot)) < touching + ctx.model.behaviour.keep_clear.range) {
      out = DriveCommand{};
      return;
    }
  }
  if (!navigate(ctx, robot, start, 0.15, robot.plan.block, out)) return;
  const double shove_heading = std::atan2(s.y, s.x);
  if (std::abs(wrap(shove_heading - heading(robot))) > 0.15) {
    out = face(robot, shove_heading);
    return;
  }
  // Line up behind the partners already in the column: they go first.
  bool ahead_engaged = true;
  for (std::size_t j = 0; j < place; ++j)
    ahead_engaged = ahead_engaged && shove.column[j]->shoving;
  out = DriveCommand{};
  if (ahead_engaged) {
    robot.shoving = true;
    reset_navigation(robot);
  }
}

// This robot's part in the column: false when the column has no room for it (or no need of it),
// so it goes on at the block (alone it is too weak to move it).
bool take_place_in_column(BehaviourContext& ctx, RobotRuntime& robot,
                          const CoalitionPlan& coalition, Shove& shove, DriveCommand& out) {
  if (shove.column.size() > coalition.shove_column) shove.column.resize(coalition.shove_column);
  const std::size_t place = static_cast<std::size_t>(
      std::find(shove.column.begin(), shove.column.end(), &robot) - shove.column.begin());
  if (place == shove.column.size()) return false;
  const Vec2 s = coalition.shove_direction;
  const Vec2 p = position(robot);
  const Vec2 q = shove.q;
  const Vec2 line_normal{-s.y, s.x};
  const double off_line = (p.x - q.x) * line_normal.x + (p.y - q.y) * line_normal.y;
  const double ahead = (p.x - q.x) * s.x + (p.y - q.y) * s.y;
  if (robot.shoving && (std::abs(off_line) > 0.35 || ahead > 0.0)) robot.shoving = false;
  robot.state = BodyTaskState::travelling;
  if (robot.shoving) {
    if (drive_in_column(robot, shove, place, s, out)) return true;
    robot.shoving = false;  // slipped off: line up again
    reset_navigation(robot);
  }
  line_up(ctx, robot, shove, place, s, out);
  return true;
}

}  // namespace

Vec2 shove_column_place(Vec2 body, Vec2 way, double pusher_radius, double body_radius,
                        std::size_t j) {
  const double back = pusher_radius + body_radius + kShoveGap +
                      static_cast<double>(j) * (2.0 * pusher_radius + kShoveGap);
  return Vec2{body.x - way.x * back, body.y - way.y * back};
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

bool step_shove(BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task,
                CoalitionPlan& coalition, const PushGeometry& g, DriveCommand& out) {
  const int blocker = crashed_robot_on_lanes(ctx, robot, task, g);
  if (shove_called_off(ctx, robot, task, coalition, g, blocker)) return false;
  const RobotRuntime& dead = ctx.robots[blocker];
  Shove shove{blocker, dead, position(dead), in_a_site(ctx, position(dead)),
              members_for_column(ctx, task, coalition, blocker)};
  // Every member the coalition needs is here (a missing one may yet come and make it strong
  // enough, so nothing is given up for good without it).
  const bool whole =
      shove.column.size() >=
      static_cast<std::size_t>(std::max(task.required_robots, robot.command.coalition_size));
  const bool shove_was_on = coalition.shove_robot == blocker;
  const Vec2 shove_was = coalition.shove_direction;
  recheck_way(ctx, robot, coalition, shove);
  if (coalition.shove_robot != blocker) {
    const double travel = choose_way(ctx, robot, coalition, g, shove);
    if (travel >= kNoShove) {
      robot.shoving = false;
      without_a_way_out(ctx, robot, task, coalition, g, shove, whole);
      return false;
    }
    coalition.shove_robot = blocker;
    // The same way chosen again keeps its stall clock: a body it cannot move is still given up.
    if (!shove_was_on || dist(shove_was, coalition.shove_direction) > 1e-9) {
      restart_shove_clock(coalition.shove_clock, ctx.time, travel);
    }
    order_column(ctx, robot, coalition, shove);
  }
  return take_place_in_column(ctx, robot, coalition, shove, out);
}

}  // namespace cobuild::physics::box2d
