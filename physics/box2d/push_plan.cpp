// The push plan: which physical block a push task moves, the route its coalition pushes it along
// (replanned as crashed robots and blocks move), and the lanes its pushers take on the face. The
// leader plans; its formation carries the block and the route to the members.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>
#include <vector>

#include "box2d/behaviour_internal.hpp"

namespace cobuild::physics::box2d {
namespace {

constexpr double kLaneWeight = 3.0;  // m of distance one metre off a slot's lane is worth
constexpr double kLaneTrade = 0.3;   // m both ways must shrink by for partners to trade lanes
constexpr double kBodyMoved = 0.3;   // m a crashed robot moves before the routes are planned anew

// A leader's block and route go into its formation (its agent carries them in its syncs).
void publish_plan(RobotRuntime& robot) {
  if (robot.command.role != coord::ExecutionRole::leader) return;
  const PushPlan& plan = robot.plan;
  // Called every sub-step: compared in place, copied only when it changed.
  const bool same_route =
      plan.route.valid ? robot.formation.route == plan.route.points : robot.formation.route.empty();
  if (robot.formation.block == plan.block && same_route) return;
  robot.formation.block = plan.block;
  if (plan.route.valid) {
    robot.formation.route = plan.route.points;
  } else {
    robot.formation.route.clear();
  }
  ++robot.formation.revision;
}

// A member pushes the block along the route of its leader's formation, once it has heard one
// (until then it plans its own). Returns whether it follows one.
bool follow_leader(const BehaviourContext& ctx, RobotRuntime& robot) {
  PushPlan& plan = robot.plan;
  const coord::Formation& f = robot.formation;
  const bool heard = robot.command.role == coord::ExecutionRole::member && f.revision != 0 &&
                     f.block >= 0 && f.block < static_cast<int>(ctx.physics.blocks.size()) &&
                     !f.route.empty();
  if (!heard) {
    plan.follows_leader = false;
    return false;
  }
  if (!plan.follows_leader || plan.block != f.block || plan.route.points != f.route) {
    plan = PushPlan{};
    plan.block = f.block;
    plan.route.points = f.route;
    plan.route.valid = true;
    plan.follows_leader = true;
  }
  return true;
}

// Whether the robot heard that the coalition of another task moves `block` (of an earlier task
// only, with `earlier`: two that chose the same block before they heard of each other leave it
// to the lower task id).
bool block_taken(const RobotRuntime& robot, const coord::Task& task, int block,
                 bool earlier = false) {
  for (const coord::BlockClaim& claim : robot.command.claims) {
    if (claim.task != task.id && claim.block == block && (!earlier || claim.task < task.id))
      return true;
  }
  return false;
}

// The plan has no block, its block was built into the site for another task, or another
// coalition claims it first.
bool needs_block(const BehaviourContext& ctx, const RobotRuntime& robot, const coord::Task& task) {
  const int block = robot.plan.block;
  return block < 0 || (ctx.block_in_site(block) && !ctx.block_placed_for(task.id, block)) ||
         block_taken(robot, task, block, true);
}

}  // namespace

void replan_route(const BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task) {
  PushPlan& plan = robot.plan;
  const CoalitionPlan& coalition = ctx.coalitions[task.id];
  const ObjectSpec& object = ctx.model.objects[task.object];
  // Around the other blocks where they lie: still world truth (issue 18). Routes around the blocks
  // the robot knows of (known_blocks) lost completions and added push_without_sync violations.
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
  plan.planned_with_deps = robot.command.soft_deps_completed;
  plan.planned_around = coalition.route_around.ids().size();
  plan.crashed_at.clear();
  for (RobotId id : robot.crashes.crashed_robots()) {
    const Vec2 q = robot.crashes.where(id);
    plan.crashed_at.push_back(PushPlan::CrashedBody{id, q});
    const double r = robot_radius(ctx, id);
    const Rect body{q, {r, r}};
    if (coalition.route_around.contains(id)) {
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
  publish_plan(robot);
}

bool crashed_robots_changed(const BehaviourContext& ctx, const RobotRuntime& robot,
                            const CoalitionPlan& coalition) {
  const PushPlan& plan = robot.plan;
  const Vec2 half = block_spec(ctx, plan.block).half_extent;
  const Vec2 block = block_position(ctx, plan.block);
  const std::vector<RobotId>& crashed = robot.crashes.crashed_robots();
  if (crashed.size() != plan.crashed_at.size()) return true;
  for (std::size_t k = 0; k < crashed.size(); ++k) {
    const RobotId id = crashed[k];
    if (plan.crashed_at[k].robot != id) return true;
    const Vec2 then = plan.crashed_at[k].at;
    const Vec2 now = robot.crashes.where(id);
    const double r = robot_radius(ctx, id);
    const bool at_block = std::abs(now.x - block.x) < r + half.x + kBodyMoved &&
                          std::abs(now.y - block.y) < r + half.y + kBodyMoved;
    if (id == coalition.shove_robot || id == coalition.spacer || at_block ||
        dist(now, then) < kBodyMoved) {
      continue;
    }
    if (body_moved_onto_route(plan.route.points, half, then, now, r)) return true;
  }
  return false;
}

void ensure_plan(BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task) {
  if (follow_leader(ctx, robot)) return;
  PushPlan& plan = robot.plan;
  if (!needs_block(ctx, robot, task)) {
    publish_plan(robot);
    return;
  }
  const ObjectSpec& object = ctx.model.objects[task.object];
  const Vec2 believed = believed_object_position(ctx, robot, task.object);
  const Vec2 slot = slot_of(ctx.model, object).position;
  const Vec2 lane = ctx.entry_axes[static_cast<std::size_t>(task.object)];
  plan = PushPlan{};
  double best = 1e18;
  for (std::size_t b = 0; b < ctx.model.objects.size(); ++b) {
    if (ctx.model.objects[b].kind != object.kind) continue;
    const int block = static_cast<int>(b);
    if (ctx.block_in_site(block) && !ctx.block_placed_for(task.id, block)) continue;
    if (block_taken(robot, task, block)) continue;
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
  replan_route(ctx, robot, task);
}

namespace {

// A pusher of the coalition as the leader knows it: itself, or a partner by its latest news.
struct LaneCandidate {
  RobotId robot = coord::kNone;
  int rank = 0;
  Vec2 at;  // m
  bool approaching = false;
  bool jammed = false;
};

std::vector<LaneCandidate> lane_candidates(const RobotRuntime& leader) {
  std::vector<LaneCandidate> all;
  const bool approaching = leader.phase == PushPhase::approach;
  all.push_back(LaneCandidate{leader.id, leader.command.coalition_rank, position(leader),
                              approaching, approaching && leader.nav.jams > 0});
  for (const coord::PartnerNews& news : leader.command.partners) {
    const bool on_its_way = news.status.phase == static_cast<std::uint8_t>(PushPhase::approach);
    all.push_back(LaneCandidate{news.robot,
                                news.rank,
                                {news.pose.x, news.pose.y},
                                on_its_way,
                                on_its_way && news.status.jammed});
  }
  std::sort(all.begin(), all.end(),
            [](const LaneCandidate& a, const LaneCandidate& b) { return a.robot < b.robot; });
  return all;
}

}  // namespace

bool trade_lanes(RobotRuntime& robot, const CoalitionPlan& coalition, const PushGeometry& g) {
  if (robot.command.role != coord::ExecutionRole::leader || g.lanes < 2 ||
      g.lanes < robot.command.coalition_size || coalition.spacer >= 0)
    return false;
  // Called every sub-step: nothing to trade while nobody is jammed.
  const bool any_jammed =
      (robot.phase == PushPhase::approach && robot.nav.jams > 0) ||
      std::any_of(robot.command.partners.begin(), robot.command.partners.end(),
                  [](const coord::PartnerNews& news) { return news.status.jammed; });
  if (!any_jammed) return false;
  std::vector<int>& lanes = robot.formation.lanes;
  std::vector<int> order(static_cast<std::size_t>(g.lanes));
  if (lanes.size() == order.size()) {
    order = lanes;
  } else {
    std::iota(order.begin(), order.end(), 0);
  }
  const auto ready_of = [&](int lane) {
    return along_line(along_line(g.lane_origin, g.face_normal, g.first_lane + lane * g.lane),
                      g.direction, -kReadyGap);
  };
  const auto rank_of = [&](const LaneCandidate& c) { return std::clamp(c.rank, 0, g.lanes - 1); };
  const std::vector<LaneCandidate> all = lane_candidates(robot);
  for (const LaneCandidate& stuck : all) {
    if (!stuck.jammed) continue;
    for (const LaneCandidate& other : all) {
      const int mine = rank_of(stuck);
      const int theirs = rank_of(other);
      if (!other.approaching || theirs == mine) continue;
      const Vec2 my_pose = ready_of(order[mine]);
      const Vec2 their_pose = ready_of(order[theirs]);
      if (dist(stuck.at, their_pose) + dist(other.at, my_pose) + kLaneTrade <
          dist(stuck.at, my_pose) + dist(other.at, their_pose)) {
        std::swap(order[mine], order[theirs]);
        lanes = order;
        ++robot.formation.revision;
        return stuck.robot == robot.id || other.robot == robot.id;
      }
    }
  }
  return false;
}

}  // namespace cobuild::physics::box2d
