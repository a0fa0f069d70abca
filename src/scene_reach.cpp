// Loader checks that a mission can be carried out physically: every object's block can come to
// rest in its slot (clear of walls, inside its site, with a way there on the known map), and every
// push's robots fit side by side behind a face of its block.
#include <algorithm>
#include <cmath>
#include <limits>

#include "cobuild/physics/slot_reach.hpp"
#include "scene_internal.hpp"

namespace cobuild::sim::scene_detail {

namespace {

std::string block_text(const physics::WorldModel& world, const physics::ObjectSpec& object) {
  const auto& kind = physics::kind_of(world, object);
  return "object " + std::to_string(object.id) + "'s block (kind '" + kind.name + "', " +
         format_number(2 * kind.half_extent.x) + " m x " + format_number(2 * kind.half_extent.y) +
         " m)";
}

std::string slot_text(const physics::WorldModel& world, const physics::ObjectSpec& object) {
  const auto& slot = physics::slot_of(world, object);
  std::string text = "slot " + std::to_string(object.slot) + " of site " +
                     std::to_string(object.site) + " (" + format_vec(slot.position);
  if (slot.angle != 0.0) text += ", angle " + format_number(slot.angle) + " rad";
  return text + ")";
}

}  // namespace

void reject_unreachable_slots(const physics::WorldModel& world, const std::vector<Table>& tables) {
  for (const physics::ObjectSpec& object : world.objects) {
    const physics::SlotReach reach = physics::check_slot_reach(world, object);
    if (reach.problem == physics::SlotReachProblem::none) continue;
    const Table& table = tables[static_cast<std::size_t>(object.id)];
    const std::string at = block_text(world, object) + " at " + slot_text(world, object);
    const std::string never = ": it can never rest in its slot within tolerance";
    switch (reach.problem) {
      case physics::SlotReachProblem::leaves_arena:
        table.fail("slot", at + " sticks out of " + arena_text(world) + never);
      case physics::SlotReachProblem::overlaps_obstacle:
        table.fail("slot",
                   at + " overlaps obstacle[" + std::to_string(reach.obstacle) + "] (" +
                       rect_text(world.obstacles[static_cast<std::size_t>(reach.obstacle)]) + ")" +
                       never);
      case physics::SlotReachProblem::outside_site:
        table.fail("slot", at + " sticks out of its site's area" + never);
      case physics::SlotReachProblem::no_route:
        table.fail("slot",
                   block_text(world, object) + " cannot be pushed from its region (centre " +
                       format_vec(object.region.center) + ") to " + slot_text(world, object) +
                       ": the walls leave no way wide enough for it on the known map");
      case physics::SlotReachProblem::none:
        break;
    }
  }
}

void reject_crowded_pushes(const coord::Mission& mission, const physics::WorldModel& world,
                           std::span<const coord::RobotSpec> team,
                           const std::vector<Table>& tables) {
  for (const coord::Task& task : mission.tasks) {
    if (task.kind != coord::TaskKind::push) continue;
    // The coalition may be made of the smallest robots able to push.
    double radius = std::numeric_limits<double>::infinity();
    for (const coord::RobotSpec& robot : team) {
      if (!robot.caps.covers(task.required_caps)) continue;
      const auto& placement = world.robots[static_cast<std::size_t>(robot.id)];
      radius = std::min(radius, world.robot_kinds[static_cast<std::size_t>(placement.kind)].radius);
    }
    if (!std::isfinite(radius)) continue;  // no robot can: reported as infeasible already
    const auto& object = world.objects[static_cast<std::size_t>(task.object)];
    const auto& half = physics::kind_of(world, object).half_extent;
    if (physics::pushers_fit_a_face(half, task.required_robots, radius)) continue;
    tables[static_cast<std::size_t>(task.id)].fail(
        "robots", std::to_string(task.required_robots) + " robots of radius " +
                      format_number(radius) +
                      " m side by side, 2 radius apart with their centres " +
                      "on one face, need a face of at least " +
                      format_number((task.required_robots - 1) * 2 * radius) + " m; " +
                      block_text(world, object) + " has no face that long");
  }
}

}  // namespace cobuild::sim::scene_detail
