#include "box2d/sensors.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <unordered_map>

namespace cobuild::physics::box2d {
namespace {

// Into [-pi, pi] in O(1), whatever the size of `a`.
double wrap_angle(double a) {
  if (a >= -std::numbers::pi && a <= std::numbers::pi) return a;
  return std::remainder(a, 2.0 * std::numbers::pi);
}

constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

std::vector<double> sonar_bearings(int transducers) {
  static const double front[8] = {90, 50, 30, 10, -10, -30, -50, -90};
  std::vector<double> bearings;
  if (transducers == 8 || transducers == 16) {
    for (double a : front)
      bearings.push_back(a * kDeg);
    if (transducers == 16) {
      for (double a : front)
        bearings.push_back(wrap_angle((180.0 - a) * kDeg));
    }
    return bearings;
  }
  for (int i = 0; i < transducers; ++i) {
    bearings.push_back(wrap_angle(2.0 * std::numbers::pi * i / transducers));
  }
  return bearings;
}

namespace {

// One transducer's cone: its mount on the body's rim and its rays' ends.
void cone_rays(const b2Body& body, const RobotKind& kind, double bearing, b2Vec2& mount,
               std::vector<b2Vec2>& ends) {
  const SonarSpec& spec = kind.sonar;
  const double heading = body.GetAngle() + bearing;
  const b2Vec2 centre = body.GetPosition();
  mount = centre + b2Vec2(static_cast<float>(kind.radius * std::cos(heading)),
                          static_cast<float>(kind.radius * std::sin(heading)));
  const int rays = std::max(1, spec.rays_per_cone);
  ends.clear();
  for (int i = 0; i < rays; ++i) {
    const double offset = rays == 1 ? 0.0 : spec.cone * (static_cast<double>(i) / (rays - 1) - 0.5);
    const double a = heading + offset;
    ends.push_back(mount + b2Vec2(static_cast<float>(spec.max_range * std::cos(a)),
                                  static_cast<float>(spec.max_range * std::sin(a))));
  }
}

// The nearest first hit of a cone's rays, each ray's through `cast`.
struct Echo {
  double nearest = 0.0;  // m, max_range without an echo
  bool echo = false;
};
template <typename Cast>
Echo cone_echo(const SonarSpec& spec, b2Vec2 mount, const std::vector<b2Vec2>& ends,
               const Cast& cast) {
  Echo echo{spec.max_range, false};
  for (const b2Vec2& end : ends) {
    const RayHit hit = cast(mount, end);
    if (hit.hit && hit.distance < echo.nearest) {
      echo.nearest = hit.distance;
      echo.echo = true;
    }
  }
  return echo;
}

// The reading of an echo, with the noise and dropout drawn from `rng`.
SonarReading noisy_reading(const SonarSpec& spec, double bearing, Echo echo, coord::Rng& rng) {
  SonarReading reading;
  reading.angle = bearing;
  // Draw both numbers every time so the stream's position does not depend on the scene.
  const double noise = rng.normal(0.0, spec.noise_stddev);
  const bool dropout = rng.chance(spec.dropout);
  if (!echo.echo || dropout) {
    reading.range = spec.max_range;
    reading.hit = false;
    return reading;
  }
  reading.range = std::clamp(echo.nearest + noise, spec.min_range, spec.max_range);
  reading.hit = reading.range < spec.max_range;
  return reading;
}

// The axis-aligned box around a cone's mount and its rays' ends.
struct ConeBox {
  b2Vec2 low;
  b2Vec2 high;
};
ConeBox cone_box(b2Vec2 mount, const std::vector<b2Vec2>& ends) {
  ConeBox box{mount, mount};
  for (const b2Vec2& end : ends) {
    box.low = b2Min(box.low, end);
    box.high = b2Max(box.high, end);
  }
  return box;
}

// What a body's last ring found, cone by cone. While the body stands in the same pose, a cone
// whose nearby shapes are all as they were (same fixtures, transforms and geometry) has the same
// echo: only its noise is drawn anew. Idle robots fire their ring standing still.
struct ConeMemory {
  b2Vec2 mount;
  std::vector<b2Vec2> ends;
  ConeBox box;
  bool cast = false;                  // echo and shapes are those of this pose
  std::vector<std::uint32_t> shapes;  // NearbyShapes::state_of_narrowed when it was cast
  Echo echo;
};
struct RingMemory {
  std::array<std::uint32_t, 3> pose{};  // the bits of the body's x, y and angle
  double radius = -1.0;                 // m, the kind's
  SonarSpec spec;                       // the kind's ring (the parts the cones depend on)
  std::vector<ConeMemory> cones;        // in bearing order

  bool of(const b2Body& body, const RobotKind& kind) const {
    const SonarSpec& s = kind.sonar;
    return pose == pose_bits(body) && radius == kind.radius && spec.cone == s.cone &&
           spec.rays_per_cone == s.rays_per_cone && spec.max_range == s.max_range &&
           spec.transducers == s.transducers;
  }
  static std::array<std::uint32_t, 3> pose_bits(const b2Body& body) {
    return {std::bit_cast<std::uint32_t>(body.GetPosition().x),
            std::bit_cast<std::uint32_t>(body.GetPosition().y),
            std::bit_cast<std::uint32_t>(body.GetAngle())};
  }
};

RingMemory& ring_memory(const b2Body& body) {
  static thread_local std::unordered_map<const b2Body*, RingMemory> memories;
  constexpr std::size_t kMaxMemories = 8192;  // bodies: the oldest worlds' are dropped at once
  if (memories.size() >= kMaxMemories && !memories.contains(&body)) memories.clear();
  return memories[&body];
}

}  // namespace

SonarReading read_transducer(const b2World& world, const b2Body& body, const RobotKind& kind,
                             double bearing, coord::Rng& rng) {
  // The cone's rays against the shapes one query of the world's tree finds in the cone's box
  // (grown a little), instead of one tree walk per ray: the same distances (NearbyShapes).
  static thread_local NearbyShapes nearby;
  static thread_local std::vector<b2Vec2> ends;  // kept from one cone to the next
  constexpr float kGatherMargin = 0.05f;         // m around the cone's box
  b2Vec2 mount;
  cone_rays(body, kind, bearing, mount, ends);
  const ConeBox box = cone_box(mount, ends);
  const b2Vec2 margin(kGatherMargin, kGatherMargin);
  nearby.gather_box(world, box.low - margin, box.high + margin, &body);
  const Echo echo = cone_echo(kind.sonar, mount, ends,
                              [&](b2Vec2 from, b2Vec2 to) { return nearby.nearest(from, to); });
  return noisy_reading(kind.sonar, bearing, echo, rng);
}

std::vector<SonarReading> read_front_sonar(const b2World& world, const b2Body& body,
                                           const RobotKind& kind, double max_bearing,
                                           coord::Rng& rng) {
  // The cones' rays against the shapes one query of the world's tree finds in the box around all
  // the cones, each cone's narrowed to its own box: the distances of one query per cone.
  struct Cone {
    double bearing = 0.0;  // rad
    b2Vec2 mount;
    std::vector<b2Vec2> ends;
    ConeBox box;
  };
  static thread_local std::vector<Cone> cones;  // their rays' storage kept from one call on
  static thread_local NearbyShapes nearby;
  constexpr float kGatherMargin = 0.05f;  // m around the cones' box
  std::size_t count = 0;
  ConeBox all{body.GetPosition(), body.GetPosition()};
  for (double bearing : sonar_bearings(kind.sonar.transducers)) {
    if (std::abs(bearing) > max_bearing) continue;
    if (cones.size() <= count) cones.emplace_back();
    Cone& cone = cones[count++];
    cone.bearing = bearing;
    cone_rays(body, kind, bearing, cone.mount, cone.ends);
    cone.box = cone_box(cone.mount, cone.ends);
    all.low = b2Min(all.low, cone.box.low);
    all.high = b2Max(all.high, cone.box.high);
  }
  std::vector<SonarReading> readings;
  if (count == 0) return readings;
  const b2Vec2 margin(kGatherMargin, kGatherMargin);
  nearby.gather_box(world, all.low - margin, all.high + margin, &body);
  readings.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const Cone& cone = cones[i];
    nearby.narrow(cone.box.low, cone.box.high);
    const Echo echo = cone_echo(kind.sonar, cone.mount, cone.ends,
                                [&](b2Vec2 from, b2Vec2 to) { return nearby.nearest(from, to); });
    readings.push_back(noisy_reading(kind.sonar, cone.bearing, echo, rng));
  }
  return readings;
}

std::vector<SonarReading> read_sonar(const b2World& world, const b2Body& body,
                                     const RobotKind& kind, coord::Rng& rng) {
  // The ring's rays all start on the body's rim and reach max_range beyond it: one query of the
  // world's tree gathers every shape they can hit, instead of one tree walk per ray.
  static thread_local NearbyShapes nearby;
  constexpr double kGatherMargin = 0.05;  // m beyond the rays' farthest reach
  nearby.gather(world, body.GetPosition(),
                static_cast<float>(kind.radius + kind.sonar.max_range + kGatherMargin), &body);
  static thread_local std::vector<double> bearings;  // of the last ring asked for
  static thread_local int bearings_of = -1;          // its number of transducers
  if (bearings_of != kind.sonar.transducers) {
    bearings = sonar_bearings(kind.sonar.transducers);
    bearings_of = kind.sonar.transducers;
  }
  RingMemory& memory = ring_memory(body);
  const bool same_pose = memory.of(body, kind);
  if (!same_pose) {
    memory.pose = RingMemory::pose_bits(body);
    memory.radius = kind.radius;
    memory.spec = kind.sonar;
    memory.cones.resize(bearings.size());
  }
  std::vector<SonarReading> ring;
  ring.reserve(bearings.size());
  for (std::size_t i = 0; i < bearings.size(); ++i) {
    ConeMemory& cone = memory.cones[i];
    if (!same_pose) {
      cone_rays(body, kind, bearings[i], cone.mount, cone.ends);
      cone.box = cone_box(cone.mount, cone.ends);
      cone.cast = false;
    }
    // Each cone's rays are tested against the shapes near the cone only.
    nearby.narrow(cone.box.low, cone.box.high);
    if (!cone.cast || !nearby.narrowed_state_is(cone.shapes)) {
      cone.echo = cone_echo(kind.sonar, cone.mount, cone.ends,
                            [&](b2Vec2 from, b2Vec2 to) { return nearby.nearest(from, to); });
      cone.shapes.clear();
      cone.cast = nearby.state_of_narrowed(cone.shapes);
    }
    ring.push_back(noisy_reading(kind.sonar, bearings[i], cone.echo, rng));
  }
  return ring;
}

std::vector<Sighting> look(const b2World& world, const b2Body& body, const RobotKind& kind,
                           const std::vector<CameraTarget>& targets, coord::Rng& rng) {
  const BlobFinderSpec& spec = kind.camera;
  const double heading = body.GetAngle();
  const b2Vec2 eye =
      body.GetPosition() + b2Vec2(static_cast<float>(kind.radius * std::cos(heading)),
                                  static_cast<float>(kind.radius * std::sin(heading)));
  const double half_fov = spec.field_of_view / 2.0;
  const auto column = [&](double bearing) {
    return (0.5 - bearing / spec.field_of_view) * spec.image_width;
  };
  std::vector<Sighting> seen;
  for (const CameraTarget& target : targets) {
    if (target.body == &body) continue;
    const b2Vec2 c = target.body->GetPosition();
    const double dx = c.x - eye.x;
    const double dy = c.y - eye.y;
    const double extent = target.circle ? target.half_extent.x
                                        : std::hypot(target.half_extent.x, target.half_extent.y);
    // Far beyond the range (with room for the rounding of both sides): skipped without the
    // square root; the rest take the exact test.
    const double reach = spec.max_range + extent;
    if (dx * dx + dy * dy > reach * reach * 1.000001 + 1e-9) continue;
    if (std::hypot(dx, dy) - extent > spec.max_range) continue;
    // Behind the camera: not seen, whatever its outline (decided before the outline's bearings).
    const double centre_bearing = wrap_angle(std::atan2(dy, dx) - heading);
    if (std::abs(centre_bearing) > std::numbers::pi / 2.0) continue;
    // Angular extent from the outline (corners of a box, tangent points of a circle).
    std::array<b2Vec2, 4> corners;  // the outline: 2 tangent points or 4 corners
    std::size_t outline = 0;
    if (target.circle) {
      const double base = std::atan2(dy, dx) + std::numbers::pi / 2.0;
      for (double side : {1.0, -1.0}) {
        const double r = target.half_extent.x * 0.95;
        corners[outline++] = (c + b2Vec2(static_cast<float>(side * r * std::cos(base)),
                                         static_cast<float>(side * r * std::sin(base))));
      }
    } else {
      const float hx = static_cast<float>(target.half_extent.x * 0.95);
      const float hy = static_cast<float>(target.half_extent.y * 0.95);
      for (const b2Vec2 corner :
           {b2Vec2(hx, hy), b2Vec2(-hx, hy), b2Vec2(-hx, -hy), b2Vec2(hx, -hy)}) {
        corners[outline++] = target.body->GetWorldPoint(corner);
      }
    }
    double lo = centre_bearing;
    double hi = centre_bearing;
    for (std::size_t i = 0; i < outline; ++i) {
      const b2Vec2& p = corners[i];
      const double b = wrap_angle(std::atan2(p.y - eye.y, p.x - eye.x) - heading);
      // Bearings relative to the centre's, so an object behind the robot does not wrap.
      const double rel = wrap_angle(b - centre_bearing);
      lo = std::min(lo, centre_bearing + rel);
      hi = std::max(hi, centre_bearing + rel);
    }
    if (hi < -half_fov || lo > half_fov) continue;
    // Occlusion: rays to the centre and the outline points (clipped to the view); visible when
    // any ray's first hit is the target itself.
    const std::array<double, 3> probes{std::clamp(centre_bearing, -half_fov, half_fov),
                                       std::clamp(lo + 0.1 * (hi - lo), -half_fov, half_fov),
                                       std::clamp(hi - 0.1 * (hi - lo), -half_fov, half_fov)};
    double range = -1.0;
    for (double b : probes) {
      const double a = heading + b;
      const b2Vec2 end = eye + b2Vec2(static_cast<float>(spec.max_range * std::cos(a)),
                                      static_cast<float>(spec.max_range * std::sin(a)));
      const RayHit hit = cast_ray_at(world, eye, end, &body, *target.body);
      if (hit.hit && hit.what.tag == target.tag && hit.what.index == target.index) {
        if (range < 0.0 || hit.distance < range) range = hit.distance;
      }
    }
    if (range < 0.0) continue;
    Sighting sighting;
    sighting.tag = target.tag;
    sighting.index = target.index;
    BlobDetection& blob = sighting.blob;
    blob.channel = target.channel;
    const double noise = rng.normal(0.0, spec.noise_px);
    const double right_px =
        std::clamp(column(std::max(lo, -half_fov)), 0.0, spec.image_width - 1.0);
    const double left_px = std::clamp(column(std::min(hi, half_fov)), 0.0, spec.image_width - 1.0);
    blob.left =
        static_cast<int>(std::lround(std::clamp(left_px + noise, 0.0, spec.image_width - 1.0)));
    blob.right =
        static_cast<int>(std::lround(std::clamp(right_px + noise, 0.0, spec.image_width - 1.0)));
    blob.center = (blob.left + blob.right) / 2;
    blob.bearing = (0.5 - (blob.center + 0.5) / spec.image_width) * spec.field_of_view;
    blob.range = std::max(0.0, range + rng.normal(0.0, spec.range_noise));
    seen.push_back(sighting);
  }
  return seen;
}

Vec2 estimate_position(const b2Body& camera_body, const RobotKind& kind, const BlobDetection& blob,
                       double half_size) {
  const double heading = camera_body.GetAngle();
  const b2Vec2 p = camera_body.GetPosition();
  const double eye_x = p.x + kind.radius * std::cos(heading);
  const double eye_y = p.y + kind.radius * std::sin(heading);
  const double a = heading + blob.bearing;
  const double r = blob.range + half_size;
  return Vec2{eye_x + r * std::cos(a), eye_y + r * std::sin(a)};
}

}  // namespace cobuild::physics::box2d
