// What the kinematic backend cannot simulate, refused before the first step.
#include <cmath>
#include <stdexcept>
#include <string>

#include "kinematic/kinematic_body.hpp"

namespace cobuild::physics::kinematic {

void validate_kinematic_world(const WorldModel& world, const coord::Mission& mission) {
  for (std::size_t i = 0; i < world.robots.size(); ++i) {
    if (world.robots[i].id != static_cast<RobotId>(i)) {
      throw std::invalid_argument("kinematic backend: robots[" + std::to_string(i) +
                                  "].id must be " + std::to_string(i));
    }
  }
  for (std::size_t i = 0; i < world.objects.size(); ++i) {
    const ObjectSpec& object = world.objects[i];
    if (object.id != static_cast<ObjectId>(i)) {
      throw std::invalid_argument("kinematic backend: objects[" + std::to_string(i) +
                                  "].id must be " + std::to_string(i));
    }
    if (object.kind < 0 || object.kind >= static_cast<int>(world.block_kinds.size())) {
      throw std::invalid_argument("kinematic backend: object " + object.name +
                                  " names an unknown block kind " + std::to_string(object.kind));
    }
    if (object.site < 0 || object.site >= static_cast<int>(world.sites.size())) {
      throw std::invalid_argument("kinematic backend: object " + object.name + " names site " +
                                  std::to_string(object.site) + ", which the world does not have");
    }
    if (object.slot < 0 || object.slot >= static_cast<int>(site_of(world, object).slots.size())) {
      throw std::invalid_argument("kinematic backend: object " + object.name + " names slot " +
                                  std::to_string(object.slot) + ", which its site does not have");
    }
  }
  for (const coord::Task& task : mission.tasks) {
    if (task.object < 0 || task.object >= static_cast<int>(world.objects.size())) {
      throw std::invalid_argument("kinematic backend: task " + task.name +
                                  " names an unknown object " + std::to_string(task.object));
    }
  }
  if (!(world.params.robot_speed > 0.0) || !(world.params.push_speed > 0.0) ||
      !(world.params.step_duration > 0.0) || !(world.params.sensor_range > 0.0)) {
    throw std::invalid_argument(
        "kinematic backend: robot_speed, push_speed, step_duration and sensor_range must be > 0");
  }
  if (!(world.params.block_search_time >= 0.0) || !std::isfinite(world.params.block_search_time)) {
    throw std::invalid_argument("kinematic backend: block_search_time must be finite and >= 0");
  }
}

}  // namespace cobuild::physics::kinematic
