#include "box2d/site.hpp"

#include <algorithm>
#include <cmath>

namespace cobuild::physics::box2d {
namespace {
double dist(Vec2 a, Vec2 b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

// pose_in_slot's distance is a hypot, at least the larger of the two offsets: a block farther
// than the tolerance along either axis (by far more than hypot's rounding) is not in the slot,
// decided without the hypot and the angle's fmod (most blocks, most slots, every sub-step).
bool clearly_off_slot(const SiteSpec& site, const SlotSpec& slot, b2Vec2 p) {
  const double beyond = site.tolerance + std::abs(site.tolerance) * 1e-9 + 1e-12;  // m
  return std::abs(static_cast<double>(p.x) - slot.position.x) > beyond ||
         std::abs(static_cast<double>(p.y) - slot.position.y) > beyond;
}
}  // namespace

bool resting_in_slot(const b2Body& block, Vec2 half_extent, const SiteSpec& site,
                     const SlotSpec& slot) {
  const b2Vec2 p = block.GetPosition();
  if (clearly_off_slot(site, slot, p)) return false;
  return pose_in_slot(site, slot, half_extent, Pose2{p.x, p.y, block.GetAngle()}) &&
         block.GetLinearVelocity().Length() < kRestingSpeed;
}

bool placed_in_slot(const b2Body& block, Vec2 half_extent, const SiteSpec& site,
                    const SlotSpec& slot, bool was_placed) {
  if (!was_placed) return resting_in_slot(block, half_extent, site, slot);
  const b2Vec2 p = block.GetPosition();
  if (clearly_off_slot(site, slot, p)) return false;
  return pose_in_slot(site, slot, half_extent, Pose2{p.x, p.y, block.GetAngle()});
}

GridMap block_map(const WorldModel& model, const BlockKindSpec& kind) {
  // A little more than the half size: the pushers' slight lateral wobble must not graze walls.
  return GridMap(model, 0.1, std::max(kind.half_extent.x, kind.half_extent.y) + 0.08);
}

double entry_run(const SiteSpec& site, Vec2 slot, Vec2 axis) {
  // Where the ray from the slot along `axis` leaves the area, in the site's frame.
  Vec2 p{slot.x - site.area.center.x, slot.y - site.area.center.y};
  Vec2 d = axis;
  if (site.angle != 0.0) {
    p = rotate(p, -site.angle);
    d = rotate(d, -site.angle);
  }
  double to_edge = 1e18;
  if (std::abs(d.x) > 1e-12) {
    to_edge = std::min(to_edge, (std::copysign(site.area.half_extent.x, d.x) - p.x) / d.x);
  }
  if (std::abs(d.y) > 1e-12) {
    to_edge = std::min(to_edge, (std::copysign(site.area.half_extent.y, d.y) - p.y) / d.y);
  }
  return to_edge + kEntryRunUp;
}

Vec2 slot_entry_direction(const GridMap& map, const SiteSpec& site, const SlotSpec& spec) {
  if (spec.entry.x != 0.0 || spec.entry.y != 0.0) return Vec2{-spec.entry.x, -spec.entry.y};
  const Vec2 slot = spec.position;
  // The axis along which a block slides straight out of the site with the least travel.
  Vec2 axes[4] = {{1.0, 0.0}, {-1.0, 0.0}, {0.0, 1.0}, {0.0, -1.0}};
  if (site.angle != 0.0) {
    for (Vec2& axis : axes)
      axis = rotate(axis, site.angle);
  }
  Vec2 best_axis = axes[0];
  double best = 1e18;
  for (const Vec2 axis : axes) {
    const double out = entry_run(site, slot, axis);
    const Vec2 end{slot.x + axis.x * out, slot.y + axis.y * out};
    if (out < best && map.line_free(slot, end)) {
      best = out;
      best_axis = axis;
    }
  }
  return best_axis;
}

namespace {
constexpr double kSlotGapSlack = 0.05;  // m nearer a slot's neighbour than the slot is

// The block (of `half_extent`, square to the axes) pushed straight from `a` to `b` comes within
// `margin` of `r` (sampled every 10 cm).
bool leg_passes_near(Vec2 a, Vec2 b, Vec2 half_extent, double margin, const Rect& r) {
  const int samples =
      std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / 0.1)));
  for (int i = 0; i <= samples; ++i) {
    const double t = static_cast<double>(i) / samples;
    const Vec2 p{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
    if (std::abs(p.x - r.center.x) < r.half_extent.x + half_extent.x + margin &&
        std::abs(p.y - r.center.y) < r.half_extent.y + half_extent.y + margin) {
      return true;
    }
  }
  return false;
}

// The gap between the sides of a block of `half_extent` at `p` and those of `r`, on the axis where
// it is widest (negative: they overlap).
double side_gap(Vec2 p, Vec2 half_extent, const Rect& r) {
  return std::max(std::abs(p.x - r.center.x) - r.half_extent.x - half_extent.x,
                  std::abs(p.y - r.center.y) - r.half_extent.y - half_extent.y);
}

// A straight leg is clear of walls and obstacles (the block map) and keeps the block's sides (of
// `half_extent`) kBlockClearance clear of the other blocks'; or, with `slot`, only as much as a
// block resting in `slot` leaves, less kSlotGapSlack (see plan_block_route).
bool leg_clear(const GridMap& map, const std::vector<Rect>& others, Vec2 half_extent, Vec2 a,
               Vec2 b, const Vec2* slot = nullptr) {
  if (!map.line_free(a, b)) return false;
  for (const Rect& r : others) {
    const double margin =
        slot == nullptr
            ? kBlockClearance
            : std::clamp(side_gap(*slot, half_extent, r) - kSlotGapSlack, 0.0, kBlockClearance);
    if (leg_passes_near(a, b, half_extent, margin, r)) return false;
  }
  return true;
}
// A straight leg keeps the block (of `half_extent`, square to the axes) `margin` from the
// bodies, except that a block already closer to one may move away from it or along it: what
// matters is that it gets no closer.
bool leg_clear_of_bodies(const std::vector<Rect>& bodies, Vec2 half_extent, double margin, Vec2 a,
                         Vec2 b) {
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const int samples = std::max(1, static_cast<int>(std::ceil(length / 0.1)));
  for (const Rect& r : bodies) {
    const auto gap = [&](Vec2 p) { return side_gap(p, half_extent, r); };
    const double start = gap(a);
    for (int i = 1; i <= samples; ++i) {
      const double t = static_cast<double>(i) / samples;
      const double g = gap(Vec2{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
      if (g < margin && g < start - 1e-9) return false;
    }
  }
  return true;
}

}  // namespace

bool route_passes_near(const std::vector<Vec2>& route, Vec2 half_extent, double margin,
                       const Rect& body) {
  for (std::size_t i = 0; i + 1 < route.size(); ++i) {
    if (leg_passes_near(route[i], route[i + 1], half_extent, margin, body)) return true;
  }
  return false;
}

bool body_moved_onto_route(const std::vector<Vec2>& route, Vec2 half_extent, Vec2 then, Vec2 now,
                           double radius) {
  const Vec2 r{radius, radius};
  return route_passes_near(route, half_extent, 0.0, Rect{now, r}) &&
         !route_passes_near(route, half_extent, 0.0, Rect{then, r});
}

namespace {
// A disc of `radius` at `p` overlaps none of the bodies.
bool disc_clear_of(const std::vector<Rect>& bodies, Vec2 p, double radius) {
  for (const Rect& r : bodies) {
    const double dx = std::max(0.0, std::abs(p.x - r.center.x) - r.half_extent.x);
    const double dy = std::max(0.0, std::abs(p.y - r.center.y) - r.half_extent.y);
    if (std::hypot(dx, dy) < radius) return false;
  }
  return true;
}

// The fallback path of plan_block_route from `from` to the start of the slot's entry lane, for
// a block that cannot go straight: `pusher_fits(a, b, staggered)` says whether the coalition
// fits behind the block to push it from a to b.
template <typename PusherFits>
std::optional<std::vector<Vec2>> fallback_path(const GridMap& map, const GridMap& pusher_map,
                                               Vec2 from, Vec2 slot, Vec2 axis, double out,
                                               const std::vector<Rect>& others,
                                               const PusherFits& pusher_fits, Vec2 half_extent,
                                               double pusher_radius) {
  const Vec2 lane_start{slot.x + axis.x * out, slot.y + axis.y * out};
  const PathStyle& style = map.path_style();
  GridMap around = map;
  for (const Rect& r : others)
    around.block_rect(r, map.inflation());
  std::optional<std::vector<Vec2>> path;
  if (style.turn_cost > 0.0) {
    GridMap pushers_around = pusher_map;
    for (const Rect& r : others)
      pushers_around.block_rect(r, pusher_map.inflation());
    // A pusher's waiting pose behind the block (kPusherRoom behind its face) is free, and the
    // coalition fits behind the face (in staggered rows on a narrow one).
    const auto can_push = [&](Vec2 p, Vec2 u) {
      const double depth = std::abs(u.x) * half_extent.x + std::abs(u.y) * half_extent.y;
      const double back = depth + pusher_radius + kPusherRoom;
      return pushers_around.free_at(Vec2{p.x - u.x * back, p.y - u.y * back}) &&
             pusher_fits(p, Vec2{p.x + u.x, p.y + u.y}, true);
    };
    // The lane starts where the pushers fit behind the block for the run in (a wall across
    // the full run-up: nearer the site, a metre of run-up at least).
    Vec2 start = lane_start;
    for (double run = out; run >= out - kEntryRunUp + 1.0; run -= map.resolution()) {
      start = Vec2{slot.x + axis.x * run, slot.y + axis.y * run};
      if (around.free_at(start) && can_push(start, Vec2{-axis.x, -axis.y})) break;
    }
    path = around.plan_legs(from, start, can_push);
  }
  // None such (the pushers' room is tight about the site, say): the shortest way.
  const PathStyle shortest{style.clearance, style.clearance_weight, 0.0};
  if (!path) {
    around.set_path_style(shortest);
    path = around.plan(from, lane_start);
  }
  if (!path) {
    GridMap through = map;
    through.set_path_style(shortest);
    path = through.plan(from, lane_start);
  }
  return path;
}
}  // namespace

BlockRoute plan_block_route(const GridMap& map, const SiteSpec& site, Vec2 from,
                            const SlotSpec& slot_spec, const std::vector<Rect>& others,
                            const GridMap& pusher_map, Vec2 half_extent, double pusher_radius,
                            const std::vector<Rect>& bodies, int pushers,
                            const std::vector<Rect>& unshovable, const FormationParams& formation) {
  // A leg can only be pushed if its pushers fit behind the block where the leg starts: side by
  // side (every lane meeting the face: the middle one of three alone cannot move a C on its
  // short face), or, with `staggered`, in the rows of control/formation.hpp.
  const auto pushed_face = [&](Vec2 u) {
    return std::abs(u.x) * half_extent.y + std::abs(u.y) * half_extent.x;
  };
  const auto pusher_fits = [&](Vec2 a, Vec2 b, bool staggered) {
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    if (length < 1e-6) return true;
    const Vec2 u{(b.x - a.x) / length, (b.y - a.y) / length};
    const double depth = std::abs(u.x) * half_extent.x + std::abs(u.y) * half_extent.y;
    const double back = depth + pusher_radius + 0.05;
    const Vec2 pose{a.x - u.x * back, a.y - u.y * back};
    if (!pusher_map.free_at(pose)) return false;
    const double face_half = pushed_face(u);
    if (!staggered && control::abreast_on_face(face_half, pusher_radius, formation) < pushers)
      return false;
    for (const control::FormationPlace& place :
         control::formation_places(pushers, face_half, pusher_radius, formation)) {
      const Vec2 at{pose.x - u.y * place.along - u.x * place.depth,
                    pose.y + u.x * place.along - u.y * place.depth};
      if (place.row > 0 && !pusher_map.free_at(at)) return false;
      if (!disc_clear_of(unshovable, at, pusher_radius + 0.02)) return false;
    }
    return true;
  };
  const auto clear = [&](Vec2 a, Vec2 b, const Vec2* into = nullptr, bool staggered = false) {
    return leg_clear(map, others, half_extent, a, b, into) &&
           leg_clear_of_bodies(bodies, half_extent, kBodyClearance, a, b) &&
           pusher_fits(a, b, staggered);
  };
  // Legs whose face is too narrow for the pushers side by side.
  const auto staggered_legs = [&](const std::vector<Vec2>& points) {
    int legs = 0;
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
      const double length =
          std::hypot(points[i + 1].x - points[i].x, points[i + 1].y - points[i].y);
      if (length < 1e-6) continue;
      const Vec2 u{(points[i + 1].x - points[i].x) / length,
                   (points[i + 1].y - points[i].y) / length};
      if (control::abreast_on_face(pushed_face(u), pusher_radius, formation) < pushers) ++legs;
    }
    return legs;
  };
  BlockRoute route;
  const Vec2 slot = slot_spec.position;
  const Vec2 axis = slot_entry_direction(map, site, slot_spec);
  const double out = entry_run(site, slot, axis);
  // Straight in along the entry lane: the pushers stay behind the block all the way.
  const Vec2 lane_start{slot.x + axis.x * out, slot.y + axis.y * out};
  const double across = (from.x - slot.x) * axis.y - (from.y - slot.y) * axis.x;
  const double along = (from.x - slot.x) * axis.x + (from.y - slot.y) * axis.y;
  route.valid = true;
  // Already on the lane, or within its run in and a little to one side (the push steers it
  // back): straight in, not back out of the site to line up anew. The slots' neighbours stand
  // exactly kBlockClearance apart, so against the other blocks this run keeps only what the slot
  // leaves less kSlotGapSlack: a block a few millimetres off its lane still goes straight in.
  const double slack = along <= out ? kRunInSlack : 0.1;
  if (std::abs(across) < slack && along >= 0.0 && clear(from, slot, &slot)) {
    route.points = {from, slot};
    return route;
  }
  // Axis-aligned legs keep a square-on push (a pushed box goes where its face points). The
  // candidates: line up with the lane and go straight in; or an across/along/across "Z" through
  // a line parallel to the lane; shortest clear one wins, each corner costing a re-grip.
  const Vec2 normal{-axis.y, axis.x};        // across the lane
  const auto at = [&](double a, double c) {  // along the lane from the slot, across from it
    return Vec2{slot.x + axis.x * a + normal.x * c, slot.y + axis.y * a + normal.y * c};
  };
  const double from_across = (from.x - slot.x) * normal.x + (from.y - slot.y) * normal.y;
  std::vector<std::vector<Vec2>> candidates;
  if (along > out * 0.5) candidates.push_back({from, at(along, 0.0), slot});
  for (double a : {along, along - 1.5, along + 1.5, out, out + 1.5, out + 3.0}) {
    if (a < out) continue;
    candidates.push_back({from, at(a, from_across), at(a, 0.0), slot});
  }
  for (double c : {from_across - 2.0, from_across + 2.0, from_across - 4.0, from_across + 4.0}) {
    candidates.push_back({from, at(along, c), at(out, c), at(out, 0.0), slot});
  }
  if (!bodies.empty()) {
    // Around a body on the lane itself: aside, past it and back onto the lane nearer the site,
    // with a shorter run-up (a metre at least), wherever the body lies between block and site.
    const double shortest = out - kEntryRunUp + 1.0;
    for (double c : {from_across - 1.0, from_across + 1.0, from_across - 2.0, from_across + 2.0}) {
      for (double a = along - 1.0; a >= shortest; a -= 0.5) {
        candidates.push_back({from, at(along, c), at(a, c), at(a, 0.0), slot});
      }
    }
  }
  constexpr double kCornerCost = 3.0;  // m-equivalent of one re-grip
  // Side by side on every leg if any such route is clear; else with staggered legs, fewest first.
  // Around bodies only side by side: a body on the way is better shoved off it than gone around
  // on a narrow face (the caller plans without the bodies then).
  double best = 1e18;
  for (const bool staggered : {false, true}) {
    if (staggered && !bodies.empty()) break;
    for (std::vector<Vec2>& legs : candidates) {
      // Drop zero-length legs (the block may already be on a line).
      std::vector<Vec2> points{legs.front()};
      for (std::size_t i = 1; i < legs.size(); ++i) {
        if (std::hypot(legs[i].x - points.back().x, legs[i].y - points.back().y) > 0.05) {
          points.push_back(legs[i]);
        }
      }
      bool ok = points.size() >= 2;
      for (std::size_t i = 0; ok && i + 1 < points.size(); ++i)
        ok = clear(points[i], points[i + 1], nullptr, staggered);
      if (!ok) continue;
      const double cost = polyline_length(points) +
                          kCornerCost * static_cast<double>(points.size() - 2) +
                          (staggered ? formation.staggered_leg_cost * staggered_legs(points) : 0.0);
      if (cost < best) {
        best = cost;
        route.points = points;
      }
    }
    if (best < 1e17) return route;
  }
  // The A* fallback knows no bodies: a route around them is legs or nothing. A block with a
  // straight run to the lane, clear of walls, takes it (through other blocks, which move or are
  // pushed aside, as the shortest way always did), but not through a block in the site (built,
  // or there for its slot): it would be knocked out of place. One that must turn round a wall
  // goes, with a path style (a turn cost), in axis-aligned legs on which the pushers fit behind
  // it, around the other blocks as around walls; else, or when there are no such legs, the
  // shortest way that keeps the map's clearance where there is room (the middle of a door),
  // around the other blocks where it can and through them where it must.
  std::optional<std::vector<Vec2>> path;
  const bool through_the_site = std::any_of(others.begin(), others.end(), [&](const Rect& r) {
    return site_contains(site, r.center) && leg_passes_near(from, lane_start, half_extent, 0.0, r);
  });
  if (bodies.empty() && map.line_free(from, lane_start) && !through_the_site) {
    path = std::vector<Vec2>{from, lane_start};
  } else if (bodies.empty()) {
    path = fallback_path(map, pusher_map, from, slot, axis, out, others, pusher_fits, half_extent,
                         pusher_radius);
  }
  if (!path) {
    route.valid = false;
    return route;
  }
  route.points = *path;
  route.points.push_back(slot);
  return route;
}

Vec2 segment_carrot(const std::vector<Vec2>& route, int& segment, Vec2 p, double lookahead) {
  if (route.size() < 2) return route.empty() ? p : route.back();
  const int last = static_cast<int>(route.size()) - 2;
  segment = std::clamp(segment, 0, last);
  while (true) {
    const Vec2 a = route[segment];
    const Vec2 b = route[segment + 1];
    const double length = std::max(1e-9, std::hypot(b.x - a.x, b.y - a.y));
    const Vec2 u{(b.x - a.x) / length, (b.y - a.y) / length};
    const double at = (p.x - a.x) * u.x + (p.y - a.y) * u.y;
    // At a corner: the block goes on along the next leg (the pushers re-grip for it).
    if (segment < last && at > length - kCornerReach) {
      ++segment;
      continue;
    }
    const double ahead = std::min(length, std::max(0.0, at) + lookahead);
    return Vec2{a.x + u.x * ahead, a.y + u.y * ahead};
  }
}

Vec2 route_carrot(const std::vector<Vec2>& route, Vec2 p, double lookahead) {
  if (route.size() < 2) return route.empty() ? p : route.back();
  // Projection onto the nearest segment.
  std::size_t best_segment = 0;
  double best_t = 0.0;
  double best_d = 1e18;
  for (std::size_t i = 0; i + 1 < route.size(); ++i) {
    const Vec2 a = route[i];
    const Vec2 b = route[i + 1];
    const double len2 = (b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y);
    double t = len2 > 0 ? ((p.x - a.x) * (b.x - a.x) + (p.y - a.y) * (b.y - a.y)) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    const Vec2 q{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
    const double d = dist(p, q);
    if (d < best_d - 1e-9) {
      best_d = d;
      best_segment = i;
      best_t = t;
    }
  }
  double remaining = lookahead;
  Vec2 a = route[best_segment];
  Vec2 b = route[best_segment + 1];
  Vec2 q{a.x + best_t * (b.x - a.x), a.y + best_t * (b.y - a.y)};
  for (std::size_t i = best_segment; i + 1 < route.size(); ++i) {
    b = route[i + 1];
    const double left = dist(q, b);
    if (left >= remaining) {
      const double t = remaining / left;
      return Vec2{q.x + t * (b.x - q.x), q.y + t * (b.y - q.y)};
    }
    remaining -= left;
    q = b;
  }
  return route.back();
}

CostFields::CostFields(const WorldModel& model, double resolution)
    : model_(model), resolution_(resolution) {
  for (const RobotKind& kind : model.robot_kinds) {
    robot_maps_.emplace_back(model, resolution, kind.radius + 0.05);
  }
  robot_fields_.resize(model.robot_kinds.size());
  for (const BlockKindSpec& kind : model.block_kinds)
    block_maps_.push_back(block_map(model, kind));
  const double field_bytes =
      std::ceil(model.width / resolution) * std::ceil(model.height / resolution) * sizeof(float);
  max_fields_ = std::max(kMinFields, static_cast<std::size_t>(kFieldMemory / field_bytes));
  last_block_path_.resize(model.objects.size());
}

int CostFields::robot_cell(int kind, Vec2 from) const {
  return robot_maps_[static_cast<std::size_t>(kind)].free_cell(from);
}

double CostFields::robot_path_from(int kind, int from_cell, Vec2 to) {
  // Targets are camera estimates that jitter from step to step: one field per target cell of
  // kTargetCell serves them all (the error is under a cell, small beside the path lengths).
  const long cx = static_cast<long>(std::floor(to.x / kTargetCell));
  const long cy = static_cast<long>(std::floor(to.y / kTargetCell));
  const long key = cy * 100000L + cx;
  auto& fields = robot_fields_[kind];
  auto it = fields.find(key);
  if (it == fields.end()) {
    if (fields.size() >= max_fields_) fields.clear();  // bounded memory, deterministic
    const Vec2 centre{(static_cast<double>(cx) + 0.5) * kTargetCell,
                      (static_cast<double>(cy) + 0.5) * kTargetCell};
    it = fields.try_emplace(key, robot_maps_[kind], centre).first;
  }
  return it->second.length_at(from_cell);
}

double CostFields::block_path(const ObjectSpec& object, Vec2 from) {
  LastBlockPath& last = last_block_path_[static_cast<std::size_t>(object.id)];
  if (from.x == last.from.x && from.y == last.from.y) return last.length;
  last.from = from;
  const long key = (static_cast<long>(object.kind) * 1000L + object.site) * 10000L + object.slot;
  const GridMap& map = block_maps_[static_cast<std::size_t>(object.kind)];
  auto it = block_fields_.find(key);
  if (it == block_fields_.end()) {
    it = block_fields_.try_emplace(key, map, slot_of(model_, object).position).first;
  }
  last.length = it->second.length(from);
  return last.length;
}

namespace {
struct SweepBounds {
  double x0, x1, y0, y1;  // m, the area less its margin
};
SweepBounds sweep_bounds(const Rect& area, double margin) {
  return SweepBounds{
      area.center.x - area.half_extent.x + margin, area.center.x + area.half_extent.x - margin,
      area.center.y - area.half_extent.y + margin, area.center.y + area.half_extent.y - margin};
}
}  // namespace

int sweep_corner(const Rect& area, double margin, Vec2 start) {
  const auto [x0, x1, y0, y1] = sweep_bounds(area, margin);
  if (x1 < x0 || y1 < y0) return 0;
  const bool from_top = std::abs(start.y - y1) < std::abs(start.y - y0);
  const bool from_right = std::abs(start.x - x1) < std::abs(start.x - x0);
  return (from_top ? 2 : 0) + (from_right ? 1 : 0);
}

std::vector<Vec2> sweep_waypoints(const Rect& area, double spacing, double margin, Vec2 start) {
  const auto [x0, x1, y0, y1] = sweep_bounds(area, margin);
  if (x1 < x0 || y1 < y0) return {area.center};
  const int lanes = std::max(1, static_cast<int>(std::ceil((y1 - y0) / spacing)) + 1);
  const int corner = sweep_corner(area, margin, start);
  const bool from_top = corner >= 2;
  const bool from_right = corner % 2 == 1;
  std::vector<Vec2> points;
  for (int lane = 0; lane < lanes; ++lane) {
    const double f = lanes == 1 ? 0.5 : static_cast<double>(lane) / (lanes - 1);
    const double y = from_top ? y1 - f * (y1 - y0) : y0 + f * (y1 - y0);
    const bool rightwards = (lane % 2 == 0) != from_right;
    points.push_back(Vec2{rightwards ? x0 : x1, y});
    points.push_back(Vec2{rightwards ? x1 : x0, y});
  }
  return points;
}

double polyline_length(const std::vector<Vec2>& points) {
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i)
    length += dist(points[i], points[i + 1]);
  return length;
}

}  // namespace cobuild::physics::box2d
