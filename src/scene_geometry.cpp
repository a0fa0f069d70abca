// Geometry and wording shared by the scene loader's readers (rectangles, discs, the arena).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "scene_internal.hpp"

namespace cobuild::sim::scene_detail {

using coord::Vec2;
using physics::Rect;
using physics::WorldModel;

std::string format_vec(Vec2 v) {
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on a "literal" + std::string&& chain.
  std::string text(1, '[');
  text += format_number(v.x);
  text += ", ";
  text += format_number(v.y);
  text += ']';
  return text;
}

bool rect_inside(const Rect& inner, const Rect& outer) {
  return inner.center.x - inner.half_extent.x >=
             outer.center.x - outer.half_extent.x - kGeometryTolerance &&
         inner.center.x + inner.half_extent.x <=
             outer.center.x + outer.half_extent.x + kGeometryTolerance &&
         inner.center.y - inner.half_extent.y >=
             outer.center.y - outer.half_extent.y - kGeometryTolerance &&
         inner.center.y + inner.half_extent.y <=
             outer.center.y + outer.half_extent.y + kGeometryTolerance;
}

bool point_inside(Vec2 p, const Rect& rect) {
  return std::abs(p.x - rect.center.x) <= rect.half_extent.x + kGeometryTolerance &&
         std::abs(p.y - rect.center.y) <= rect.half_extent.y + kGeometryTolerance;
}

// Interiors overlap (touching edges is fine: walls are built from touching rectangles).
bool rects_overlap(const Rect& a, const Rect& b) {
  return std::abs(a.center.x - b.center.x) <
             a.half_extent.x + b.half_extent.x - kGeometryTolerance &&
         std::abs(a.center.y - b.center.y) < a.half_extent.y + b.half_extent.y - kGeometryTolerance;
}

bool disc_overlaps_rect(Vec2 center, double radius, const Rect& rect) {
  const double dx = std::max(0.0, std::abs(center.x - rect.center.x) - rect.half_extent.x);
  const double dy = std::max(0.0, std::abs(center.y - rect.center.y) - rect.half_extent.y);
  return dx * dx + dy * dy < (radius - kGeometryTolerance) * (radius - kGeometryTolerance);
}

Rect arena_rect(const WorldModel& world) {
  return {{world.width / 2, world.height / 2}, {world.width / 2, world.height / 2}};
}

std::string arena_text(const WorldModel& world) {
  return "the arena [0, " + format_number(world.width) + "] x [0, " + format_number(world.height) +
         "]";
}

std::string rect_text(const Rect& rect) {
  return "x in [" + format_number(rect.center.x - rect.half_extent.x) + ", " +
         format_number(rect.center.x + rect.half_extent.x) + "], y in [" +
         format_number(rect.center.y - rect.half_extent.y) + ", " +
         format_number(rect.center.y + rect.half_extent.y) + "]";
}

Rect read_rect(const Table& table) {
  Rect rect;
  rect.center = table.required_vec2("center");
  rect.half_extent = table.required_vec2("half_extent", size_bounds());
  return rect;
}

void fail_too_many(const Table& top, const toml::array& array, const std::string& field,
                   std::string_view noun_plural, int limit) {
  top.source().fail(line_of(array[static_cast<std::size_t>(limit)]),
                    field + "[" + std::to_string(limit) + "]",
                    "too many " + std::string(noun_plural) + ": " + std::to_string(array.size()) +
                        ", cobuild's limit is " + std::to_string(limit));
}

double wrapped_angle(double angle) {
  return std::abs(angle) <= kMaxAngleAsWritten ? angle
                                               : std::remainder(angle, 2.0 * std::numbers::pi);
}

bool valid_scene_name(std::string_view name) {
  if (name.empty() || name.size() > kMaxCapabilityNameLength) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

}  // namespace cobuild::sim::scene_detail
