#pragma once
// `cobuild generate`: a valid scene file from a few parameters, so a scale series is one command.
// The scene is the construction mission grown: the paper's robot (its sonar and camera) and its
// block kinds A, B, C (1, 2 and 3 robots), sites against the arena's left wall filled in the
// paper's order (A deepest, then B, then C at the mouth), the team on a grid in front of them,
// the blocks (and pillars) on a grid beyond.
#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace cobuild::sim {

struct GenerateParams {
  std::string name = "generated";
  int robots = 10;
  // Shares of the team (any non-negative weights, not all 0): finders (blob_finder, sonar),
  // pushers of A and C (and prod_ac), pushers of B (and prod_b). The paper's team is 2, 4, 3.
  std::array<double, 3> mix = {2.0, 4.0, 3.0};
  std::array<int, 3> blocks = {1, 3, 1};  // of kinds A, B, C
  int sites = 1;
  // m, width and height; none: the smallest arena of about 4:3 that holds the layout.
  std::optional<std::array<double, 2>> arena;
  int obstacles = 0;  // pillars among the blocks
  // m: radios that reach this far and no further ([radio] range_limited); none: global broadcast.
  std::optional<double> range;
  std::uint64_t seed = 1;  // where blocks and pillars go, and the pillars' sizes
};

// Parameters that cannot make a valid scene: `flag` is the one to blame ("--mix").
struct GenerateError : std::runtime_error {
  GenerateError(std::string flag_name, const std::string& what)
      : std::runtime_error(what), flag(std::move(flag_name)) {}
  std::string flag;
};

struct GeneratedScene {
  std::string text;                     // the scene file
  double width = 0.0;                   // m, the arena's
  double height = 0.0;                  // m
  std::array<int, 3> team = {0, 0, 0};  // finders, A/C pushers, B pushers
};

// Throws GenerateError. The same parameters give the same text.
GeneratedScene generate_scene(const GenerateParams& params);

// The generator's limits (the scene loader's: robots, objects, sites, obstacles).
inline constexpr int kGenerateMaxRobots = 1024;
inline constexpr int kGenerateMaxBlocks = 4096;  // all kinds together
inline constexpr int kGenerateMaxSites = 1024;
inline constexpr int kGenerateMaxObstacles = 4096;
inline constexpr double kGenerateMaxSide = 1000.0;  // m
inline constexpr double kGenerateMinRange = 0.01;   // m, --range
inline constexpr double kGenerateMaxRange = 1e6;    // m, the scene's radio.range at most

}  // namespace cobuild::sim
