#pragma once
// The kinematic push's geometry and bookkeeping: where a pusher stands behind its block, how the
// block turns into its slot's orientation on the way, and the progress each push made in a step.
#include <vector>

#include "cobuild/physics/backend.hpp"
#include "cobuild/physics/world_model.hpp"
#include "kinematic/kinematic_body.hpp"

namespace cobuild::physics::kinematic {

// The push pose of coalition rank `rank` of `size` for a block of `half` (m) at `block_position`
// pushed towards `slot`: behind the block on the slot's far side, at its larger half size plus
// the robot's `radius`, the ranks spread sideways by one robot diameter.
Vec2 push_pose(Vec2 slot, Vec2 block_position, Vec2 half, double radius, int rank, int size);

// Turns `block`, moving `travel` m of the `gap` m left to `slot`, so that it has the slot's
// orientation (modulo its symmetry) by the time it is within `tolerance` of the slot.
void turn_toward_slot(Block& block, const SlotSpec& slot, double tolerance, double gap,
                      double travel);

// Books `pushers` as having moved `task`'s block this step (each once, in id order).
void record_progress(std::vector<PushProgress>& progress, coord::TaskId task,
                     const std::vector<RobotId>& pushers);

}  // namespace cobuild::physics::kinematic
