#pragma once
// Building the Box2D world from a WorldModel: arena walls, obstacles, ground friction, robots,
// blocks. Internal to the box2d backend (no public header includes Box2D).
#include <box2d/box2d.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "cobuild/physics/world_model.hpp"

namespace cobuild::physics::box2d {

inline constexpr double kGravity = 9.81;  // m/s^2, for ground friction forces only (top-down world)

enum class BodyTag : std::uint8_t { none = 0, wall = 1, obstacle = 2, robot = 3, block = 4 };

struct BodyRef {
  BodyTag tag = BodyTag::none;
  int index = -1;  // robot id or object id
};

// Kept in b2BodyUserData::pointer so ray casts know what they hit.
BodyRef body_ref(b2Body* body);

struct RobotBody {
  b2Body* body = nullptr;  // rolls against its wheels' rolling resistance (a friction joint)
  b2Body* axle = nullptr;  // once crashed: the unpowered wheels' axle (fit_unpowered_wheels)
};

struct PhysicsWorld {
  std::unique_ptr<b2World> world;
  b2Body* ground = nullptr;
  std::vector<RobotBody> robots;  // robot id order
  std::vector<b2Body*> blocks;    // object id order
};

// Rolling resistance of a robot's wheels: a small Coulomb-like drag through its friction joint.
inline constexpr double kRollingResistance = 0.02;  // coefficient (force / weight)
// Surface friction of touching bodies (Box2D mixes two as the geometric mean). Kept low: a pusher
// must slide along a block's face to shift its grip without dragging the block sideways.
inline constexpr double kBumperFriction = 0.3;
inline constexpr double kSurfaceFriction = 0.3;

// Start positions of the blocks: uniform inside each object's region, drawn from
// derive_seed(seed, Stream::world), rejecting overlaps with earlier blocks, robots and obstacles.
// Throws std::runtime_error naming the object when its region has no room.
std::vector<Vec2> draw_block_starts(const WorldModel& model, std::uint64_t seed);

PhysicsWorld build_world(const WorldModel& model, const std::vector<Vec2>& block_starts);

// A crashed robot's wheels, as Coulomb friction the constraint solver holds exactly (no creep
// under a push weaker than the limit): the body rides on an axle body through a prismatic joint
// along its heading whose motor, held at zero speed, gives way at the gearboxes' back-drive
// force (2 backdrive_force); the axle holds to the ground through a friction joint that gives
// way at the tyres' sideways grip (lateral_grip) and at the wheels' back-drive torque for turning
// on the spot. Pushed along its heading it rolls, sideways it skids, and it turns more easily
// than it skids.
void fit_unpowered_wheels(PhysicsWorld& pw, RobotId id, const RobotKind& kind);

// Mean distance of a uniform rectangle's points from its centre: the lever arm that turns the
// Coulomb ground force into the friction torque resisting rotation.
double mean_lever_arm(Vec2 half_extent);  // m
// Box2D's friction joint bounds force and torque separately, so with the mean lever arm a pusher
// at a corner could pivot a block it cannot slide (real Coulomb friction couples the two: the
// pivot about the far corner needs about 0.77 mu m g). The half-diagonal bounds the torque
// instead, so what k - 1 pushers cannot slide they cannot twist away either.
double pivot_lever_arm(Vec2 half_extent);  // m

// First body a ray from `from` to `to` hits, skipping `ignore`.
struct RayHit {
  bool hit = false;
  double distance = 0.0;  // m from `from`
  BodyRef what;
};
RayHit cast_ray(const b2World& world, b2Vec2 from, b2Vec2 to, const b2Body* ignore);

// cast_ray's hit when that hit is on `target`; otherwise no hit, or cast_ray's own hit elsewhere.
// Casts against `target` first, then searches the world's tree only along the ray up to it, for a
// nearer shape: a probe that misses its target, or is blocked before it, costs no full cast.
RayHit cast_ray_at(const b2World& world, b2Vec2 from, b2Vec2 to, const b2Body* ignore,
                   const b2Body& target);

// The shapes near one place, gathered by one query of the world's tree, for casting many short
// rays from there (a sonar ring): nearest() gives the distance cast_ray gives for any ray within
// the gathered square, testing only the shapes the ray's line passes near. Which body is hit may
// differ from cast_ray's when two shapes are hit at exactly the same distance, so it is for
// range sensors, not for telling bodies apart. Keeps its buffer from one gather to the next.
class NearbyShapes {
 public:
  // Every fixture whose box overlaps the square of half side `reach` (m) around `centre`, but
  // those of `ignore`.
  void gather(const b2World& world, b2Vec2 centre, float reach, const b2Body* ignore);
  // Every fixture whose box overlaps the box from `low` to `high`, but those of `ignore`.
  void gather_box(const b2World& world, b2Vec2 low, b2Vec2 high, const b2Body* ignore);
  // Until the next gather or narrow, nearest() tests only the shapes whose box (grown by the
  // margin nearest() tests boxes with) overlaps the box from `low` to `high`: for several rays
  // inside that box (a sonar cone's), the same answers with fewer tests.
  void narrow(b2Vec2 low, b2Vec2 high);
  // Nearest hit of the ray from `from` to `to` (both inside the gathered square or box, and inside
  // the box of the last narrow since the gather, if any).
  RayHit nearest(b2Vec2 from, b2Vec2 to) const;
  // Appends to `out` the bits of all nearest() reads of the shapes it tests (each fixture, its
  // body's transform and its geometry): while that is unchanged, so are nearest()'s distances.
  // False when a shape is neither a circle nor a polygon (such a state matches nothing).
  bool state_of_narrowed(std::vector<std::uint32_t>& out) const;
  // Whether state_of_narrowed() would give `state` now (without making it).
  bool narrowed_state_is(const std::vector<std::uint32_t>& state) const;

 private:
  struct Shape {
    b2Fixture* fixture = nullptr;
    int child = 0;
    b2Vec2 centre;  // m, of its bounding box
    b2Vec2 half;    // m, the box's half extents
  };
  std::vector<b2Fixture*> found_;
  std::vector<Shape> shapes_;
  std::vector<Shape> narrowed_;  // the shapes nearest() tests, in gathering order
};

inline b2Vec2 to_b2(Vec2 v) {
  return b2Vec2(static_cast<float>(v.x), static_cast<float>(v.y));
}
inline Vec2 from_b2(b2Vec2 v) {
  return Vec2{v.x, v.y};
}

}  // namespace cobuild::physics::box2d
