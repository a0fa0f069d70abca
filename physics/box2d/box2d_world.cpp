#include "box2d/box2d_world.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "cobuild/coord/random.hpp"

namespace cobuild::physics::box2d {
namespace {

std::uintptr_t encode(BodyTag tag, int index) {
  return (static_cast<std::uintptr_t>(tag) << 24) | static_cast<std::uintptr_t>(index + 1);
}

b2Body* add_static_box(b2World& world, const Rect& rect, BodyTag tag, int index) {
  b2BodyDef def;
  def.type = b2_staticBody;
  def.position = to_b2(rect.center);
  def.userData.pointer = encode(tag, index);
  b2Body* body = world.CreateBody(&def);
  b2PolygonShape shape;
  shape.SetAsBox(static_cast<float>(rect.half_extent.x), static_cast<float>(rect.half_extent.y));
  b2FixtureDef fixture;
  fixture.shape = &shape;
  fixture.friction = static_cast<float>(kSurfaceFriction);
  body->CreateFixture(&fixture);
  return body;
}

b2FrictionJoint* add_ground_friction(b2World& world, b2Body* ground, b2Body* body, double force,
                                     double torque) {
  b2FrictionJointDef def;
  def.Initialize(ground, body, body->GetWorldCenter());
  def.maxForce = static_cast<float>(force);
  def.maxTorque = static_cast<float>(torque);
  return static_cast<b2FrictionJoint*>(world.CreateJoint(&def));
}

bool overlaps_rect(Vec2 p, double radius, const Rect& r) {
  const double dx = std::max(0.0, std::abs(p.x - r.center.x) - r.half_extent.x);
  const double dy = std::max(0.0, std::abs(p.y - r.center.y) - r.half_extent.y);
  return dx * dx + dy * dy < radius * radius;
}

}  // namespace

void fit_unpowered_wheels(PhysicsWorld& pw, RobotId id, const RobotKind& kind) {
  RobotBody& robot = pw.robots[static_cast<std::size_t>(id)];
  if (robot.axle != nullptr) return;
  b2Body* body = robot.body;
  b2BodyDef axle_def;
  axle_def.type = b2_dynamicBody;
  axle_def.position = body->GetPosition();
  axle_def.angle = body->GetAngle();
  b2Body* axle = pw.world->CreateBody(&axle_def);  // no fixture: it touches nothing
  b2MassData mass;
  mass.mass = static_cast<float>(0.1 * kind.mass);  // the wheels and axle, a tenth of the robot
  mass.center = b2Vec2(0.0f, 0.0f);
  mass.I = static_cast<float>(0.1 * kind.mass * kind.wheel_base * kind.wheel_base / 4.0);
  axle->SetMassData(&mass);

  b2PrismaticJointDef roll;
  roll.Initialize(axle, body, body->GetWorldCenter(), body->GetWorldVector(b2Vec2(1.0f, 0.0f)));
  roll.enableMotor = true;
  roll.motorSpeed = 0.0f;
  roll.maxMotorForce = static_cast<float>(2.0 * kind.backdrive_force);
  pw.world->CreateJoint(&roll);

  b2FrictionJointDef skid;
  skid.Initialize(pw.ground, axle, axle->GetWorldCenter());
  skid.maxForce = static_cast<float>(kind.lateral_grip);
  // Turning on the spot back-drives the two wheels in opposite senses at half the wheel base.
  skid.maxTorque = static_cast<float>(kind.backdrive_force * kind.wheel_base);
  pw.world->CreateJoint(&skid);
  robot.axle = axle;
}

double pivot_lever_arm(Vec2 half_extent) {
  return std::hypot(half_extent.x, half_extent.y);
}

BodyRef body_ref(b2Body* body) {
  const std::uintptr_t data = body->GetUserData().pointer;
  if (data == 0) return {};
  return BodyRef{static_cast<BodyTag>(data >> 24), static_cast<int>(data & 0xFFFFFF) - 1};
}

double mean_lever_arm(Vec2 half_extent) {
  // Midpoint rule on a 16 x 16 grid: exact enough for a friction torque bound.
  constexpr int n = 16;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double x = (2.0 * (i + 0.5) / n - 1.0) * half_extent.x;
      const double y = (2.0 * (j + 0.5) / n - 1.0) * half_extent.y;
      sum += std::sqrt(x * x + y * y);
    }
  }
  return sum / (n * n);
}

std::vector<Vec2> draw_block_starts(const WorldModel& model, std::uint64_t seed) {
  coord::Rng rng(coord::derive_seed(seed, coord::Stream::world));
  std::vector<Vec2> starts;
  constexpr double kClearance = 0.3;  // m, free gap kept around a block so robots can get behind it
  constexpr int kAttempts = 500;
  for (const ObjectSpec& object : model.objects) {
    const Vec2 h = turned_half_extent(kind_of(model, object).half_extent, object.angle);
    // The region holds the block's centre (the scene loader checks that the region grown by
    // the block's size is clear); a free gap around earlier blocks is preferred, not required.
    const Rect& region = object.region;
    bool placed = false;
    for (int attempt = 0; attempt < kAttempts && !placed; ++attempt) {
      const double clearance = attempt < kAttempts / 2 ? kClearance : 0.0;
      const Vec2 p{rng.uniform(region.center.x - region.half_extent.x,
                               region.center.x + region.half_extent.x),
                   rng.uniform(region.center.y - region.half_extent.y,
                               region.center.y + region.half_extent.y)};
      bool ok = p.x - h.x >= 0.0 && p.y - h.y >= 0.0 && p.x + h.x <= model.width &&
                p.y + h.y <= model.height;
      const Rect footprint{p, h};
      for (std::size_t i = 0; ok && i < starts.size(); ++i) {
        const ObjectSpec& earlier = model.objects[i];
        const Vec2 other = turned_half_extent(kind_of(model, earlier).half_extent, earlier.angle);
        ok = std::abs(p.x - starts[i].x) > h.x + other.x + clearance ||
             std::abs(p.y - starts[i].y) > h.y + other.y + clearance;
      }
      for (const RobotPlacement& robot : model.robots) {
        const double r = model.robot_kinds[robot.kind].radius;
        ok = ok && !overlaps_rect(Vec2{robot.start.x, robot.start.y}, r + clearance, footprint);
      }
      for (const Rect& obstacle : model.obstacles) {
        ok = ok && (std::abs(p.x - obstacle.center.x) > h.x + obstacle.half_extent.x ||
                    std::abs(p.y - obstacle.center.y) > h.y + obstacle.half_extent.y);
      }
      if (ok) {
        starts.push_back(p);
        placed = true;
      }
    }
    if (!placed) {
      throw std::runtime_error("objects." + object.name +
                               ".region: no room for the block (region too small or covered by "
                               "obstacles, robots, the site or other blocks)");
    }
  }
  return starts;
}

PhysicsWorld build_world(const WorldModel& model, const std::vector<Vec2>& block_starts) {
  PhysicsWorld pw;
  pw.world = std::make_unique<b2World>(b2Vec2(0.0f, 0.0f));
  b2World& world = *pw.world;
  b2BodyDef ground_def;
  pw.ground = world.CreateBody(&ground_def);

  constexpr double kWall = 0.5;  // m, wall thickness outside the arena
  const double w = model.width;
  const double h = model.height;
  add_static_box(world, Rect{{w / 2, -kWall / 2}, {w / 2 + kWall, kWall / 2}}, BodyTag::wall, 0);
  add_static_box(world, Rect{{w / 2, h + kWall / 2}, {w / 2 + kWall, kWall / 2}}, BodyTag::wall, 1);
  add_static_box(world, Rect{{-kWall / 2, h / 2}, {kWall / 2, h / 2}}, BodyTag::wall, 2);
  add_static_box(world, Rect{{w + kWall / 2, h / 2}, {kWall / 2, h / 2}}, BodyTag::wall, 3);
  for (std::size_t i = 0; i < model.obstacles.size(); ++i) {
    add_static_box(world, model.obstacles[i], BodyTag::obstacle, static_cast<int>(i));
  }

  for (const RobotPlacement& placement : model.robots) {
    const RobotKind& kind = model.robot_kinds[placement.kind];
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position =
        b2Vec2(static_cast<float>(placement.start.x), static_cast<float>(placement.start.y));
    def.angle = static_cast<float>(placement.start.theta);
    def.userData.pointer = encode(BodyTag::robot, placement.id);
    b2Body* body = world.CreateBody(&def);
    b2CircleShape shape;
    shape.m_radius = static_cast<float>(kind.radius);
    b2FixtureDef fixture;
    fixture.shape = &shape;
    fixture.density =
        static_cast<float>(kind.mass / (std::numbers::pi * kind.radius * kind.radius));
    fixture.friction = static_cast<float>(kBumperFriction);
    body->CreateFixture(&fixture);
    const double rolling = kRollingResistance * kind.mass * kGravity;
    RobotBody robot;
    robot.body = body;
    add_ground_friction(world, pw.ground, body, rolling, rolling * kind.radius * 0.5);
    pw.robots.push_back(robot);
  }

  for (std::size_t i = 0; i < model.objects.size(); ++i) {
    const BlockKindSpec& kind = kind_of(model, model.objects[i]);
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position = to_b2(block_starts[i]);
    def.angle = static_cast<float>(model.objects[i].angle);
    def.userData.pointer = encode(BodyTag::block, static_cast<int>(i));
    b2Body* body = world.CreateBody(&def);
    b2PolygonShape shape;
    shape.SetAsBox(static_cast<float>(kind.half_extent.x), static_cast<float>(kind.half_extent.y));
    b2FixtureDef fixture;
    fixture.shape = &shape;
    fixture.density =
        static_cast<float>(kind.mass / (4.0 * kind.half_extent.x * kind.half_extent.y));
    fixture.friction = static_cast<float>(kSurfaceFriction);
    body->CreateFixture(&fixture);
    // Coulomb ground friction: force mu m g, torque mu m g times the pivot lever arm.
    const double force = kind.friction * kind.mass * kGravity;
    add_ground_friction(world, pw.ground, body, force, force * pivot_lever_arm(kind.half_extent));
    pw.blocks.push_back(body);
  }
  return pw;
}

namespace {
class ClosestRay final : public b2RayCastCallback {
 public:
  explicit ClosestRay(const b2Body* ignore) : ignore_(ignore) {}
  float ReportFixture(b2Fixture* fixture, const b2Vec2&, const b2Vec2&, float fraction) override {
    if (fixture->GetBody() == ignore_) return -1.0f;  // filter: continue as if not there
    body_ = fixture->GetBody();
    fraction_ = fraction;
    return fraction;  // clip the ray to find the closest hit
  }
  b2Body* body_ = nullptr;
  float fraction_ = 1.0f;

 private:
  const b2Body* ignore_;
};
}  // namespace

RayHit cast_ray(const b2World& world, b2Vec2 from, b2Vec2 to, const b2Body* ignore) {
  ClosestRay callback(ignore);
  world.RayCast(&callback, from, to);
  RayHit hit;
  if (callback.body_ == nullptr) return hit;
  hit.hit = true;
  hit.distance =
      static_cast<double>(callback.fraction_) * static_cast<double>((to - from).Length());
  hit.what = body_ref(callback.body_);
  return hit;
}

namespace {
// Looks for a shape other than `ignore`'s and `target`'s that the ray hits at or before the
// fraction `limit`, the target's: blocked when one is strictly nearer; a tie at the limit leaves
// the world's ray cast to decide, by its tree order, which body is hit first.
class NearerThanTarget {
 public:
  NearerThanTarget(const b2BroadPhase& broad_phase, const b2Body* ignore, const b2Body& target,
                   float limit)
      : broad_phase_(broad_phase), ignore_(ignore), target_(target), limit_(limit) {}
  float RayCastCallback(const b2RayCastInput& input, int32 proxy_id) {
    const auto* proxy = static_cast<const b2FixtureProxy*>(broad_phase_.GetUserData(proxy_id));
    const b2Body* body = proxy->fixture->GetBody();
    if (body == ignore_ || body == &target_) return input.maxFraction;
    b2RayCastOutput output;
    if (!proxy->fixture->RayCast(&output, input, proxy->childIndex)) return input.maxFraction;
    if (output.fraction < limit_) {
      blocked = true;
      return 0.0f;  // ends the search
    }
    tie = true;
    return input.maxFraction;
  }
  bool blocked = false;
  bool tie = false;

 private:
  const b2BroadPhase& broad_phase_;
  const b2Body* ignore_;
  const b2Body& target_;
  float limit_;
};
}  // namespace

RayHit cast_ray_at(const b2World& world, b2Vec2 from, b2Vec2 to, const b2Body* ignore,
                   const b2Body& target) {
  // The shapes' fractions do not depend on how far the ray is clipped, so the target's own is the
  // one the world's ray cast would report for it.
  b2RayCastInput input;
  input.p1 = from;
  input.p2 = to;
  input.maxFraction = 1.0f;
  bool reached = false;
  float fraction = 1.0f;
  for (const b2Fixture* fixture = target.GetFixtureList(); fixture != nullptr;
       fixture = fixture->GetNext()) {
    for (int child = 0; child < fixture->GetShape()->GetChildCount(); ++child) {
      b2RayCastOutput output;
      if (!fixture->RayCast(&output, input, child)) continue;
      if (!reached || output.fraction < fraction) fraction = output.fraction;
      reached = true;
    }
  }
  if (!reached || &target == ignore) return RayHit{};
  const b2BroadPhase& broad_phase = world.GetContactManager().m_broadPhase;
  NearerThanTarget nearer(broad_phase, ignore, target, fraction);
  input.maxFraction = fraction;
  broad_phase.RayCast(&nearer, input);
  if (nearer.blocked) return RayHit{};
  if (nearer.tie) return cast_ray(world, from, to, ignore);
  RayHit hit;
  hit.hit = true;
  hit.distance = static_cast<double>(fraction) * static_cast<double>((to - from).Length());
  hit.what = body_ref(const_cast<b2Body*>(&target));
  return hit;
}

namespace {
class GatherShapes final : public b2QueryCallback {
 public:
  GatherShapes(const b2Body* ignore, std::vector<b2Fixture*>& out) : ignore_(ignore), out_(out) {}
  bool ReportFixture(b2Fixture* fixture) override {
    if (fixture->GetBody() != ignore_) out_.push_back(fixture);
    return true;
  }

 private:
  const b2Body* ignore_;
  std::vector<b2Fixture*>& out_;
};
}  // namespace

void NearbyShapes::gather(const b2World& world, b2Vec2 centre, float reach, const b2Body* ignore) {
  gather_box(world, centre - b2Vec2(reach, reach), centre + b2Vec2(reach, reach), ignore);
}

void NearbyShapes::gather_box(const b2World& world, b2Vec2 low, b2Vec2 high, const b2Body* ignore) {
  found_.clear();
  GatherShapes callback(ignore, found_);
  b2AABB box;
  box.lowerBound = low;
  box.upperBound = high;
  world.QueryAABB(&callback, box);
  shapes_.clear();
  // (A fixture of several children, a chain, comes once per child overlapping: its children are
  // then tested more than once, which costs time, not correctness. The world has none.)
  for (b2Fixture* fixture : found_) {
    const b2Shape& shape = *fixture->GetShape();
    const b2Transform& xf = fixture->GetBody()->GetTransform();
    for (int child = 0; child < shape.GetChildCount(); ++child) {
      b2AABB bounds;
      shape.ComputeAABB(&bounds, xf, child);
      shapes_.push_back(Shape{fixture, child, bounds.GetCenter(), bounds.GetExtents()});
    }
  }
  narrowed_ = shapes_;
}

namespace {
// A shape whose bounding box (grown by the margin) a segment's box misses cannot be hit: the
// tests of the world's tree walk, on the shape's own box instead of the tree's fattened one, and
// the margin far more than the shapes' ray casts' rounding, so no shape the world's ray cast
// would hit is skipped.
constexpr float kShapeMargin = 0.01f;  // m
}  // namespace

void NearbyShapes::narrow(b2Vec2 low, b2Vec2 high) {
  narrowed_.clear();
  for (const Shape& shape : shapes_) {
    const b2Vec2 half = shape.half + b2Vec2(kShapeMargin, kShapeMargin);
    if (low.x > shape.centre.x + half.x || high.x < shape.centre.x - half.x ||
        low.y > shape.centre.y + half.y || high.y < shape.centre.y - half.y) {
      continue;
    }
    narrowed_.push_back(shape);
  }
}

RayHit NearbyShapes::nearest(b2Vec2 from, b2Vec2 to) const {
  // (A shape narrow() left out has a box the segment's box misses: the first test below would
  // skip it too.)
  const b2Vec2 d = to - from;
  const float length = d.Length();
  const b2Vec2 u = length > 0.0f ? (1.0f / length) * d : b2Vec2(1.0f, 0.0f);
  const b2Vec2 normal = b2Cross(1.0f, u);
  const b2Vec2 abs_normal = b2Abs(normal);
  const b2Vec2 low = b2Min(from, to);
  const b2Vec2 high = b2Max(from, to);
  b2RayCastInput input;
  input.p1 = from;
  input.p2 = to;
  input.maxFraction = 1.0f;
  b2Fixture* best = nullptr;
  for (const Shape& shape : narrowed_) {
    const b2Vec2 half = shape.half + b2Vec2(kShapeMargin, kShapeMargin);
    if (low.x > shape.centre.x + half.x || high.x < shape.centre.x - half.x ||
        low.y > shape.centre.y + half.y || high.y < shape.centre.y - half.y) {
      continue;
    }
    if (std::abs(b2Dot(normal, from - shape.centre)) > b2Dot(abs_normal, half)) continue;
    b2RayCastOutput output;
    if (!shape.fixture->RayCast(&output, input, shape.child)) continue;
    if (best == nullptr || output.fraction < input.maxFraction) {
      best = shape.fixture;
      input.maxFraction = output.fraction;  // as the world's ray cast clips to its closest hit
    }
  }
  RayHit hit;
  if (best == nullptr) return hit;
  hit.hit = true;
  hit.distance = static_cast<double>(input.maxFraction) * static_cast<double>(length);
  hit.what = body_ref(best->GetBody());
  return hit;
}

namespace {
// The bits nearest() reads of one shape (its fixture, its body's transform, its geometry) into
// `out`, of room for kMaxShapeBits: how many, or 0 for a shape neither a circle nor a polygon.
constexpr std::size_t kMaxShapeBits = 12 + 4 * b2_maxPolygonVertices;
std::size_t shape_bits(const b2Fixture& fixture, int child, std::uint32_t* out) {
  std::size_t n = 0;
  const auto put = [&](float value) { out[n++] = std::bit_cast<std::uint32_t>(value); };
  const auto put_point = [&](b2Vec2 p) {
    put(p.x);
    put(p.y);
  };
  const auto address = static_cast<std::uint64_t>(reinterpret_cast<std::uintptr_t>(&fixture));
  out[n++] = static_cast<std::uint32_t>(address);
  out[n++] = static_cast<std::uint32_t>(address >> 32);
  out[n++] = static_cast<std::uint32_t>(child);
  const b2Transform& xf = fixture.GetBody()->GetTransform();
  put_point(xf.p);
  put(xf.q.s);
  put(xf.q.c);
  const b2Shape& geometry = *fixture.GetShape();
  out[n++] = static_cast<std::uint32_t>(geometry.GetType());
  put(geometry.m_radius);
  if (geometry.GetType() == b2Shape::e_circle) {
    put_point(static_cast<const b2CircleShape&>(geometry).m_p);
    return n;
  }
  if (geometry.GetType() != b2Shape::e_polygon) return 0;
  const auto& polygon = static_cast<const b2PolygonShape&>(geometry);
  out[n++] = static_cast<std::uint32_t>(polygon.m_count);
  for (int i = 0; i < polygon.m_count; ++i) {
    put_point(polygon.m_vertices[i]);
    put_point(polygon.m_normals[i]);
  }
  return n;
}
}  // namespace

bool NearbyShapes::state_of_narrowed(std::vector<std::uint32_t>& out) const {
  for (const Shape& shape : narrowed_) {
    const std::size_t at = out.size();
    out.resize(at + kMaxShapeBits);
    const std::size_t n = shape_bits(*shape.fixture, shape.child, out.data() + at);
    out.resize(at + n);
    if (n == 0) return false;
  }
  return true;
}

bool NearbyShapes::narrowed_state_is(const std::vector<std::uint32_t>& state) const {
  std::array<std::uint32_t, kMaxShapeBits> bits;
  std::size_t at = 0;
  for (const Shape& shape : narrowed_) {
    const std::size_t n = shape_bits(*shape.fixture, shape.child, bits.data());
    if (n == 0 || state.size() - at < n) return false;
    if (!std::equal(bits.begin(), bits.begin() + static_cast<std::ptrdiff_t>(n),
                    state.begin() + static_cast<std::ptrdiff_t>(at))) {
      return false;
    }
    at += n;
  }
  return at == state.size();
}

}  // namespace cobuild::physics::box2d

// Box2D 2.4.1 times every step, island and solver phase with gettimeofday for its b2Profile,
// which cobuild never reads. The library calls its timer through its PLT, so these definitions
// take the place of its own: a world step makes no clock calls (the profile reads zero).
b2Timer::b2Timer() : m_start_sec(0), m_start_usec(0) {}
void b2Timer::Reset() {}
float b2Timer::GetMilliseconds() const {
  return 0.0f;
}
