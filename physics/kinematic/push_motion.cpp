#include "kinematic/push_motion.hpp"

#include <algorithm>
#include <cmath>

namespace cobuild::physics::kinematic {

Vec2 push_pose(Vec2 slot, Vec2 block_position, Vec2 half, double radius, int rank, int size) {
  double dx = slot.x - block_position.x;
  double dy = slot.y - block_position.y;
  const double norm = std::sqrt(dx * dx + dy * dy);
  if (norm > 1e-9) {
    dx /= norm;
    dy /= norm;
  } else {
    dx = 1.0;
    dy = 0.0;
  }
  const double back = std::max(half.x, half.y) + radius;
  const double side = 2.0 * radius * (rank - 0.5 * (size - 1));
  return {block_position.x - dx * back - dy * side, block_position.y - dy * back + dx * side};
}

void turn_toward_slot(Block& block, const SlotSpec& slot, double tolerance, double gap,
                      double travel) {
  const double error = slot_angle_error(block.half_extent, block.angle, slot.angle);
  if (error == 0.0) return;
  const double left = gap - tolerance;
  block.angle += left <= travel ? error : error * travel / left;
}

void record_progress(std::vector<PushProgress>& progress, coord::TaskId task,
                     const std::vector<RobotId>& pushers) {
  for (PushProgress& p : progress) {
    if (p.task != task) continue;
    for (RobotId id : pushers) {
      if (std::find(p.pushers.begin(), p.pushers.end(), id) == p.pushers.end())
        p.pushers.push_back(id);
    }
    std::sort(p.pushers.begin(), p.pushers.end());
    return;
  }
  progress.push_back({task, pushers});
}

}  // namespace cobuild::physics::kinematic
