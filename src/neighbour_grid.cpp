#include "cobuild/sim/neighbour_grid.hpp"

#include <algorithm>
#include <cmath>

namespace cobuild::sim {
namespace {

// A cell a hair wider than the reach: robots exactly at the reach, whose coordinates' quotients
// by the cell round either way, still lie in neighbouring cells.
constexpr double kCellMargin = 1e-6;
// At most this many cells per robot (a short reach over a wide team): coarser cells, which only
// add candidates the reach test then drops.
constexpr int kCellsPerRobot = 4;

}  // namespace

// hypot's answer, which the trace pins: the squared distance settles every pair clearly inside
// or outside the reach (its rounding is some 1e-16 relative), hypot only the ones at its edge.
bool in_reach(coord::Pose2 a, coord::Pose2 b, double reach) {
  const double dx = a.x - b.x;
  const double dy = a.y - b.y;
  constexpr double kSure = 1e-9;  // relative margin of the squared test
  if (reach > 1e-100 && reach < 1e100) {
    const double squared = dx * dx + dy * dy;
    const double reach_squared = reach * reach;
    if (squared <= reach_squared * (1.0 - kSure)) return true;
    if (squared >= reach_squared * (1.0 + kSure)) return false;
  }
  return std::hypot(dx, dy) <= reach;
}

int NeighbourGrid::cell_x(double x) const {
  const double c = std::floor((x - x0_) / cell_);
  return c >= 0.0 ? static_cast<int>(std::min(c, static_cast<double>(nx_ - 1))) : 0;
}

int NeighbourGrid::cell_y(double y) const {
  const double c = std::floor((y - y0_) / cell_);
  return c >= 0.0 ? static_cast<int>(std::min(c, static_cast<double>(ny_ - 1))) : 0;
}

void NeighbourGrid::build(std::span<const coord::Pose2> poses, double reach) {
  poses_.assign(poses.begin(), poses.end());
  reach_ = reach;
  double x1 = 0.0, y1 = 0.0;
  x0_ = y0_ = 0.0;
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    const coord::Pose2& p = poses_[i];
    x0_ = i == 0 ? p.x : std::min(x0_, p.x);
    y0_ = i == 0 ? p.y : std::min(y0_, p.y);
    x1 = i == 0 ? p.x : std::max(x1, p.x);
    y1 = i == 0 ? p.y : std::max(y1, p.y);
  }
  const double most_cells = std::max(1.0, static_cast<double>(kCellsPerRobot * poses_.size()));
  cell_ = reach * (1.0 + kCellMargin);
  const auto cells_along = [&](double extent) {
    return std::isfinite(extent) ? std::floor(extent / cell_) + 1.0 : 1.0;
  };
  while (cells_along(x1 - x0_) * cells_along(y1 - y0_) > most_cells)
    cell_ *= 2.0;
  nx_ = static_cast<int>(cells_along(x1 - x0_));
  ny_ = static_cast<int>(cells_along(y1 - y0_));
  // Counting sort by cell, in id order: each cell's robots ascending.
  start_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) + 1, 0);
  cell_of_.resize(poses_.size());
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    cell_of_[i] = cell_y(poses_[i].y) * nx_ + cell_x(poses_[i].x);
    ++start_[static_cast<std::size_t>(cell_of_[i]) + 1];
  }
  for (std::size_t c = 1; c < start_.size(); ++c)
    start_[c] += start_[c - 1];
  ids_.resize(poses_.size());
  next_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < poses_.size(); ++i)
    ids_[static_cast<std::size_t>(next_[static_cast<std::size_t>(cell_of_[i])]++)] =
        static_cast<coord::RobotId>(i);
}

void NeighbourGrid::within(coord::RobotId centre, std::vector<coord::RobotId>& out) const {
  out.clear();
  const coord::Pose2& at = poses_[static_cast<std::size_t>(centre)];
  const int cx = cell_of_[static_cast<std::size_t>(centre)] % nx_;
  const int cy = cell_of_[static_cast<std::size_t>(centre)] / nx_;
  for (int y = std::max(0, cy - 1); y <= std::min(ny_ - 1, cy + 1); ++y) {
    const int row = y * nx_;
    const int first = start_[static_cast<std::size_t>(row + std::max(0, cx - 1))];
    const int last = start_[static_cast<std::size_t>(row + std::min(nx_ - 1, cx + 1)) + 1];
    for (int k = first; k < last; ++k) {
      const coord::RobotId id = ids_[static_cast<std::size_t>(k)];
      if (in_reach(at, poses_[static_cast<std::size_t>(id)], reach_)) out.push_back(id);
    }
  }
  std::sort(out.begin(), out.end());
}

}  // namespace cobuild::sim
