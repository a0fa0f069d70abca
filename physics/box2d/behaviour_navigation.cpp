// Perception memory and navigation: what a robot remembers of the blocks it saw, the map it plans
// on, and its navigator and keep-clear controllers driven through its own sensors.
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "box2d/behaviour_internal.hpp"

namespace cobuild::physics::box2d {
namespace {

// The world side of a robot's controllers: its own sensors fired against the Box2D world, and
// paths on its map (navigation_map: what it knows, and still some world truth, see issue 18).
class BodyPort final : public control::ControlPort {
 public:
  BodyPort(const BehaviourContext& ctx, RobotRuntime& robot, int target_block)
      : ctx_(ctx), robot_(robot), target_block_(target_block) {}
  std::optional<std::vector<Vec2>> plan_path(Vec2 from, Vec2 goal, bool with_robots,
                                             const std::vector<Vec2>& standing) override {
    return navigation_map(ctx_, robot_, target_block_, with_robots, standing).plan(from, goal);
  }
  std::vector<SonarReading> fire_front_sonar() override {
    return read_front_sonar(*ctx_.physics.world, *robot_.body, *robot_.kind, 1.0, robot_.rng);
  }
  std::vector<SonarReading> fire_sonar_ring() override {
    return read_sonar(*ctx_.physics.world, *robot_.body, *robot_.kind, robot_.rng);
  }

 private:
  const BehaviourContext& ctx_;
  RobotRuntime& robot_;
  int target_block_;
};

// After a jam: what the robot's sonar echoes from and the robots its camera sees within reach
// count as obstacles for this plan.
void block_sensed_obstacles(const RobotRuntime& robot, GridMap& map, double margin) {
  constexpr double kReach = 3.0;  // m around the robot
  const Pose2 me = pose_of(robot);
  std::vector<Vec2> echoes;  // from what the map does not have yet (not a wall, not a known block)
  for (const SonarReading& echo : robot.sonar) {
    if (!echo.hit || echo.range > kReach) continue;
    const double along = robot.kind->radius + echo.range;
    const Vec2 at{me.x + along * std::cos(me.theta + echo.angle),
                  me.y + along * std::sin(me.theta + echo.angle)};
    if (map.free_at(at)) echoes.push_back(at);
  }
  for (Vec2 at : echoes)
    map.block_disc(at, margin);
  for (const Vec2 at : robot.robots_seen) {
    if (dist(at, {me.x, me.y}) < kReach) map.block_disc(at, robot.kind->radius + margin);
  }
}

control::NavigationSelf self_of(RobotRuntime& robot) {
  return control::NavigationSelf{pose_of(robot), *robot.kind, robot.sonar, robot.next_front_sonar,
                                 robot.rng};
}

}  // namespace

namespace {

// The axis-aligned box around a block of half extent `half` turned by `angle`.
Rect turned_box(Vec2 center, Vec2 half, double angle) {
  const double c = std::abs(std::cos(angle));
  const double s = std::abs(std::sin(angle));
  return Rect{center, {c * half.x + s * half.y, s * half.x + c * half.y}};
}

}  // namespace

std::vector<Rect> known_blocks(const BehaviourContext& ctx, const RobotRuntime& robot,
                               int target_block) {
  std::vector<Rect> blocks;
  for (const RobotRuntime::SeenBlock& seen : robot.seen_blocks) {
    if (seen.index == target_block ||
        ctx.time - seen.seen > robot.behaviour->perception.block_memory)
      continue;
    blocks.push_back(Rect{seen.at, block_spec(ctx, seen.index).half_extent});
  }
  // Objects the team has found, where they were found (a block not yet moved is still there),
  // except the one this robot is going to push and those already built into the site.
  const Vec2 target = target_block >= 0 ? block_position(ctx, target_block) : Vec2{-1e9, -1e9};
  for (const coord::ObjectSighting& known : robot.command.known_objects) {
    if (in_a_site(ctx, known.position) || dist(known.position, target) < kKnownMatch) continue;
    blocks.push_back(Rect{known.position, block_spec(ctx, known.object).half_extent});
  }
  // Built slots, with the block as placed.
  for (coord::TaskId id : robot.command.completed) {
    const coord::Task& task = ctx.mission.tasks[static_cast<std::size_t>(id)];
    if (task.kind != coord::TaskKind::push) continue;
    const ObjectSpec& object = ctx.model.objects[task.object];
    const SlotSpec& slot = slot_of(ctx.model, object);
    blocks.push_back(turned_box(slot.position, kind_of(ctx.model, object).half_extent, slot.angle));
  }
  return blocks;
}

// The robot's map is what it knows: the static map (walls and obstacles, known a priori), the
// blocks it knows of (known_blocks: driving into a built block would knock it out of its slot),
// and after a jam what its sonar and camera sense around it.
GridMap navigation_map(const BehaviourContext& ctx, const RobotRuntime& robot, int target_block,
                       bool with_robots, const std::vector<Vec2>& standing) {
  GridMap map = ctx.robot_maps[robot.kind_index];
  const double margin = robot.kind->radius + 0.08;
  for (const Rect& block : known_blocks(ctx, robot, target_block))
    map.block_rect(block, margin);
  // The target where it lies: the push poses are still worked out from its true pose (issue 18),
  // and the map must agree with them.
  if (target_block >= 0) {
    const b2AABB box =
        ctx.physics.blocks[static_cast<std::size_t>(target_block)]->GetFixtureList()->GetAABB(0);
    const b2Vec2 c = box.GetCenter();
    const b2Vec2 e = box.GetExtents();
    map.block_rect(Rect{{c.x, c.y}, {e.x, e.y}}, margin);
  }
  // Crashed robots stand still where they died: obstacles, where the robot believes they lie.
  for (RobotId id : robot.crashes.crashed_robots())
    map.block_disc(robot.crashes.where(id), robot_radius(ctx, id) + margin);
  // Robots standing at their poses (partners waiting at the block): planned around, passing
  // close, since they will not give way.
  for (const Vec2 at : standing)
    map.block_disc(at, 2.0 * robot.kind->radius + 0.02);
  if (with_robots) block_sensed_obstacles(robot, map, margin);
  return map;
}

// Keeps the latest sighting of every block the camera sees (the blob's range is to the near face:
// the centre lies half the block's smaller size further on).
void remember_sightings(const BehaviourContext& ctx, RobotRuntime& robot) {
  robot.robots_seen.clear();
  for (const Sighting& s : robot.sightings) {
    if (s.blob.channel == kRobotBlobChannel) {
      robot.robots_seen.push_back(
          estimate_position(*robot.body, *robot.kind, s.blob, robot.kind->radius));
    }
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

bool is_a_partner_or_a_body(const BehaviourContext& ctx, const RobotRuntime& robot, Vec2 at) {
  constexpr double kSame = 0.4;  // m between a sighting and a believed place to be the same robot
  // A partner may have driven on since its news was sent.
  const double per_step = robot.kind->max_wheel_speed * ctx.model.params.step_duration;  // m
  for (const coord::PartnerNews& news : robot.command.partners) {
    if (dist(at, {news.pose.x, news.pose.y}) < kSame + (news.age + 1) * per_step) return true;
  }
  for (RobotId id : robot.crashes.crashed_robots()) {
    if (dist(at, robot.crashes.where(id)) < kSame) return true;
  }
  return false;
}

bool navigate(BehaviourContext& ctx, RobotRuntime& robot, Vec2 goal, double tolerance,
              int target_block, DriveCommand& out, const std::vector<Vec2>& standing) {
  BodyPort port(ctx, robot, target_block);
  control::NavigationSelf self = self_of(robot);
  return control::navigate(robot.nav, self, port, ctx.model.behaviour, ctx.time, goal, tolerance,
                           standing, out);
}

void reset_navigation(RobotRuntime& robot) {
  control::reset_navigation(robot.nav);
}

DriveCommand keep_clear(BehaviourContext& ctx, RobotRuntime& robot) {
  BodyPort port(ctx, robot, -1);
  control::NavigationSelf self = self_of(robot);
  return control::keep_clear(robot.nav, self, port, ctx.model, ctx.robot_maps[robot.kind_index],
                             ctx.time);
}

}  // namespace cobuild::physics::box2d
