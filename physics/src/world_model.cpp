#include "cobuild/physics/world_model.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace cobuild::physics {

Rgb default_block_color(std::string_view name, int index) {
  if (name == "A") return {255, 255, 255};
  if (name == "B") return {128, 128, 128};
  if (name == "C") return {0, 0, 0};
  // Saturated hues that read on the gray floor and differ from the robots' role colours.
  static constexpr std::array<Rgb, 8> kPalette{{{214, 39, 40},
                                                {31, 119, 180},
                                                {255, 187, 34},
                                                {44, 160, 44},
                                                {148, 103, 189},
                                                {140, 86, 75},
                                                {23, 190, 207},
                                                {227, 119, 194}}};
  return kPalette[static_cast<std::size_t>(index) % kPalette.size()];
}

std::vector<BlockKindSpec> paper_block_kinds() {
  std::vector<BlockKindSpec> kinds;
  for (const char* name : {"A", "B", "C"}) {
    BlockKindSpec kind;
    kind.name = name;
    kind.channel = static_cast<int>(kinds.size());
    kind.color = default_block_color(name, kind.channel);
    kinds.push_back(kind);
  }
  return kinds;
}

int block_kind_of_channel(const std::vector<BlockKindSpec>& kinds, int channel) {
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    if (kinds[k].channel == channel) return static_cast<int>(k);
  }
  return -1;
}

Vec2 rotate(Vec2 v, double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

Vec2 turned_half_extent(Vec2 half_extent, double angle) {
  const double c = std::abs(std::cos(angle));
  const double s = std::abs(std::sin(angle));
  return {c * half_extent.x + s * half_extent.y, s * half_extent.x + c * half_extent.y};
}

bool site_contains(const SiteSpec& site, Vec2 p, double grow) {
  const Vec2 local = rotate({p.x - site.area.center.x, p.y - site.area.center.y}, -site.angle);
  return std::abs(local.x) < site.area.half_extent.x + grow &&
         std::abs(local.y) < site.area.half_extent.y + grow;
}

double slot_angle_error(Vec2 half_extent, double block_angle, double slot_angle) {
  const bool square = std::abs(half_extent.x - half_extent.y) < 1e-9;
  const double period = square ? std::numbers::pi / 2.0 : std::numbers::pi;
  double error = std::fmod(slot_angle - block_angle, period);
  if (error > period / 2.0) error -= period;
  if (error <= -period / 2.0) error += period;
  return error;
}

bool pose_in_slot(const SiteSpec& site, const SlotSpec& slot, Vec2 half_extent, Pose2 pose) {
  return std::hypot(pose.x - slot.position.x, pose.y - slot.position.y) <= site.tolerance &&
         std::abs(slot_angle_error(half_extent, pose.theta, slot.angle)) <=
             site.angle_tolerance + 1e-12;
}

const BlockKindSpec& kind_of(const WorldModel& world, const ObjectSpec& object) {
  return world.block_kinds[static_cast<std::size_t>(object.kind)];
}

const SiteSpec& site_of(const WorldModel& world, const ObjectSpec& object) {
  return world.sites[static_cast<std::size_t>(object.site)];
}

const SlotSpec& slot_of(const WorldModel& world, const ObjectSpec& object) {
  return site_of(world, object).slots[static_cast<std::size_t>(object.slot)];
}

bool in_any_site(const WorldModel& world, Vec2 p, double grow) {
  for (const SiteSpec& site : world.sites) {
    if (site_contains(site, p, grow)) return true;
  }
  return false;
}

}  // namespace cobuild::physics
