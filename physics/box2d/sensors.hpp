#pragma once
// Sonar ring and blob finder, both computed by ray casts against the live Box2D world.
#include <box2d/box2d.h>

#include <vector>

#include "box2d/box2d_world.hpp"
#include "cobuild/coord/random.hpp"
#include "cobuild/physics/backend.hpp"

namespace cobuild::physics::box2d {

// Transducer bearings in the robot frame: the Pioneer ring for 8 or 16 transducers, else an
// even ring.
std::vector<double> sonar_bearings(int transducers);  // rad

// One transducer: its cone cast as `rays_per_cone` rays from the body's rim, nearest echo,
// clipped to [min_range, max_range], Gaussian noise and dropouts (a dropout reads max range).
SonarReading read_transducer(const b2World& world, const b2Body& body, const RobotKind& kind,
                             double bearing, coord::Rng& rng);

// The transducers within `max_bearing` of straight ahead, in bearing order: each one's reading
// as read_transducer gives it, the noise drawn in that order.
std::vector<SonarReading> read_front_sonar(const b2World& world, const b2Body& body,
                                           const RobotKind& kind, double max_bearing,
                                           coord::Rng& rng);

// The whole ring (transducers in bearing order).
std::vector<SonarReading> read_sonar(const b2World& world, const b2Body& body,
                                     const RobotKind& kind, coord::Rng& rng);

// What the camera saw of one object: the blob plus which physical body it was (the body
// identity is for the backend's bookkeeping; behaviours use only the blob's geometry).
struct Sighting {
  BlobDetection blob;
  BodyTag tag = BodyTag::none;
  int index = -1;  // object id (block) or robot id
};

struct CameraTarget {
  const b2Body* body = nullptr;
  BodyTag tag = BodyTag::none;
  int index = -1;
  int channel = 0;   // a block kind's channel, or kRobotBlobChannel
  Vec2 half_extent;  // m, boxes; robots use radius in x and y
  bool circle = false;
};

// Blobs of every target inside the field of view and range that at least one ray from the
// camera (at the body's front rim) reaches unoccluded. Column and range noise from `rng`.
std::vector<Sighting> look(const b2World& world, const b2Body& body, const RobotKind& kind,
                           const std::vector<CameraTarget>& targets, coord::Rng& rng);

// Camera estimate of a block's centre from its blob: bearing from the centre column, range to
// the visible face plus the kind's half size along the line of sight.
Vec2 estimate_position(const b2Body& camera_body, const RobotKind& kind, const BlobDetection& blob,
                       double half_size);

}  // namespace cobuild::physics::box2d
