#pragma once
// Occupancy grid of the known map (arena walls and obstacles, plus what a caller adds) inflated by
// a body's radius, with A* paths and Dijkstra distance fields on it. A map may have a path style:
// paths that keep clear of blocked cells where there is room (the middle of a door, wide of a
// wall's end), paying for the detour, and paths of legs along the grid's axes that pay for each
// turn (a pushed box goes where its face points: each turn is a re-grip).
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "cobuild/physics/world_model.hpp"

namespace cobuild::physics::box2d {

struct PathStyle {
  double clearance = 0.0;         // m from blocked cells a path keeps where it can (0: none)
  double clearance_weight = 0.0;  // extra cost per metre of a step with no clearance at all
  double turn_cost = 0.0;         // m-equivalent of a turn: > 0 plans axis-aligned legs
};

class GrowingField;

class GridMap {
 public:
  // Cells closer than `inflation` to a wall or obstacle are blocked.
  GridMap(const WorldModel& model, double resolution, double inflation);

  void block_rect(const Rect& rect, double inflation);
  void block_disc(Vec2 centre, double radius);

  bool free_at(Vec2 p) const;
  double resolution() const { return resolution_; }
  double inflation() const { return inflation_; }  // m, the walls' and obstacles' margin
  // Paths keep style.clearance from blocked cells where they can: each metre of a step with
  // `shortfall` m less clearance than that costs 1 + weight * shortfall / clearance metres. With
  // a turn cost they are axis-aligned legs, fewest turns first. The default style: shortest
  // 8-connected paths however close they pass, shortened by line of sight.
  void set_path_style(const PathStyle& style) { style_ = style; }
  double turn_cost() const { return style_.turn_cost; }
  const PathStyle& path_style() const { return style_; }
  // Per cell: the distance (m) from its centre to the nearest blocked cell's (0 in a blocked
  // cell), by an 8-neighbour chamfer.
  std::vector<float> clearance_field() const;
  // A* path (8-connected, no corner cutting), shortened by line-of-sight; the first point is
  // `from`, the last `to`. A start inside a blocked cell snaps to the nearest free cell; a goal
  // inside one is reached by a last straight leg from the free cell nearest it.
  std::optional<std::vector<Vec2>> plan(Vec2 from, Vec2 to) const;
  // Whether a body at `p` can be driven along the unit axis `heading` (a pusher fits behind it).
  using CanDrive = std::function<bool(Vec2 p, Vec2 heading)>;
  // The same along axis-aligned legs (whatever the map's style): `from`, the corners, `to`; each
  // cell of a leg one where `can_drive` (if given) allows the leg's heading.
  std::optional<std::vector<Vec2>> plan_legs(Vec2 from, Vec2 to,
                                             const CanDrive& can_drive = nullptr) const;
  // Path lengths to `target` from every cell (negative: unreachable): a GrowingField grown to
  // the whole map.
  std::vector<float> distance_field(Vec2 target) const;
  // Path length from `from` looked up in a field made by distance_field (negative: unreachable).
  double field_length(const std::vector<float>& field, Vec2 from) const;
  // The cell field_length reads for `from`: its own, or the free cell nearest it (-1: none). For
  // many fields read from one place: field_length(field, from) is field_at(field, free_cell(from)).
  int free_cell(Vec2 from) const;
  static double field_at(const std::vector<float>& field, int cell) {
    return cell < 0 ? -1.0 : field[static_cast<std::size_t>(cell)];
  }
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
  // Shortens an A* cell path by line of sight, each jump keeping the clearance its cells had
  // (up to the preferred one) when a clearance is preferred.
  std::vector<Vec2> shorten(const std::vector<Vec2>& cells, const std::vector<float>& clearance,
                            const std::vector<int>& cell_of) const;
  bool line_clear(Vec2 a, Vec2 b, const std::vector<float>& clearance, float need) const;
  // What a step from cell `c` to cell `n` of `length` m costs in this style.
  float step_cost(const std::vector<float>& clearance, int c, int n, float length) const;
  // The path's two ends: `from` for the start cell's centre if free, `to` for the goal's (or a
  // last leg to it if blocked).
  void attach_ends(std::vector<Vec2>& cells, std::vector<int>& cell_of, Vec2 from, Vec2 to) const;

  friend class GrowingField;
  // Per cell, bit k set when for_each_step takes the step along kDx[k], kDy[k] from it: made on
  // the first distance field and dropped when a cell is blocked.
  const std::vector<std::uint8_t>& steps() const;

  double resolution_;
  double inflation_;
  PathStyle style_;
  int nx_;
  int ny_;
  std::vector<char> blocked_;
  mutable std::vector<std::uint8_t> steps_;  // see steps(); empty until needed
};

// The distance field of a map to one target, searched outwards only as far as it is read: length
// gives what distance_field(target) holds for `from`, settling cells (Dijkstra, in distance order)
// until that one's is final. Cells beyond the farthest read are neither searched nor touched in
// memory, so fields read near their targets cost only the neighbourhood. The map must outlive it
// and stay as it is.
class GrowingField {
 public:
  GrowingField(const GridMap& map, Vec2 target);
  double length(Vec2 from);  // m, negative: unreachable
  // The same from the cell GridMap::free_cell gave for `from` (-1: none), for one place read in
  // many fields.
  double length_at(int cell);  // m, negative: unreachable
  // Searches the whole map: the field as distance_field returns it.
  std::vector<float> finish();

 private:
  struct Free {
    void operator()(std::uint32_t* p) const;
  };
  // Distances are kept as the complement of their float's bits, so that 0 (the zeroed memory of
  // a cell never reached) ranks below every distance, and nearer ranks higher.
  static std::uint32_t encode(float d);
  static float decode(std::uint32_t e);
  bool final_at(int cell) const;
  void settle_bucket();

  const GridMap* map_;
  std::size_t cells_ = 0;
  std::unique_ptr<std::uint32_t[], Free> dist_;  // zeroed memory, touched as the search grows
  static constexpr std::size_t kRing = 4;
  std::array<std::vector<std::pair<float, int>>, kRing> ring_;
  std::size_t bucket_ = 0;   // the next bucket to settle
  std::size_t pending_ = 0;  // entries in the ring
  float per_bucket_ = 1.0f;  // buckets per metre
};

}  // namespace cobuild::physics::box2d
