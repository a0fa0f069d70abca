#pragma once
// The robots within radio reach of one another, found through a uniform grid (docs/radio.md,
// range_limited): a cell a side of at least the reach, so everything within reach of a robot
// lies in its cell or the eight around it, and a query costs in proportion to the robots
// there, not to the team.
#include <span>
#include <vector>

#include "cobuild/coord/types.hpp"

namespace cobuild::sim {

// Whether `b` is within `reach` (m) of `a`: the one test the grid and a search of every robot
// share, so both find the same robots.
bool in_reach(coord::Pose2 a, coord::Pose2 b, double reach);

class NeighbourGrid {
 public:
  // Indexes `poses` (by robot id) for queries of `reach` (m, > 0). Reuses its storage.
  void build(std::span<const coord::Pose2> poses, double reach);
  // The ids within reach of robot `centre` (itself included), ascending, into `out`.
  void within(coord::RobotId centre, std::vector<coord::RobotId>& out) const;

 private:
  int cell_x(double x) const;
  int cell_y(double y) const;

  std::vector<coord::Pose2> poses_;
  double reach_ = 0.0;  // m
  double cell_ = 0.0;   // m, a cell's side
  double x0_ = 0.0;     // m, the lowest x and y of any robot
  double y0_ = 0.0;     // m
  int nx_ = 1;
  int ny_ = 1;
  std::vector<int> start_;           // per cell: where its robots start in ids_ (and one past)
  std::vector<coord::RobotId> ids_;  // the robots by cell, ascending within each
  std::vector<int> cell_of_;         // per robot: its cell
  std::vector<int> next_;            // build's fill position per cell
};

}  // namespace cobuild::sim
