#pragma once
// Occupancy grid of the known map (arena walls and obstacles, plus what a caller adds) inflated by
// a body's radius, with A* paths and Dijkstra distance fields on it.
#include <optional>
#include <vector>

#include "cobuild/physics/world_model.hpp"

namespace cobuild::physics::box2d {

class GridMap {
 public:
  // Cells closer than `inflation` to a wall or obstacle are blocked.
  GridMap(const WorldModel& model, double resolution, double inflation);

  void block_rect(const Rect& rect, double inflation);
  void block_disc(Vec2 centre, double radius);

  bool free_at(Vec2 p) const;
  double resolution() const { return resolution_; }
  // A* path (8-connected, no corner cutting), shortened by line-of-sight; the first point is
  // `from`, the last `to`. A start inside a blocked cell snaps to the nearest free cell; a goal
  // inside one is reached by a last straight leg from the free cell nearest it.
  std::optional<std::vector<Vec2>> plan(Vec2 from, Vec2 to) const;
  // Path lengths to `target` from every cell (negative: unreachable).
  std::vector<float> distance_field(Vec2 target) const;
  // Path length from `from` looked up in a field made by distance_field (negative: unreachable).
  double field_length(const std::vector<float>& field, Vec2 from) const;
  // True when the straight segment crosses only free cells.
  bool line_free(Vec2 a, Vec2 b) const;

 private:
  int index(int x, int y) const { return y * nx_ + x; }
  int cell_x(double x) const;
  int cell_y(double y) const;
  Vec2 cell_centre(int i) const;
  int nearest_free(int start) const;
  // Calls step(n, length) for each free 8-neighbour n of cell `c` reached without cutting a
  // blocked corner, `length` (m) the step's.
  template <typename Step>
  void for_each_step(int c, Step step) const;

  double resolution_;
  int nx_;
  int ny_;
  std::vector<char> blocked_;
};

}  // namespace cobuild::physics::box2d
