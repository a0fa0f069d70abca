#pragma once
// The construction site: when a block counts as placed, the route a block is pushed along into
// its slot, and the task cost estimates the body reports.
#include <box2d/box2d.h>

#include <cmath>
#include <map>
#include <vector>

#include "box2d/control/formation.hpp"
#include "box2d/control/grid_planner.hpp"
#include "cobuild/coord/body.hpp"
#include "cobuild/coord/mission.hpp"
#include "cobuild/physics/world_model.hpp"

namespace cobuild::physics::box2d {

// A block (of `half_extent`) rests (below this speed) in `slot` of `site`: within the site's
// tolerances of the slot's position and orientation.
inline constexpr double kRestingSpeed = 0.05;  // m/s
bool resting_in_slot(const b2Body& block, Vec2 half_extent, const SiteSpec& site,
                     const SlotSpec& slot);
// Whether a block stays built into `slot` after a step: one that was placed (`was_placed`) stays
// so while it is within the slot's tolerances, moving or not (a bump that leaves it in its slot
// does not unbuild the structure, nor make its placement count twice); any other must come to
// rest there.
bool placed_in_slot(const b2Body& block, Vec2 half_extent, const SiteSpec& site,
                    const SlotSpec& slot, bool was_placed);

// Free space a block of `kind` may be pushed through (walls and obstacles inflated by its size).
GridMap block_map(const WorldModel& model, const BlockKindSpec& kind);

struct BlockRoute {
  std::vector<Vec2> points;  // from the block's start to the slot; the last is the slot
  bool valid = false;
};
// Blocks enter their slot straight along the slot's entry direction, or when it has none along an
// axis of the (turned) site, the one with the shortest free run out of it, starting this far
// outside the site. Returns the unit direction out of the slot (against the entry).
inline constexpr double kEntryRunUp = 2.5;  // m
Vec2 slot_entry_direction(const GridMap& map, const SiteSpec& site, const SlotSpec& slot);
// How far the straight run in along the unit `axis` reaches out from `slot`: to the site's edge,
// then kEntryRunUp beyond it.
double entry_run(const SiteSpec& site, Vec2 slot, Vec2 axis);

// The route of a block (of `half_extent`) from `from` into `slot`: axis-aligned legs clear of
// walls, obstacles and the `others` blocks (its sides kBlockClearance from theirs), ending
// straight along the slot's entry lane; an A* path to the lane when no such legs are clear.
// `pusher_map` (walls grown by a pusher's radius) checks that pushers fit behind the block, and
// a leg is pushed on a face all the `pushers` fit on side by side; only when no route has such
// legs alone, and there are no `bodies`, legs in `formation`'s staggered rows (each costing
// formation.staggered_leg_cost).
// `bodies` (crashed robots) are kept kBodyClearance clear of the block's sides on every leg, the
// straight run in included, unless the block moves away from one. The `unshovable` ones (bodies
// too, the coalition cannot move them) must not stand where one of the `pushers` side by side
// behind the block takes its place when a leg starts. When the block has to go around a body on
// its entry lane, it may rejoin the lane nearer the site (a metre of run-up at least). A block
// within its run in and up to kRunInSlack to one side of the lane goes straight in; a straight
// run in keeps from the other blocks only what the slot itself leaves, less 5 cm. With bodies
// there is no A* fallback (it knows no bodies): no legs, no route. The fallback's straight run to
// the lane may push through a loose block, never through one in the site.
inline constexpr double kBlockClearance = 0.6;  // m between a routed block's sides and another's
inline constexpr double kBodyClearance = 0.6;   // m between a routed block's sides and a body's
inline constexpr double kRunInSlack = 0.3;      // m off its lane a block still goes straight in
// m behind a block's face a pusher needs to stand, waiting to push (its fallback routes)
inline constexpr double kPusherRoom = 0.35;
BlockRoute plan_block_route(const GridMap& map, const SiteSpec& site, Vec2 from,
                            const SlotSpec& slot, const std::vector<Rect>& others,
                            const GridMap& pusher_map, Vec2 half_extent, double pusher_radius,
                            const std::vector<Rect>& bodies = {}, int pushers = 1,
                            const std::vector<Rect>& unshovable = {},
                            const FormationParams& formation = {});

// The block (of `half_extent`) comes within `margin` of `body` somewhere along `route`.
bool route_passes_near(const std::vector<Vec2>& route, Vec2 half_extent, double margin,
                       const Rect& body);
// A crashed robot (of `radius`) moved from `then` to `now` lies in the block's swath along
// `route` and did not before: the route no longer keeps clear of it.
bool body_moved_onto_route(const std::vector<Vec2>& route, Vec2 half_extent, Vec2 then, Vec2 now,
                           double radius);

// Within this of a corner the block counts as having reached it.
inline constexpr double kCornerReach = 0.1;  // m
// Point `lookahead` past the projection of `p` on leg `segment` of the route, not beyond the
// leg's end; `segment` advances at corners.
Vec2 segment_carrot(const std::vector<Vec2>& route, int& segment, Vec2 p, double lookahead);

// Point on the polyline `lookahead` metres past the projection of `p` onto it.
Vec2 route_carrot(const std::vector<Vec2>& route, Vec2 p, double lookahead);

// Lazily computed, cached path-length fields for the cost estimates. Keys are grid cells, so
// lookups are in a deterministic order and bounded by the grid size.
class CostFields {
 public:
  CostFields(const WorldModel& model, double resolution);
  // Path length on the robot map of `kind` from `from` to `to` (negative: unreachable).
  double robot_path(int kind, Vec2 from, Vec2 to) {
    return robot_path_from(kind, robot_cell(kind, from), to);
  }
  // The same from a cell of the robot map found once by robot_cell(kind, from), for the path
  // lengths from one place to many targets.
  int robot_cell(int kind, Vec2 from) const;
  double robot_path_from(int kind, int from_cell, Vec2 to);
  // Path length the block of `object` travels from `from` to its slot (negative: none).
  double block_path(const ObjectSpec& object, Vec2 from);

 private:
  static constexpr double kTargetCell = 0.5;  // m
  // Fields kept per robot kind: as many as kFieldMemory holds, at least kMinFields. A mission
  // with more targets than the cache holds recomputes a field at nearly every lookup.
  static constexpr std::size_t kMinFields = 256;
  static constexpr double kFieldMemory = 512.0 * 1024 * 1024;  // bytes per robot kind
  const WorldModel& model_;
  double resolution_;
  std::size_t max_fields_ = kMinFields;
  std::vector<GridMap> robot_maps_;
  std::vector<GridMap> block_maps_;
  // Per robot kind, by target cell. Read where the robots are, so each grows only as far out as
  // the farthest of them.
  std::vector<std::map<long, GrowingField>> robot_fields_;
  // By kind, site and slot. A block's haul is read where robots believe it is, so its field grows
  // only as far out as that.
  std::map<long, GrowingField> block_fields_;
  // Per object, the last block path asked for: robots mostly believe a block where the same
  // message told them, so most asks repeat the last one.
  struct LastBlockPath {
    Vec2 from{std::nan(""), std::nan("")};  // m (never equal to a position at first)
    double length = 0.0;                    // m
  };
  std::vector<LastBlockPath> last_block_path_;
};

// Lawnmower sweep of a rectangle with the given lane spacing (serpentine, starting at the corner
// nearest `start`).
std::vector<Vec2> sweep_waypoints(const Rect& area, double spacing, double margin, Vec2 start);
// The corner of the area (less its margin) a sweep from `start` begins at, 0..3: the sweep's
// waypoints depend on `start` through this alone.
int sweep_corner(const Rect& area, double margin, Vec2 start);
double polyline_length(const std::vector<Vec2>& points);

}  // namespace cobuild::physics::box2d
