// Scene loading: the TOML scene format of scenes/*.toml (documented at the top of
// scenes/construction.toml) into a validated Scene. Every problem is one SceneError with file,
// line, field path and what was expected; the first problem found is the one reported.
#include "cobuild/sim/scene.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "scene_internal.hpp"
#include "scene_overrides.hpp"
#include "scene_toml.hpp"

namespace cobuild::sim {

namespace {

std::string error_text(const std::string& file, int line, const std::string& field,
                       const std::string& message) {
  std::string text = file;
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string&&.
  if (line > 0) {
    text += ':';
    text += std::to_string(line);
  }
  if (!field.empty()) {
    text += ": ";
    text += field;
  }
  text += ": ";
  text += message;
  // One line, whatever the file's keys and strings contain.
  std::string one_line;
  for (const char c : text) {
    if (c == '\n') {
      one_line += "\\n";
    } else if (c == '\r') {
      one_line += "\\r";
    } else {
      one_line += c;
    }
  }
  return one_line;
}

}  // namespace

SceneError::SceneError(std::string file, int line, std::string field, std::string message)
    : std::runtime_error(error_text(file, line, field, message)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)) {}

namespace scene_detail {

std::vector<Table> read_dense_entries(const Table& parent, std::string_view key,
                                      std::string_view noun_plural, int limit,
                                      std::initializer_list<std::string_view> known_keys) {
  const std::string what = "an array of tables ([[" + std::string(key) + "]])";
  const toml::array* array = parent.array(key, what);
  if (array == nullptr) return {};
  const Source& source = parent.source();
  const auto count = static_cast<int>(array->size());
  if (count > limit) {
    source.fail(line_of((*array)[static_cast<std::size_t>(limit)]),
                parent.field(key) + "[" + std::to_string(limit) + "]",
                "too many " + std::string(noun_plural) + ": " + std::to_string(count) +
                    ", cobuild's limit is " + std::to_string(limit));
  }
  std::vector<std::optional<Table>> by_id(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const std::string path = parent.field(key) + "[" + std::to_string(i) + "]";
    Table entry = array_table(source, (*array)[static_cast<std::size_t>(i)], path, known_keys);
    const int id = entry.required_integer("id");
    if (id < 0 || id >= count) {
      entry.fail("id", "id " + std::to_string(id) + " is out of range: the " +
                           std::to_string(count) + " " + std::string(noun_plural) +
                           " must have the dense ids 0.." + std::to_string(count - 1) +
                           " (in any order)");
    }
    auto& slot = by_id[static_cast<std::size_t>(id)];
    if (slot.has_value()) {
      entry.fail("id", "duplicate id " + std::to_string(id) + " (" + slot->path() + " at line " +
                           std::to_string(slot->line()) + " has it too)");
    }
    slot = entry;
  }
  // `count` distinct ids in 0..count-1 fill every slot.
  std::vector<Table> tables;
  tables.reserve(by_id.size());
  for (auto& entry : by_id)
    tables.push_back(*entry);
  return tables;
}

int element_line(const Table& table, std::string_view key, std::size_t index) {
  const toml::node* node = table.find(key);
  if (node == nullptr) return table.line();
  const toml::array* array = node->as_array();
  if (array == nullptr || index >= array->size()) return line_of(*node);
  return line_of((*array)[index]);
}

std::string element_field(const Table& table, std::string_view key, std::size_t index) {
  return table.field(key) + "[" + std::to_string(index) + "]";
}

}  // namespace scene_detail

namespace {

using namespace scene_detail;
using coord::Vec2;
using physics::Rect;
using physics::WorldModel;

void read_arena(const Table& top, WorldModel& world) {
  const Table arena = top.required_table("arena", {"width", "height"});
  const auto side = Bounds::open_closed(0.0, kMaxArenaSide);
  world.width = arena.required_number("width", side);
  world.height = arena.required_number("height", side);
}

void read_obstacles(const Table& top, WorldModel& world) {
  const toml::array* array = top.array("obstacle", "an array of tables ([[obstacle]])");
  if (array == nullptr) return;
  if (array->size() > static_cast<std::size_t>(kMaxObstacles)) {
    fail_too_many(top, *array, "obstacle", "obstacles", kMaxObstacles);
  }
  for (std::size_t i = 0; i < array->size(); ++i) {
    const Table table =
        array_table(top.source(), (*array)[i], "obstacle[" + std::to_string(i) + "]",
                    {"center", "half_extent"});
    const Rect rect = read_rect(table);
    if (!rect_inside(rect, arena_rect(world))) {
      table.fail("center", "obstacle " + rect_text(rect) + " must lie inside " + arena_text(world));
    }
    world.obstacles.push_back(rect);
  }
}

void read_sonar(const Table& kind, physics::SonarSpec& sonar) {
  const auto table = kind.table("sonar", {"transducers", "cone", "rays_per_cone", "min_range",
                                          "max_range", "noise_stddev", "dropout"});
  if (!table) return;
  sonar.transducers =
      table->integer("transducers", sonar.transducers, Bounds::closed(1, kMaxSonarTransducers));
  sonar.cone = table->number("cone", sonar.cone, Bounds::open_closed(0.0, std::numbers::pi));
  sonar.rays_per_cone =
      table->integer("rays_per_cone", sonar.rays_per_cone, Bounds::closed(1, kMaxRaysPerCone));
  sonar.min_range = table->number("min_range", sonar.min_range, distance_bounds());
  sonar.max_range = table->number("max_range", sonar.max_range, size_bounds());
  if (sonar.max_range <= sonar.min_range) {
    table->fail("max_range", "expected max_range > min_range (" + format_number(sonar.min_range) +
                                 "), got " + format_number(sonar.max_range));
  }
  sonar.noise_stddev = table->number("noise_stddev", sonar.noise_stddev, distance_bounds());
  sonar.dropout = table->number("dropout", sonar.dropout, Bounds::closed(0.0, 1.0));
}

void read_camera(const Table& kind, physics::BlobFinderSpec& camera) {
  const auto table = kind.table(
      "camera", {"field_of_view", "max_range", "image_width", "noise_px", "range_noise"});
  if (!table) return;
  // A pinhole camera's field of view is below pi.
  camera.field_of_view =
      table->number("field_of_view", camera.field_of_view, Bounds::open(0.0, std::numbers::pi));
  camera.max_range = table->number("max_range", camera.max_range, size_bounds());
  camera.image_width =
      table->integer("image_width", camera.image_width, Bounds::closed(1, kMaxImageWidth));
  camera.noise_px = table->number("noise_px", camera.noise_px, Bounds::closed(0.0, kMaxImageWidth));
  camera.range_noise = table->number("range_noise", camera.range_noise, distance_bounds());
}

void read_robot_kinds(const Table& top, WorldModel& world) {
  const toml::array* array = top.array("robot_kind", "an array of tables ([[robot_kind]])");
  if (array == nullptr || array->empty()) {
    top.fail_missing("robot_kind", "at least one [[robot_kind]] table");
  }
  if (array->size() > static_cast<std::size_t>(kMaxRobotKinds)) {
    fail_too_many(top, *array, "robot_kind", "robot kinds", kMaxRobotKinds);
  }
  for (std::size_t i = 0; i < array->size(); ++i) {
    const Table table =
        array_table(top.source(), (*array)[i], "robot_kind[" + std::to_string(i) + "]",
                    {"name", "radius", "mass", "wheel_base", "max_wheel_speed", "max_wheel_force",
                     "lateral_grip", "backdrive_force", "sonar", "camera"});
    physics::RobotKind kind;
    kind.name = table.required_string("name");
    if (kind.name.empty()) table.fail("name", "expected a non-empty name");
    for (const auto& other : world.robot_kinds) {
      if (other.name == kind.name) {
        table.fail("name", "duplicate robot kind name '" + kind.name + "'");
      }
    }
    kind.radius = table.number("radius", kind.radius, size_bounds());
    kind.mass = table.number("mass", kind.mass, mass_bounds());
    kind.wheel_base = table.number("wheel_base", kind.wheel_base, size_bounds());
    if (kind.wheel_base > 2 * kind.radius) {
      table.fail("wheel_base", "expected a wheel base within the body's diameter (<= " +
                                   format_number(2 * kind.radius) + "), got " +
                                   format_number(kind.wheel_base));
    }
    kind.max_wheel_speed = table.number("max_wheel_speed", kind.max_wheel_speed, speed_bounds());
    kind.max_wheel_force = table.number("max_wheel_force", kind.max_wheel_force, force_bounds());
    kind.lateral_grip = table.number("lateral_grip", kind.lateral_grip, force_bounds());
    kind.backdrive_force =
        table.number("backdrive_force", kind.backdrive_force, Bounds::closed(0.0, kMaxForce));
    read_sonar(table, kind.sonar);
    read_camera(table, kind.camera);
    world.robot_kinds.push_back(std::move(kind));
  }
}

void read_robots(const Table& top, WorldModel& world, std::vector<coord::RobotSpec>& team,
                 const CapabilityNames& capabilities) {
  const auto tables = read_dense_entries(top, "robot", "robots", kMaxRobots,
                                         {"id", "kind", "capabilities", "start"});
  if (tables.empty()) top.fail_missing("robot", "at least one [[robot]] table");
  for (std::size_t id = 0; id < tables.size(); ++id) {
    const Table& table = tables[id];
    physics::RobotPlacement robot;
    robot.id = static_cast<int>(id);
    const std::string kind_name = table.required_string("kind");
    const auto kind = std::find_if(world.robot_kinds.begin(), world.robot_kinds.end(),
                                   [&](const auto& k) { return k.name == kind_name; });
    if (kind == world.robot_kinds.end()) {
      std::string known;
      for (const auto& k : world.robot_kinds) {
        if (!known.empty()) known += ", ";
        known += "'" + k.name + "'";
      }
      table.fail("kind", "unknown robot kind '" + kind_name +
                             "'; the scene's [[robot_kind]] names are " + known);
    }
    robot.kind = static_cast<int>(kind - world.robot_kinds.begin());
    robot.caps = read_capabilities(table, "capabilities", capabilities);
    const auto start =
        read_numbers(table.source(), table.required("start", "an array [x, y, theta]"),
                     table.field("start"), 3, "[x, y, theta]", Bounds::any());
    robot.start = {start[0], start[1], wrapped_angle(start[2])};
    const Vec2 position{robot.start.x, robot.start.y};
    const double radius = kind->radius;
    const Rect inner{{world.width / 2, world.height / 2},
                     {world.width / 2 - radius, world.height / 2 - radius}};
    if (inner.half_extent.x < 0 || inner.half_extent.y < 0 || !point_inside(position, inner)) {
      table.fail("start", "robot " + std::to_string(id) + " at " + format_vec(position) +
                              " (radius " + format_number(radius) + ") must lie inside " +
                              arena_text(world));
    }
    for (std::size_t o = 0; o < world.obstacles.size(); ++o) {
      if (disc_overlaps_rect(position, radius, world.obstacles[o])) {
        table.fail("start", "robot " + std::to_string(id) + " at " + format_vec(position) +
                                " overlaps obstacle[" + std::to_string(o) + "] (" +
                                rect_text(world.obstacles[o]) + ")");
      }
    }
    for (const auto& other : world.robots) {
      const double other_radius = world.robot_kinds[static_cast<std::size_t>(other.kind)].radius;
      const double dx = other.start.x - position.x;
      const double dy = other.start.y - position.y;
      if (std::hypot(dx, dy) < radius + other_radius - kGeometryTolerance) {
        table.fail("start", "robot " + std::to_string(id) + " at " + format_vec(position) +
                                " overlaps robot " + std::to_string(other.id) + " at " +
                                format_vec({other.start.x, other.start.y}));
      }
    }
    world.robots.push_back(robot);
    team.push_back({robot.id, robot.caps});
  }
}

void read_world_params(const Table& top, physics::WorldParams& params) {
  const auto table = top.table("world", {"step_duration", "physics_dt", "robot_speed", "push_speed",
                                         "sensor_range", "block_search_time"});
  if (!table) return;
  params.step_duration = table->number("step_duration", params.step_duration,
                                       Bounds::closed(kMinDuration, kMaxStepDuration));
  params.physics_dt =
      table->number("physics_dt", params.physics_dt, Bounds::closed(kMinDuration, kMaxPhysicsDt));
  const double substeps = std::round(params.step_duration / params.physics_dt);
  if (substeps < 1 ||
      std::abs(substeps * params.physics_dt - params.step_duration) > kStepMultipleTolerance) {
    table->fail("physics_dt", "expected step_duration (" + format_number(params.step_duration) +
                                  " s) to be a whole multiple of physics_dt within 1e-9 s, got " +
                                  format_number(params.physics_dt) + " s");
  }
  if (substeps > kMaxSubsteps) {
    table->fail("physics_dt", "at most " + std::to_string(kMaxSubsteps) +
                                  " physics sub-steps per step (cobuild's limit), got " +
                                  format_number(substeps));
  }
  params.robot_speed = table->number("robot_speed", params.robot_speed, speed_bounds());
  params.push_speed = table->number("push_speed", params.push_speed, speed_bounds());
  params.sensor_range = table->number("sensor_range", params.sensor_range,
                                      Bounds::open_closed(0.0, 2 * kMaxArenaSide));
  params.block_search_time = table->number("block_search_time", params.block_search_time,
                                           Bounds::closed(0.0, kMaxSearchTime));
}

void read_run_setup(const Table& top, Scene& scene) {
  read_radio(top, scene.radio);
  read_faults(top, static_cast<int>(scene.team.size()), scene.faults);
  // A value a --set put in the tree was parsed from the flag's own text, which is its source:
  // errors found later name that flag, not a line of the file.
  auto note = [&](const toml::node& node, int& line, std::string& flag) {
    const auto& from = node.source().path;
    if (from != nullptr && *from != top.source().file()) {
      flag = *from;
    } else {
      line = line_of(node);
    }
  };
  SetupLines& lines = scene.lines;
  if (const toml::table* faults = top.raw()["faults"].as_table()) {
    if (const toml::node* node = faults->get("failures")) {
      note(*node, lines.failures, lines.failures_flag);
    }
    if (const toml::node* node = faults->get("fail_step")) {
      note(*node, lines.fail_step, lines.fail_step_flag);
    }
  }
  if (const auto run = top.table("run", {"max_steps"})) {
    // cobuild's limit: at most 100000 steps per run.
    scene.limits.max_steps =
        run->integer("max_steps", scene.limits.max_steps, Bounds::closed(1, kMaxSteps));
    if (const toml::node* node = run->find("max_steps")) {
      note(*node, lines.max_steps, lines.max_steps_flag);
    }
  }
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& path_for_errors) {
  return parse_scene(text, path_for_errors, {});
}

Scene parse_scene(const std::string& text, const std::string& path_for_errors,
                  std::span<const SceneOverride> overrides) {
  if (const auto problem = scene_detail::find_unsafe_toml(text)) {
    throw SceneError(path_for_errors, problem->line, "toml", problem->message);
  }
  toml::table root;
  try {
    root = toml::parse(text, path_for_errors);
  } catch (const toml::parse_error& error) {
    throw SceneError(path_for_errors, static_cast<int>(error.source().begin.line), "toml",
                     "malformed TOML: " + std::string(error.description()));
  }
  scene_detail::apply_overrides(root, overrides);
  const Source source(path_for_errors);
  const Table top(source, root, "",
                  {"name", "capabilities", "arena", "obstacle", "robot_kind", "robot", "block_kind",
                   "object", "site", "task", "radio", "faults", "run", "world", "agent", "box2d"});
  Scene scene;
  scene.path = path_for_errors;
  scene.name = top.required_string("name");
  if (scene.name.empty()) top.fail("name", "expected a non-empty scene name");

  const CapabilityNames capabilities = read_capability_names(top);
  read_arena(top, scene.world);
  read_obstacles(top, scene.world);
  read_robot_kinds(top, scene.world);
  read_robots(top, scene.world, scene.team, capabilities);
  read_block_kinds(top, scene.world);
  read_sites(top, scene.world);
  read_objects(top, scene.world);
  scene.mission = read_mission(top, scene.world, scene.team, capabilities);
  read_world_params(top, scene.world.params);
  read_agent(top, scene.agent);
  read_behaviour(top, scene.world.behaviour);
  read_run_setup(top, scene);
  return scene;
}

Scene load_scene(const std::string& path) {
  return load_scene(path, {});
}

Scene load_scene(const std::string& path, std::span<const SceneOverride> overrides) {
  std::error_code status_error;
  if (std::filesystem::is_directory(path, status_error)) {
    throw SceneError(path, 0, "", "is a directory, expected a scene file (.toml)");
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw SceneError(path, 0, "",
                     std::string("cannot open the scene file: ") + std::strerror(errno));
  }
  // Read at most one byte past the limit, so /dev/zero or a huge file stops there.
  std::string text(kMaxFileBytes + 1, '\0');
  file.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (file.bad()) throw SceneError(path, 0, "", "cannot read the scene file");
  text.resize(static_cast<std::size_t>(file.gcount()));
  if (text.size() > kMaxFileBytes) {
    throw SceneError(path, 0, "",
                     "the scene file is larger than " + std::to_string(kMaxFileBytes) +
                         " bytes, cobuild's limit");
  }
  return parse_scene(text, path, overrides);
}

}  // namespace cobuild::sim
