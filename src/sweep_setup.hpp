#pragma once
// What a sweep's outputs depend on (the plan), how it is written to DIR/manifest.json, and how
// `sweep --resume`, `merge` and `report` read it back.
//
// manifest.json: {"cobuild_manifest": 1, "version", "command_line": [...], "host", "started",
// "finished" (UTC, ISO 8601; null while the sweep runs or after an interruption), "scene":
// {"path" (as given), "name", "hash" (FNV-1a 64 of the file), "copy": "scene.toml"}, "plan":
// {"scene_hash", "set": ["KEY=VALUE", ...], "backends", "variants" (null: the scene's),
// "grid": [{"key", "values"}], "losses", "failures", "runs", "seed_base", "fail_step" and
// "max_steps" (null: the scene's), "invariants"}, "shard": {"index", "count"}, "runs_total" (the
// whole plan), "runs_in_shard", "sources" (merge: the shard folders)}.
#include <optional>
#include <string>
#include <vector>

#include "cobuild/sim/scene_overrides.hpp"
#include "cobuild/sim/sweep.hpp"

namespace cobuild::sim {

struct SweepSetup {
  std::string scene_path;  // as given
  std::string scene_text;  // the file's bytes
  std::string scene_hash;
  std::vector<SceneOverride> sets;  // --set, in order
  std::optional<int> fail_step;     // --fail-step; unset: each scene's
  std::optional<int> max_steps;     // --max-steps; unset: each scene's
  SweepConfig config;               // backends and variants listed; point_base filled by load
  std::vector<Scene> scenes;        // per grid point
  int shard_index = 1;              // 1..shard_count
  int shard_count = 1;

  SweepContext context() const { return {&config, scenes, scene_hash}; }
  // The plan's runs of this shard: index i with i % count == index - 1.
  bool in_shard(std::size_t index) const {
    return static_cast<int>(index % static_cast<std::size_t>(shard_count)) == shard_index - 1;
  }
};

// Reads scene_path (scene_text, scene_hash) and loads the scene of every grid point with the sets
// and the point's values; fills config.point_base. Throws SceneError (the file) or
// SceneOverrideError (an override, naming it).
void load_setup_scenes(SweepSetup& setup);

// The --grid override of `axis` at `value`: origin "--grid KEY=V1,V2".
SceneOverride grid_override(const GridAxis& axis, const std::string& value);

struct SweepManifest {
  std::vector<std::string> command_line;
  std::string version;
  std::string host;
  std::string started;
  std::string finished;  // "" while running
  std::string scene_name;
  std::size_t runs_total = 0;
  std::size_t runs_in_shard = 0;
  std::vector<std::string> sources;
};

std::string manifest_text(const SweepSetup& setup, const SweepManifest& manifest);
// The plan part, canonical: two sweeps with equal plan text have the same runs and rows.
std::string plan_text(const SweepSetup& setup);
// Reads DIR/manifest.json into the plan fields of `setup` (scene_path becomes DIR/scene.toml,
// the copy) and `manifest`. Throws std::runtime_error naming the file.
void read_manifest(const std::string& dir, SweepSetup& setup, SweepManifest& manifest);

std::string utc_now();  // "2026-12-20T19:30:00Z"
std::string host_name();

}  // namespace cobuild::sim
