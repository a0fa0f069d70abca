#pragma once
// The immutable description of a world: arena, obstacles, robots and their kinds, blocks and the
// construction site. Filled by the scene loader, read by every backend and by the renderer.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cobuild/coord/types.hpp"
#include "cobuild/physics/behaviour_params.hpp"

namespace cobuild::physics {

using coord::CapabilitySet;
using coord::ObjectId;
using coord::Pose2;
using coord::RobotId;
using coord::Vec2;

// Capability names the backends give a physical meaning (documented in scenes/construction.toml);
// each backend resolves them to the mission's capability indices once, at construction. Every
// other name, the paper's sonar, prod_ac and prod_b included, is a pure task requirement.
// "blob_finder": a camera. The kinematic backend reports sightings of blocks (within
// sensor_range) only to robots with it; the renderer draws its field of view only for them.
inline constexpr std::string_view kBlobFinderCapability = "blob_finder";

// Axis-aligned rectangle.
struct Rect {
  Vec2 center;       // m
  Vec2 half_extent;  // m
};

struct SonarSpec {
  int transducers = 16;  // ring of Pioneer-like sonars
  double cone = 0.26;    // rad, full cone width of one transducer
  int rays_per_cone = 3;
  double min_range = 0.1;      // m
  double max_range = 5.0;      // m
  double noise_stddev = 0.02;  // m
  double dropout = 0.02;       // probability a reading reads max_range
};

struct BlobFinderSpec {
  double field_of_view = 1.05;  // rad, full horizontal angle
  double max_range = 6.0;       // m
  int image_width = 320;        // px
  double noise_px = 1.0;        // px, stddev of blob column noise
  double range_noise = 0.05;    // m, stddev
};

struct RobotKind {
  std::string name;
  double radius = 0.25;           // m, body footprint radius (Pioneer 3-DX ~0.25)
  double mass = 9.0;              // kg
  double wheel_base = 0.33;       // m
  double max_wheel_speed = 0.6;   // m/s
  double max_wheel_force = 40.0;  // N per wheel
  double lateral_grip = 60.0;     // N, max sideways force before the wheels slip
  // Force that back-drives an unpowered wheel through its gearbox: a crashed robot rolls along
  // its heading against this, while its tyres still grip sideways up to lateral_grip.
  double backdrive_force = 8.0;  // N per wheel
  SonarSpec sonar;
  BlobFinderSpec camera;
};

struct RobotPlacement {
  RobotId id = coord::kNone;
  int kind = 0;  // index into WorldModel::robot_kinds
  CapabilitySet caps;
  Pose2 start;
};

// Block kinds are scene data: any number (up to kMaxBlockKinds), named, each with its size,
// mass, friction, the robots it needs, the colour it is drawn in and the blob channel a camera
// reports it on. Robots have a blob channel of their own, above every block kind's.
inline constexpr int kMaxBlockKinds = 256;
inline constexpr int kMaxBlobChannel = kMaxBlockKinds - 1;  // block kinds: channels 0..this
inline constexpr int kRobotBlobChannel = kMaxBlockKinds;

struct Rgb {
  std::uint8_t r = 128;
  std::uint8_t g = 128;
  std::uint8_t b = 128;
  bool operator==(const Rgb&) const = default;
};

struct BlockKindSpec {
  Vec2 half_extent{0.3, 0.3};  // m
  double mass = 10.0;          // kg
  double friction = 0.5;       // ground friction coefficient
  int robots_needed = 1;       // robots the kind is dimensioned for (checked in tests)
  std::string name = "A";
  Rgb color{255, 255, 255};
  int channel = 0;  // blob channel, distinct per kind, in [0, kMaxBlobChannel]
};

// The colour of a kind the scene gives none: the paper's A white, B gray, C black; any other name
// a colour of a fixed palette picked by the kind's index.
Rgb default_block_color(std::string_view name, int index);
// The paper's three kinds A, B, C (indices and channels 0, 1, 2), default sizes: for tests and
// hand-built worlds.
std::vector<BlockKindSpec> paper_block_kinds();
// Index of the block kind a camera reports on `channel`; -1 when none.
int block_kind_of_channel(const std::vector<BlockKindSpec>& kinds, int channel);

struct ObjectSpec {
  ObjectId id = coord::kNone;
  std::string name;
  int kind = 0;  // index into WorldModel::block_kinds
  Rect region;   // start position drawn per seed inside; also the search area of its find task
  int slot = 0;  // index into the slots of its site
  int site = 0;  // index into WorldModel::sites
  double angle = 0.0;  // rad, the block's orientation at its start
};

struct SlotSpec {
  Vec2 position;       // m, where the block's centre rests when placed
  int order = 0;       // construction order within its site (the mission's push order)
  double angle = 0.0;  // rad, the block's orientation when placed
  // Unit direction the block moves in along its last run into the slot; {0, 0}: the backend
  // chooses (box2d: along the site's axis with the shortest free run out).
  Vec2 entry{0.0, 0.0};
};

struct SiteSpec {
  Rect area;  // centre and half extent in the site's own frame (turned by `angle`)
  std::vector<SlotSpec> slots;
  double tolerance = 0.25;  // m, a block within this of its slot counts as placed
  double angle = 0.0;       // rad, the area's orientation
  // rad, the most a placed block's orientation may differ from its slot's, modulo the block's
  // symmetry (a quarter turn for a square block, a half turn otherwise). The default pi/4 only
  // asks a long block to lie along its slot rather than across it.
  double angle_tolerance = 0.7853981633974483;
};

// Geometry of sites and slots, shared by the loader, the backends, the checker and the renderer.
Vec2 rotate(Vec2 v, double angle);
// Half extent of the axis-aligned box around a box of `half_extent` turned by `angle`.
Vec2 turned_half_extent(Vec2 half_extent, double angle);
// `p` lies inside the site's (turned) area grown by `grow` on every side.
bool site_contains(const SiteSpec& site, Vec2 p, double grow = 0.0);
// The smallest turn (rad, signed) that brings a block of `half_extent` at `block_angle` onto
// `slot_angle`, modulo the block's symmetry.
double slot_angle_error(Vec2 half_extent, double block_angle, double slot_angle);
// A block of `half_extent` at `pose` lies in `slot` of `site`: within the site's tolerance of the
// slot's position and its angle tolerance of the slot's orientation.
bool pose_in_slot(const SiteSpec& site, const SlotSpec& slot, Vec2 half_extent, Pose2 pose);

struct WorldParams {
  double step_duration = 1.0;      // s, one coordination step
  double physics_dt = 1.0 / 60.0;  // s, box2d sub-step
  // kinematic backend
  double robot_speed = 0.5;   // m/s
  double push_speed = 0.25;   // m/s, a block pushed by its full coalition
  double sensor_range = 1.5;  // m, find: object revealed within this range while searching
  // A push that reaches a wrong believed block position spirals around it for this long
  // before reporting stuck; 0: stuck at once.
  double block_search_time = 20.0;  // s
};

struct WorldModel {
  double width = 20.0;   // m, arena spans [0, width] x [0, height]
  double height = 20.0;  // m
  std::vector<Rect> obstacles;
  std::vector<RobotKind> robot_kinds;
  std::vector<RobotPlacement> robots;  // robots[i].id == i
  std::vector<BlockKindSpec> block_kinds;
  std::vector<ObjectSpec> objects;  // objects[i].id == i
  std::vector<SiteSpec> sites;
  WorldParams params;
  BehaviourParams behaviour;  // the box2d robots' controller tuning
};

// An object's block kind, site and slot (the loader checks the indices).
const BlockKindSpec& kind_of(const WorldModel& world, const ObjectSpec& object);
const SiteSpec& site_of(const WorldModel& world, const ObjectSpec& object);
const SlotSpec& slot_of(const WorldModel& world, const ObjectSpec& object);
// `p` lies in some site's area grown by `grow`.
bool in_any_site(const WorldModel& world, Vec2 p, double grow = 0.0);

}  // namespace cobuild::physics
