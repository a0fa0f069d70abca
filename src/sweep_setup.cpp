#include "sweep_setup.hpp"

#include <unistd.h>

#include <charconv>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "json.hpp"
#include "text_join.hpp"

namespace cobuild::sim {
namespace {

std::string shortest(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

json::Value strings(const std::vector<std::string>& values) {
  json::Value array = json::Value::array();
  for (const std::string& value : values)
    array.items.push_back(json::Value::of(value));
  return array;
}

json::Value optional_int(const std::optional<int>& value) {
  return value ? json::Value::number(std::to_string(*value)) : json::Value{};
}

json::Value plan_value(const SweepSetup& setup) {
  const SweepConfig& c = setup.config;
  json::Value plan = json::Value::object();
  plan.add("scene_hash", json::Value::of(setup.scene_hash));
  std::vector<std::string> sets;
  for (const SceneOverride& o : setup.sets)
    sets.push_back(o.key + "=" + o.value);
  plan.add("set", strings(sets));
  json::Value backends = json::Value::array();
  for (BackendKind backend : sweep_backends(c))
    backends.items.push_back(json::Value::of(std::string(backend_name(backend))));
  plan.add("backends", backends);
  json::Value variants = json::Value::array();
  for (const auto& variant : sweep_variants(c)) {
    variants.items.push_back(
        variant ? json::Value::of(std::string(coord::protocol_variant_name(*variant)))
                : json::Value{});
  }
  plan.add("variants", variants);
  json::Value grid = json::Value::array();
  for (const GridAxis& axis : c.grid) {
    json::Value entry = json::Value::object();
    entry.add("key", json::Value::of(axis.key)).add("values", strings(axis.values));
    grid.items.push_back(entry);
  }
  plan.add("grid", grid);
  json::Value losses = json::Value::array();
  for (double loss : c.losses)
    losses.items.push_back(json::Value::number(shortest(loss)));
  plan.add("losses", losses);
  json::Value failures = json::Value::array();
  for (int f : c.failures)
    failures.items.push_back(json::Value::number(std::to_string(f)));
  plan.add("failures", failures);
  plan.add("runs", json::Value::number(std::to_string(c.runs)));
  plan.add("seed_base", json::Value::number(std::to_string(c.seed_base)));
  plan.add("fail_step", optional_int(setup.fail_step));
  plan.add("max_steps", optional_int(setup.max_steps));
  plan.add("invariants", json::Value::of(c.base.check_invariants));
  return plan;
}

double number_of(const json::Value& value, const std::string& what) {
  double out = 0.0;
  const auto result =
      std::from_chars(value.text.data(), value.text.data() + value.text.size(), out);
  if (value.kind != json::Value::Kind::number ||
      result.ptr != value.text.data() + value.text.size()) {
    throw std::runtime_error("expected numbers in '" + what + "'");
  }
  return out;
}

std::optional<int> read_optional_int(const json::Value& object, const std::string& key) {
  const json::Value* value = object.find(key);
  if (value == nullptr || value->is_null()) return std::nullopt;
  return static_cast<int>(json::integer_field(object, key));
}

void read_plan(const json::Value& plan, SweepSetup& setup) {
  using Kind = json::Value::Kind;
  SweepConfig& c = setup.config;
  setup.scene_hash = json::string_field(plan, "scene_hash");
  setup.sets.clear();
  for (const json::Value& text : json::field(plan, "set", Kind::array).items)
    setup.sets.push_back(parse_scene_override("--set", text.text));
  c.backends.clear();
  for (const json::Value& name : json::field(plan, "backends", Kind::array).items) {
    if (name.text == "kinematic") {
      c.backends.push_back(BackendKind::kinematic);
    } else if (name.text == "box2d") {
      c.backends.push_back(BackendKind::box2d);
    } else {
      throw std::runtime_error("unknown backend '" + name.text + "'");
    }
  }
  c.variants.clear();
  for (const json::Value& name : json::field(plan, "variants", Kind::array).items) {
    if (name.is_null()) {
      c.variants.emplace_back();
    } else if (name.text == "paper") {
      c.variants.emplace_back(coord::ProtocolVariant::paper);
    } else if (name.text == "robust") {
      c.variants.emplace_back(coord::ProtocolVariant::robust);
    } else {
      throw std::runtime_error("unknown variant '" + name.text + "'");
    }
  }
  c.grid.clear();
  for (const json::Value& entry : json::field(plan, "grid", Kind::array).items) {
    GridAxis axis{json::string_field(entry, "key"), {}};
    for (const json::Value& value : json::field(entry, "values", Kind::array).items)
      axis.values.push_back(value.text);
    c.grid.push_back(axis);
  }
  c.losses.clear();
  for (const json::Value& loss : json::field(plan, "losses", Kind::array).items)
    c.losses.push_back(number_of(loss, "losses"));
  c.failures.clear();
  for (const json::Value& f : json::field(plan, "failures", Kind::array).items)
    c.failures.push_back(static_cast<int>(number_of(f, "failures")));
  c.runs = static_cast<int>(json::integer_field(plan, "runs"));
  c.seed_base = json::unsigned_field(plan, "seed_base");
  setup.fail_step = read_optional_int(plan, "fail_step");
  setup.max_steps = read_optional_int(plan, "max_steps");
  c.base.check_invariants = json::field(plan, "invariants", Kind::boolean).boolean;
}

std::string read_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error("cannot read '" + path + "'");
  std::ostringstream text;
  text << file.rdbuf();
  return std::move(text).str();
}

}  // namespace

SceneOverride grid_override(const GridAxis& axis, const std::string& value) {
  std::string values;
  for (const std::string& v : axis.values)
    append_joined(values, ",", v);
  return {"--grid " + axis.key + "=" + values, axis.key, value};
}

void load_setup_scenes(SweepSetup& setup) {
  setup.scene_text = read_file(setup.scene_path);
  setup.scene_hash = content_hash(setup.scene_text);
  SweepConfig& c = setup.config;
  setup.scenes.clear();
  c.point_base.clear();
  const bool invariants = c.base.check_invariants;
  for (std::size_t point = 0; point < grid_points(c); ++point) {
    std::vector<SceneOverride> overrides = setup.sets;
    const std::vector<std::string> values = grid_values(c, point);
    for (std::size_t a = 0; a < c.grid.size(); ++a)
      overrides.push_back(grid_override(c.grid[a], values[a]));
    setup.scenes.push_back(load_scene_with(setup.scene_path, overrides));
    RunConfig base = default_config(setup.scenes.back());
    if (setup.fail_step) base.fail_step = *setup.fail_step;
    if (setup.max_steps) base.max_steps = *setup.max_steps;
    base.check_invariants = invariants;
    c.point_base.push_back(base);
  }
  c.base = c.point_base.front();
}

std::string plan_text(const SweepSetup& setup) {
  return json::write(plan_value(setup));
}

std::string manifest_text(const SweepSetup& setup, const SweepManifest& manifest) {
  json::Value root = json::Value::object();
  root.add("cobuild_manifest", json::Value::number("1"));
  root.add("version", json::Value::of(manifest.version));
  root.add("command_line", strings(manifest.command_line));
  root.add("host", json::Value::of(manifest.host));
  root.add("started", json::Value::of(manifest.started));
  root.add("finished",
           manifest.finished.empty() ? json::Value{} : json::Value::of(manifest.finished));
  json::Value scene = json::Value::object();
  scene.add("path", json::Value::of(setup.scene_path))
      .add("name", json::Value::of(manifest.scene_name))
      .add("hash", json::Value::of(setup.scene_hash))
      .add("copy", json::Value::of("scene.toml"));
  root.add("scene", scene);
  root.add("plan", plan_value(setup));
  json::Value shard = json::Value::object();
  shard.add("index", json::Value::number(std::to_string(setup.shard_index)))
      .add("count", json::Value::number(std::to_string(setup.shard_count)));
  root.add("shard", shard);
  root.add("runs_total", json::Value::number(std::to_string(manifest.runs_total)));
  root.add("runs_in_shard", json::Value::number(std::to_string(manifest.runs_in_shard)));
  root.add("sources", strings(manifest.sources));
  return json::write(root);
}

void read_manifest(const std::string& dir, SweepSetup& setup, SweepManifest& manifest) {
  using Kind = json::Value::Kind;
  const std::string path = (std::filesystem::path(dir) / "manifest.json").string();
  try {
    const json::Value root = json::parse(read_file(path));
    if (json::integer_field(root, "cobuild_manifest") != 1) {
      throw std::runtime_error("expected cobuild_manifest 1");
    }
    manifest.version = json::string_field(root, "version");
    manifest.command_line.clear();
    for (const json::Value& arg : json::field(root, "command_line", Kind::array).items)
      manifest.command_line.push_back(arg.text);
    manifest.host = json::string_field(root, "host");
    manifest.started = json::string_field(root, "started");
    const json::Value* finished = root.find("finished");
    manifest.finished = finished != nullptr && !finished->is_null() ? finished->text : "";
    manifest.scene_name = json::string_field(json::field(root, "scene", Kind::object), "name");
    read_plan(json::field(root, "plan", Kind::object), setup);
    const json::Value& shard = json::field(root, "shard", Kind::object);
    setup.shard_index = static_cast<int>(json::integer_field(shard, "index"));
    setup.shard_count = static_cast<int>(json::integer_field(shard, "count"));
    if (setup.shard_count < 1 || setup.shard_index < 1 || setup.shard_index > setup.shard_count) {
      throw std::runtime_error("expected a shard index in 1..count");
    }
    manifest.runs_total = json::unsigned_field(root, "runs_total");
    manifest.runs_in_shard = json::unsigned_field(root, "runs_in_shard");
    manifest.sources.clear();
    for (const json::Value& source : json::field(root, "sources", Kind::array).items)
      manifest.sources.push_back(source.text);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  setup.scene_path = (std::filesystem::path(dir) / "scene.toml").string();
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

std::string host_name() {
  char buffer[256] = {};
  if (gethostname(buffer, sizeof buffer - 1) != 0) return "";
  return buffer;
}

}  // namespace cobuild::sim
