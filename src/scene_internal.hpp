#pragma once
// Internal to the scene loader: limits, shared readers and the mission section.
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cobuild/coord/agent.hpp"
#include "cobuild/coord/mission.hpp"
#include "cobuild/physics/world_model.hpp"
#include "cobuild/sim/faults.hpp"
#include "cobuild/sim/radio.hpp"
#include "scene_toml.hpp"

namespace cobuild::sim::scene_detail {

// Explicit limits: sizes beyond these are errors, never silent truncation or runaway runs.
// Teams of a thousand robots and more: the objects, slots and tasks (a find and a push per
// object) of such a team's missions fit with room to spare.
inline constexpr int kMaxRobots = 1024;
inline constexpr int kMaxRobotKinds = 16;
inline constexpr int kMaxTasks = 8192;
inline constexpr int kMaxObjects = 4096;
inline constexpr int kMaxObstacles = 4096;
inline constexpr int kMaxSlots = 4096;
inline constexpr int kMaxCapabilities = 1024;
inline constexpr std::size_t kMaxCapabilityNameLength = 64;
inline constexpr int kMaxSteps = 100000;
inline constexpr int kMaxSubsteps = 10000;       // physics sub-steps per coordination step
inline constexpr double kMaxArenaSide = 1000.0;  // m
inline constexpr int kMaxSonarTransducers = 64;
inline constexpr int kMaxRaysPerCone = 32;
inline constexpr int kMaxImageWidth = 8192;             // px
inline constexpr double kStepMultipleTolerance = 1e-9;  // s
inline constexpr std::size_t kMaxFileBytes = 4u << 20;
inline constexpr int kMaxSites = 1024;
inline constexpr double kGeometryTolerance = 1e-9;  // m

// Float-safe ranges of the physical fields: Box2D computes in 32-bit floats (a mass of 1e39 is
// infinite there, a radius of 1e-20 gives a zero inertia, a ray of zero length or a step of 1e38 s
// fails its assertions), so every physical value stays within a few orders of magnitude of a
// real robot's and far inside a float's range.
inline constexpr double kMinSize = 1e-3;            // m: radii, wheel bases, half extents, ranges
inline constexpr double kMinMass = 1e-3;            // kg
inline constexpr double kMaxMass = 1e6;             // kg
inline constexpr double kMaxForce = 1e7;            // N
inline constexpr double kMaxSpeed = 100.0;          // m/s
inline constexpr double kMinDuration = 1e-4;        // s: step_duration, physics_dt
inline constexpr double kMaxStepDuration = 3600.0;  // s
inline constexpr double kMaxPhysicsDt = 1.0;        // s
inline constexpr double kMaxFriction = 100.0;       // friction coefficient
inline constexpr double kMaxSearchTime = 1e6;       // s
inline constexpr double kMaxCost = 1e9;             // the agents' bid costs and weights

inline Bounds size_bounds() {
  return Bounds::closed(kMinSize, kMaxArenaSide);
}
inline Bounds distance_bounds() {
  return Bounds::closed(0.0, kMaxArenaSide);
}
inline Bounds mass_bounds() {
  return Bounds::closed(kMinMass, kMaxMass);
}
inline Bounds force_bounds() {
  return Bounds::open_closed(0.0, kMaxForce);
}
inline Bounds speed_bounds() {
  return Bounds::open_closed(0.0, kMaxSpeed);
}

// An angle (rad) of any finite size: kept as written up to kMaxAngleAsWritten, beyond it taken
// into [-pi, pi] at once (a heading of 1e9 rad is the same heading as its remainder, and in
// Box2D's floats it would have lost all precision: 64 rad between neighbours; the behaviours'
// angle arithmetic would spin through it 2 pi at a time).
inline constexpr double kMaxAngleAsWritten = 1000.0;  // rad
double wrapped_angle(double angle);

// Geometry of the arena's rectangles (axis-aligned) and discs, and their wording in errors.
std::string format_vec(coord::Vec2 v);
bool rect_inside(const physics::Rect& inner, const physics::Rect& outer);
bool point_inside(coord::Vec2 p, const physics::Rect& rect);
// Interiors overlap (touching edges is fine: walls are built from touching rectangles).
bool rects_overlap(const physics::Rect& a, const physics::Rect& b);
bool disc_overlaps_rect(coord::Vec2 center, double radius, const physics::Rect& rect);
physics::Rect arena_rect(const physics::WorldModel& world);
std::string arena_text(const physics::WorldModel& world);
std::string rect_text(const physics::Rect& rect);
physics::Rect read_rect(const Table& table);
[[noreturn]] void fail_too_many(const Table& top, const toml::array& array,
                                const std::string& field, std::string_view noun_plural, int limit);
// A name of a capability or a block kind: 1-64 letters, digits, '_' or '-'.
bool valid_scene_name(std::string_view name);

// [block_kind.NAME] tables, [site] or [[site]] with their slots, and the [[object]] array.
void read_block_kinds(const Table& top, physics::WorldModel& world);
void read_sites(const Table& top, physics::WorldModel& world);
void read_objects(const Table& top, physics::WorldModel& world);

// Every object's block can rest in its slot within tolerance and be pushed there on the known map
// (tables: the [[object]] tables by id); every push's robots fit behind a face of its block
// (tables: the [[task]] tables by id).
void reject_unreachable_slots(const physics::WorldModel& world, const std::vector<Table>& tables);
void reject_crowded_pushes(const coord::Mission& mission, const physics::WorldModel& world,
                           std::span<const coord::RobotSpec> team,
                           const std::vector<Table>& tables);

// An array of tables `[[key]]` whose elements carry dense ids 0..n-1 in any order, with at most
// `limit` elements. Returns the element tables indexed by id; each table's path is its position
// in the file ("robot[2]"). An absent array gives an empty vector.
std::vector<Table> read_dense_entries(const Table& parent, std::string_view key,
                                      std::string_view noun_plural, int limit,
                                      std::initializer_list<std::string_view> known_keys);

// The scene's capability declaration: the top-level `capabilities = [...]`, or the paper's four
// when the scene has none.
struct CapabilityNames {
  std::vector<std::string> names;  // Capability{i} is names[i]
  bool declared = false;           // false: the paper's four, implied
};
CapabilityNames read_capability_names(const Table& top);

// An array of capability names ("blob_finder", ...), each declared and listed once.
coord::CapabilitySet read_capabilities(const Table& table, std::string_view key,
                                       const CapabilityNames& declaration);

// Line and field of element `index` of the array `key` in `table`.
int element_line(const Table& table, std::string_view key, std::size_t index);
std::string element_field(const Table& table, std::string_view key, std::size_t index);

// The [[task]] array: reads and validates the mission against the world and the team.
coord::Mission read_mission(const Table& top, const physics::WorldModel& world,
                            std::span<const coord::RobotSpec> team,
                            const CapabilityNames& capabilities);

// The [radio] table: the loss model and the medium's impairments.
void read_radio(const Table& top, RadioParams& params);

// The [faults] table: the crash schedule of a team of `robots`.
void read_faults(const Table& top, int robots, FaultParams& params);

// The [agent] table: coord::AgentParams, its robust options in [agent.robust].
void read_agent(const Table& top, coord::AgentParams& params);
void read_behaviour(const Table& top, physics::BehaviourParams& params);

}  // namespace cobuild::sim::scene_detail
