#pragma once
// The kinematic backend's bodies and blocks, and the motion both the find sweep and the local
// block search use: point robots driving straight lines.
#include <cmath>
#include <vector>

#include "cobuild/coord/body.hpp"
#include "cobuild/coord/mission.hpp"
#include "cobuild/coord/random.hpp"
#include "cobuild/physics/backend.hpp"
#include "cobuild/physics/world_model.hpp"

namespace cobuild::physics::kinematic {

inline constexpr double kArrived = 1e-6;      // m, at a waypoint or push pose
inline constexpr double kLaneOverlap = 0.75;  // lanes spaced at 2 * this * sensor range

inline double distance(Vec2 a, Vec2 b) {
  const double dx = a.x - b.x;
  const double dy = a.y - b.y;
  return std::sqrt(dx * dx + dy * dy);  // not hypot: several times faster, precise enough here
}

// A local search for a block that was not where it was believed to be: a spiral out from the
// believed position (the centre).
struct BlockSearch {
  bool active = false;     // spiralling around centre
  bool over = false;       // spiral spent without seeing the block: stuck
  Vec2 centre;             // m, the believed position that proved wrong
  int waypoint = 0;        // next corner of the spiral
  double travelled = 0.0;  // m, driven in this search
};

// Where a search of the body's own ended without the block: a later search around the same
// centre goes on from that corner of the spiral instead of driving the same turns again.
struct SpentSearch {
  ObjectId object = -1;
  Vec2 centre;       // m
  int waypoint = 0;  // the corner it had reached
};

struct Body {
  Pose2 pose;
  bool alive = true;
  CapabilitySet caps;
  std::vector<coord::TaskId> capable_tasks;  // the tasks `caps` covers, ascending
  double radius = 0.25;                      // m
  coord::TaskId task = coord::kNone;
  coord::BodyTaskState state = coord::BodyTaskState::idle;
  bool push_enabled = false;
  bool soft_deps_completed = true;  // the command's: the agent knows every soft dependency done
  int coalition_size = 0;
  int coalition_rank = 0;
  std::vector<coord::ObjectSighting> known;  // from the last command
  std::vector<int> known_first;              // by object: its first sighting in `known`, -1 none
  // find progress
  std::size_t waypoint = 0;
  bool reversed = false;
  bool found = false;
  Vec2 estimate;  // m
  // push progress
  bool at_block = false;
  BlockSearch search;
  std::vector<SpentSearch> spent_searches;
  coord::Rng sensors;
};

struct Block {
  Vec2 position;       // m
  double angle = 0.0;  // rad
  Vec2 half_extent;    // m
  bool placed = false;
};

inline Vec2 position_of(const Body& body) {
  return {body.pose.x, body.pose.y};
}

// Moves the body toward `target` by at most `budget` m, facing its way; returns the distance
// driven (m).
inline double move_toward(Body& body, Vec2 target, double budget) {
  const double dx = target.x - body.pose.x;
  const double dy = target.y - body.pose.y;
  const double gap = std::sqrt(dx * dx + dy * dy);
  if (gap <= kArrived) return 0.0;
  const double travel = std::min(gap, budget);
  body.pose.theta = std::atan2(dy, dx);
  if (travel >= gap) {
    body.pose.x = target.x;
    body.pose.y = target.y;
  } else {
    body.pose.x += dx / gap * travel;
    body.pose.y += dy / gap * travel;
  }
  return travel;
}

// Throws std::invalid_argument naming what the kinematic backend cannot simulate.
void validate_kinematic_world(const WorldModel& world, const coord::Mission& mission);

// The world at `time` (kinematic_snapshot.cpp): each body and block as it is, a block found once
// its find is done.
WorldSnapshot snapshot_of(double time, const std::vector<Body>& bodies,
                          const std::vector<Block>& blocks, const coord::Mission& mission,
                          const std::vector<bool>& find_done);
// Between two snapshots of the same world, `alpha` of the way from `a` to `b` (poses mixed
// linearly, headings and everything else as in `b`), stamped `time`.
WorldSnapshot interpolate(const WorldSnapshot& a, const WorldSnapshot& b, double alpha,
                          double time);

}  // namespace cobuild::physics::kinematic
