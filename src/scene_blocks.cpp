// The scene's blocks and sites: [block_kind.NAME] tables, [site] (one) or [[site]] (several) with
// their [[site.slot]]s, and the [[object]] array that puts blocks of those kinds into those slots.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "scene_internal.hpp"

namespace cobuild::sim::scene_detail {

namespace {

using coord::Vec2;
using physics::BlockKindSpec;
using physics::Rect;
using physics::SiteSpec;
using physics::WorldModel;

// The paper's kinds, usable without a table (with BlockKindSpec's defaults), as before kinds
// became scene data.
constexpr std::string_view kUndeclaredKinds[] = {"A", "B", "C"};

physics::Rgb read_color(const Table& table, std::string_view key, physics::Rgb fallback) {
  const toml::node* node = table.find(key);
  if (node == nullptr) return fallback;
  const std::string field = table.field(key);
  const toml::array& array =
      read_array(table.source(), *node, field, "an array [r, g, b] of integers 0-255");
  if (array.size() != 3) {
    table.fail(key, "expected an array [r, g, b] of 3 integers 0-255, got " +
                        std::to_string(array.size()) + " elements");
  }
  int rgb[3];
  for (std::size_t i = 0; i < 3; ++i) {
    rgb[i] = read_integer(table.source(), array[i], field + "[" + std::to_string(i) + "]",
                          Bounds::closed(0, 255));
  }
  return {static_cast<std::uint8_t>(rgb[0]), static_cast<std::uint8_t>(rgb[1]),
          static_cast<std::uint8_t>(rgb[2])};
}

struct KindEntry {
  const toml::key* key;
  const toml::node* value;
};

// The block_kind table's entries in file order (toml++ keeps a table's keys sorted by name).
std::vector<KindEntry> kinds_in_file_order(const toml::table& kinds) {
  std::vector<KindEntry> entries;
  for (const auto& [key, value] : kinds)
    entries.push_back({&key, &value});
  std::stable_sort(entries.begin(), entries.end(), [](const KindEntry& a, const KindEntry& b) {
    const auto& pa = a.key->source().begin;
    const auto& pb = b.key->source().begin;
    return std::pair(pa.line, pa.column) < std::pair(pb.line, pb.column);
  });
  return entries;
}

// Lines where each kind's channel was set (0: defaulted), for the duplicate check's message.
void reject_shared_channels(const Table& top, const WorldModel& world,
                            const std::vector<std::pair<int, std::string>>& channel_at) {
  for (std::size_t k = 0; k < world.block_kinds.size(); ++k) {
    for (std::size_t j = 0; j < k; ++j) {
      if (world.block_kinds[j].channel != world.block_kinds[k].channel) continue;
      top.source().fail(channel_at[k].first, channel_at[k].second,
                        "blob channel " + std::to_string(world.block_kinds[k].channel) +
                            " of block kind '" + world.block_kinds[k].name + "' is block kind '" +
                            world.block_kinds[j].name +
                            "''s too; expected one channel per kind (a kind's default channel "
                            "is its index in file order)");
    }
  }
}

}  // namespace

void read_block_kinds(const Table& top, WorldModel& world) {
  const toml::node* node = top.find("block_kind");
  if (node == nullptr) return;
  const toml::table* kinds = node->as_table();
  if (kinds == nullptr) {
    top.fail("block_kind", "expected tables [block_kind.NAME], got " + type_phrase(*node));
  }
  const std::vector<KindEntry> entries = kinds_in_file_order(*kinds);
  std::vector<std::pair<int, std::string>> channel_at;
  for (const KindEntry& entry : entries) {
    const std::string name(entry.key->str());
    const std::string path = top.field("block_kind") + "." + name;
    if (world.block_kinds.size() >= static_cast<std::size_t>(physics::kMaxBlockKinds)) {
      top.source().fail(line_of(*entry.key), path,
                        "too many block kinds: " + std::to_string(entries.size()) +
                            ", cobuild's limit is " + std::to_string(physics::kMaxBlockKinds));
    }
    if (!valid_scene_name(name)) {
      top.source().fail(
          line_of(*entry.key), path,
          "expected a block kind name of 1-64 letters, digits, '_' or '-', got '" + name + "'");
    }
    const toml::table* raw = entry.value->as_table();
    if (raw == nullptr) {
      top.source().fail(line_of(*entry.value), path,
                        "expected a table of the kind's keys, got " + type_phrase(*entry.value));
    }
    const Table table(top.source(), *raw, path,
                      {"half_extent", "mass", "friction", "robots_needed", "color", "channel"});
    const int index = static_cast<int>(world.block_kinds.size());
    BlockKindSpec spec;
    spec.name = name;
    spec.half_extent = table.vec2("half_extent", spec.half_extent, size_bounds());
    spec.mass = table.number("mass", spec.mass, mass_bounds());
    spec.friction = table.number("friction", spec.friction, Bounds::closed(0.0, kMaxFriction));
    spec.robots_needed =
        table.integer("robots_needed", spec.robots_needed, Bounds::closed(1, kMaxRobots));
    spec.color = read_color(table, "color", physics::default_block_color(name, index));
    const int default_channel = std::min(index, physics::kMaxBlobChannel);
    spec.channel =
        table.integer("channel", default_channel, Bounds::closed(0, physics::kMaxBlobChannel));
    channel_at.emplace_back(table.line_of("channel"), table.field("channel"));
    world.block_kinds.push_back(std::move(spec));
  }
  reject_shared_channels(top, world, channel_at);
}

namespace {

// The kind named `name`; A, B and C join the kinds with the defaults when the scene has no table
// for them. -1 when unknown.
int find_or_add_block_kind(WorldModel& world, const std::string& name) {
  for (std::size_t k = 0; k < world.block_kinds.size(); ++k) {
    if (world.block_kinds[k].name == name) return static_cast<int>(k);
  }
  if (std::find(std::begin(kUndeclaredKinds), std::end(kUndeclaredKinds), name) ==
          std::end(kUndeclaredKinds) ||
      world.block_kinds.size() >= static_cast<std::size_t>(physics::kMaxBlockKinds)) {
    return -1;
  }
  BlockKindSpec spec;
  const int index = static_cast<int>(world.block_kinds.size());
  spec.name = name;
  spec.color = physics::default_block_color(name, index);
  // Its index, or the lowest channel no declared kind has taken (fewer kinds than channels).
  spec.channel = index;
  if (physics::block_kind_of_channel(world.block_kinds, spec.channel) >= 0) {
    spec.channel = 0;
    while (physics::block_kind_of_channel(world.block_kinds, spec.channel) >= 0)
      ++spec.channel;
  }
  world.block_kinds.push_back(std::move(spec));
  return index;
}

std::string site_text(const SiteSpec& site) {
  if (site.angle == 0.0) return rect_text(site.area);
  return "centre " + format_vec(site.area.center) + ", half extent " +
         format_vec(site.area.half_extent) + " turned by " + format_number(site.angle) + " rad";
}

bool site_inside_arena(const SiteSpec& site, const WorldModel& world) {
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      const Vec2 corner =
          physics::rotate({sx * site.area.half_extent.x, sy * site.area.half_extent.y}, site.angle);
      const Vec2 p{site.area.center.x + corner.x, site.area.center.y + corner.y};
      if (!point_inside(p, arena_rect(world))) return false;
    }
  }
  return true;
}

void read_slots(const Table& top, const Table& table, SiteSpec& site) {
  const toml::array* slots = table.array("slot", "an array of tables ([[site.slot]])");
  if (slots == nullptr) return;
  if (slots->size() > static_cast<std::size_t>(kMaxSlots)) {
    fail_too_many(top, *slots, table.field("slot"), "slots", kMaxSlots);
  }
  for (std::size_t i = 0; i < slots->size(); ++i) {
    const Table slot_table =
        array_table(top.source(), (*slots)[i], table.field("slot") + "[" + std::to_string(i) + "]",
                    {"position", "order", "angle", "entry"});
    physics::SlotSpec slot;
    slot.position = slot_table.required_vec2("position");
    if (!physics::site_contains(site, slot.position, kGeometryTolerance)) {
      slot_table.fail("position", "slot " + format_vec(slot.position) +
                                      " must lie inside the site area (" + site_text(site) + ")");
    }
    slot.order = slot_table.integer("order", slot.order, Bounds::non_negative());
    slot.angle = wrapped_angle(slot_table.number("angle", slot.angle));
    if (slot_table.has("entry")) {
      const Vec2 entry =
          slot_table.required_vec2("entry", Bounds::closed(-kMaxArenaSide, kMaxArenaSide));
      const double length = std::hypot(entry.x, entry.y);
      if (length < 1e-9) {
        slot_table.fail("entry",
                        "expected a non-zero direction [dx, dy], got " + format_vec(entry));
      }
      slot.entry = {entry.x / length, entry.y / length};
    }
    site.slots.push_back(slot);
  }
}

SiteSpec read_site(const Table& top, const Table& table, const WorldModel& world) {
  SiteSpec site;
  const Table area = table.required_table("area", {"center", "half_extent", "angle"});
  site.area = read_rect(area);
  site.angle = wrapped_angle(area.number("angle", site.angle));
  if (!site_inside_arena(site, world)) {
    area.fail("center", "site area " + site_text(site) + " must lie inside " + arena_text(world));
  }
  site.tolerance =
      table.number("tolerance", site.tolerance, Bounds::open_closed(0.0, kMaxArenaSide));
  site.angle_tolerance = table.number("angle_tolerance", site.angle_tolerance,
                                      Bounds::closed(0.0, std::numbers::pi / 2.0));
  read_slots(top, table, site);
  return site;
}

}  // namespace

void read_sites(const Table& top, WorldModel& world) {
  const std::initializer_list<std::string_view> keys = {"area", "tolerance", "angle_tolerance",
                                                        "slot"};
  const toml::node* node = top.find("site");
  if (node == nullptr || !node->is_array()) {
    // One site: [site] (absent or of another type: the required table's own errors).
    world.sites.push_back(read_site(top, top.required_table("site", keys), world));
    return;
  }
  const toml::array& array = *node->as_array();
  if (array.empty()) top.fail("site", "expected at least one [[site]] table");
  if (array.size() > static_cast<std::size_t>(kMaxSites)) {
    fail_too_many(top, array, "site", "sites", kMaxSites);
  }
  for (std::size_t i = 0; i < array.size(); ++i) {
    const Table table =
        array_table(top.source(), array[i], "site[" + std::to_string(i) + "]", keys);
    world.sites.push_back(read_site(top, table, world));
  }
}

namespace {

// Where a block of `spec` may lie at its start: its region grown by the block's half extent.
Rect block_footprint(const physics::ObjectSpec& object, const BlockKindSpec& spec) {
  const Vec2 half = physics::turned_half_extent(spec.half_extent, object.angle);
  return {object.region.center,
          {object.region.half_extent.x + half.x, object.region.half_extent.y + half.y}};
}

std::string declared_kinds_text(const WorldModel& world) {
  std::string known;
  for (const BlockKindSpec& kind : world.block_kinds) {
    if (!known.empty()) known += ", ";
    known += "'" + kind.name + "'";
  }
  return known.empty() ? std::string("none") : known;
}

void check_start_region(const WorldModel& world, const physics::ObjectSpec& object,
                        const Table& region) {
  const Rect footprint = block_footprint(object, physics::kind_of(world, object));
  const std::string what = "object " + std::to_string(object.id) + "'s region with its block (" +
                           rect_text(footprint) + ")";
  if (!rect_inside(footprint, arena_rect(world))) {
    region.fail("center", what + " must lie inside " + arena_text(world));
  }
  for (std::size_t o = 0; o < world.obstacles.size(); ++o) {
    if (rects_overlap(footprint, world.obstacles[o])) {
      region.fail("center", what + " overlaps obstacle[" + std::to_string(o) + "] (" +
                                rect_text(world.obstacles[o]) + ")");
    }
  }
  for (const auto& other : world.objects) {
    const Rect other_footprint = block_footprint(other, physics::kind_of(world, other));
    if (rects_overlap(footprint, other_footprint)) {
      region.fail("center", what + " overlaps object " + std::to_string(other.id) + "'s (" +
                                rect_text(other_footprint) +
                                "): blocks could start on top of each other");
    }
  }
  for (const auto& robot : world.robots) {
    const double radius = world.robot_kinds[static_cast<std::size_t>(robot.kind)].radius;
    if (disc_overlaps_rect({robot.start.x, robot.start.y}, radius, footprint)) {
      region.fail("center", what + " overlaps robot " + std::to_string(robot.id) + "'s start");
    }
  }
}

void read_site_and_slot(const Table& table, const WorldModel& world, physics::ObjectSpec& object) {
  const auto site_count = static_cast<int>(world.sites.size());
  object.site = table.integer("site", 0);
  if (object.site < 0 || object.site >= site_count) {
    table.fail("site", "site " + std::to_string(object.site) + " is out of range: " +
                           (site_count == 1
                                ? std::string("the scene has one site, 0")
                                : "the scene's sites are 0.." + std::to_string(site_count - 1)));
  }
  const std::string site_name =
      site_count == 1 ? std::string("the site") : "site " + std::to_string(object.site);
  const auto slot_count = static_cast<int>(physics::site_of(world, object).slots.size());
  object.slot = table.required_integer("slot");
  if (object.slot < 0 || object.slot >= slot_count) {
    table.fail("slot", "slot " + std::to_string(object.slot) + " is out of range: " +
                           (slot_count == 0
                                ? site_name + " has no [[site.slot]]"
                                : site_name + "'s slots are 0.." + std::to_string(slot_count - 1)));
  }
}

}  // namespace

void read_objects(const Table& top, WorldModel& world) {
  const auto tables = read_dense_entries(top, "object", "objects", kMaxObjects,
                                         {"id", "name", "kind", "region", "site", "slot", "angle"});
  std::vector<std::vector<int>> slot_owner;
  for (const SiteSpec& site : world.sites)
    slot_owner.emplace_back(site.slots.size(), coord::kNone);
  for (std::size_t id = 0; id < tables.size(); ++id) {
    const Table& table = tables[id];
    physics::ObjectSpec object;
    object.id = static_cast<int>(id);
    const std::string kind_name = table.required_string("kind");
    object.kind = find_or_add_block_kind(world, kind_name);
    if (object.kind < 0) {
      table.fail("kind", "unknown block kind '" + kind_name +
                             "'; the scene's [block_kind.NAME] tables declare " +
                             declared_kinds_text(world) + " (A, B and C may be used undeclared)");
    }
    object.name = table.string("name", kind_name + std::to_string(id));
    if (object.name.empty()) table.fail("name", "expected a non-empty name");
    const Table region = table.required_table("region", {"center", "half_extent"});
    object.region.center = region.required_vec2("center");
    // A zero half extent pins the start position.
    object.region.half_extent = region.required_vec2("half_extent", distance_bounds());
    object.angle = wrapped_angle(table.number("angle", object.angle));
    check_start_region(world, object, region);
    read_site_and_slot(table, world, object);
    int& owner =
        slot_owner[static_cast<std::size_t>(object.site)][static_cast<std::size_t>(object.slot)];
    if (owner != coord::kNone) {
      table.fail("slot", "slot " + std::to_string(object.slot) + " is already object " +
                             std::to_string(owner) + "'s slot");
    }
    owner = object.id;
    world.objects.push_back(std::move(object));
  }
  reject_unreachable_slots(world, tables);
}

}  // namespace cobuild::sim::scene_detail
