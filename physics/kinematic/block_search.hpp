#pragma once
// How a kinematic robot covers ground: the find's coverage sweep of an object's search area, and
// the local spiral search for a block that was not where it was believed to be.
#include <vector>

#include "kinematic/kinematic_body.hpp"

namespace cobuild::physics::kinematic {

// Boustrophedon lanes along x, spaced so every point of the area is within sensor range.
std::vector<Vec2> coverage_sweep(const Rect& region, double sensor_range);

// The k-th corner of the search spiral: eight per turn, the radius growing by one lane spacing
// per turn, so every point near the centre comes within sensor range.
Vec2 spiral_point(Vec2 centre, int k, double sensor_range);

struct SearchLimits {
  double sensor_range = 0.0;  // m
  double drive_limit = 0.0;   // m of driving per search before the body reports stuck
};

// Begins a search around `believed`, where the block proved not to be. Around the centre of one
// of its own spent searches (within half a lane spacing), the spiral goes on from the corner that
// one reached.
void begin_block_search(Body& body, ObjectId object, Vec2 believed, double sensor_range);

// Ends the search in progress (the block seen, a new belief or a new task).
void end_block_search(Body& body);

// The body has seen the object: its spent searches for it are no guide any more.
void forget_spent_searches(Body& body, ObjectId object);

// Follows the spiral with `budget` m of driving until the block is in sight or the search's
// driving limit is spent; then reports stuck and stays put. Adds what it drives to `driven` (m).
void search_for_block(Body& body, ObjectId object, const Block& block, double budget,
                      const SearchLimits& limits, double& driven);

}  // namespace cobuild::physics::kinematic
