#pragma once
// The immutable description of a world: arena, obstacles, robots and their kinds, blocks and the
// construction site. Filled by the scene loader, read by every backend and by the renderer.
#include <string>
#include <string_view>
#include <vector>

#include "cobuild/coord/types.hpp"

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

enum class BlockKind : std::uint8_t { A, B, C };
inline constexpr int kBlockKindCount = 3;
std::string_view block_kind_name(BlockKind kind);

struct BlockKindSpec {
  Vec2 half_extent{0.3, 0.3};  // m
  double mass = 10.0;          // kg
  double friction = 0.5;       // ground friction coefficient
  int robots_needed = 1;       // robots the kind is dimensioned for (checked in tests)
};

struct ObjectSpec {
  ObjectId id = coord::kNone;
  std::string name;
  BlockKind kind = BlockKind::A;
  Rect region;   // start position drawn per seed inside; also the search area of its find task
  int slot = 0;  // index into SiteSpec::slots
};

struct SlotSpec {
  Vec2 position;  // m, where the block's centre rests when placed
  int order = 0;  // construction order (the mission's push order)
};

struct SiteSpec {
  Rect area;
  std::vector<SlotSpec> slots;
  double tolerance = 0.25;  // m, a block within this of its slot counts as placed
};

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
  BlockKindSpec block_kinds[kBlockKindCount];
  std::vector<ObjectSpec> objects;  // objects[i].id == i
  SiteSpec site;
  WorldParams params;
};

}  // namespace cobuild::physics
