#pragma once
// Whether an object's block can reach its slot within the site's tolerance at all: checked on the
// known map (arena and obstacles; other blocks and robots move, so they do not count) by the scene
// loader, whose errors name the reason.
#include "cobuild/physics/world_model.hpp"

namespace cobuild::physics {

enum class SlotReachProblem : std::uint8_t {
  none,
  leaves_arena,       // at the slot's pose the block sticks out of the arena
  overlaps_obstacle,  // at the slot's pose the block overlaps an obstacle
  outside_site,       // at the slot's pose the block sticks out of the site's area
  no_route,           // no way on the map wide enough for the block from its region to the slot
};

struct SlotReach {
  SlotReachProblem problem = SlotReachProblem::none;
  int obstacle = -1;  // overlaps_obstacle: its index
};

// The block of `object` at its slot's pose (position, angle) and on its way there from the
// centre of its start region. The route is planned on a grid (cells of at most 10 cm, coarser in
// arenas of more than 500 cells a side) with walls grown by the block's smaller half size less
// a cell: a gap the block might squeeze through, turned, is never counted as closed.
SlotReach check_slot_reach(const WorldModel& world, const ObjectSpec& object);

// k robots of `radius` pushing side by side, 2 radius apart, all with their centres on the face:
// (k - 1) 2 radius <= the block's longest face (2 max half extent). The outer robots may stand
// out past the face's ends by up to a radius each: that radius either side is the rule's margin.
bool pushers_fit_a_face(Vec2 half_extent, int robots, double radius);

}  // namespace cobuild::physics
