#pragma once
// Bid / cost calculation of the paper's section III.E: "the energy constraint for the task and the
// current situations of the robots are considered and a task exchange cost is added".
#include "cobuild/coord/agent.hpp"
#include "cobuild/coord/body.hpp"

namespace cobuild::coord {

// cost = reach_weight * reach + work_weight * work        (energy to reach and do the task)
//      + (is_current_task ? 0 : exchange_cost)             (task exchange cost)
//      + (locked_elsewhere ? busy_cost : 0)                (current situation: committed to a
//                                                           coalition of another task)
//      + soft_wait_cost * open_soft_deps                   (expected waiting: soft dependencies
//                                                           not completed in the robot's model)
// Infeasible estimates have no cost (callers skip them). Cost units are metre-equivalents.
inline double task_cost(const AgentParams& params, const TaskEstimate& estimate,
                        bool is_current_task, bool locked_elsewhere, int open_soft_deps = 0) {
  double cost = params.reach_weight * estimate.reach + params.work_weight * estimate.work;
  if (!is_current_task) cost += params.exchange_cost;
  if (locked_elsewhere) cost += params.busy_cost;
  cost += params.soft_wait_cost * open_soft_deps;
  return cost;
}

}  // namespace cobuild::coord
