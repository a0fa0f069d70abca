// `cobuild generate`'s scenes (scene_generate.hpp): the layout, the team's capability mix, the
// mission of a find and a push per block, written as a scene file.
#include "cobuild/sim/scene_generate.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "cobuild/coord/random.hpp"
#include "scene_text.hpp"

namespace cobuild::sim {
namespace {

using scene_text::id_list;
using scene_text::number;

constexpr const char* kKindNames[3] = {"A", "B", "C"};
constexpr int kNeeded[3] = {1, 2, 3};                // robots a block of each kind needs
constexpr double kHalfY[3] = {0.3, 0.4, 0.8};        // m, each kind's half size along y
constexpr double kSlotColumnX[3] = {0.9, 1.9, 2.9};  // m: A deepest, C at the mouth
constexpr double kSlotPitch[3] = {1.4, 1.4, 2.0};    // m between slots of one column
constexpr double kSiteMargin = 0.1;                  // m, a slot's block to its site's edge
constexpr double kSiteGap = 1.0;                     // m between sites along the wall
constexpr double kWallGap = 0.5;                     // m, the first and last site to the walls
constexpr double kRobotX = 4.5;                      // m, the team's first column
constexpr double kRobotPitch = 1.0;                  // m between robot starts
constexpr double kRobotWallGap = 1.0;                // m, robot starts to the walls
// Block cells: room for a crew on every side of any block (a C and its three pushers).
constexpr double kCellX = 3.0;          // m
constexpr double kCellY = 3.2;          // m
constexpr double kCellClearance = 2.2;  // m from a cell's centre to the walls and the team
constexpr double kRegionHalf = 0.2;     // m, a block's start region's half side
constexpr double kPillarMin = 0.2;      // m, a pillar's least half side
constexpr double kPillarMax = 0.5;      // m
constexpr double kMinSide = 10.0;       // m, the least auto-sized height
constexpr double kAspect = 4.0 / 3.0;   // the auto-sized arena's width over height, at most
constexpr int kMostSteps = 100000;      // a scene's run.max_steps at most
constexpr std::uint64_t kGenerateStream = 0x67656e;  // "gen": index of derive_seed

const char* const kPioneer =
    "[[robot_kind]]\nname = \"pioneer\"\nradius = 0.25\nmass = 9.0\nwheel_base = 0.33\n"
    "max_wheel_speed = 1.2\nmax_wheel_force = 25.0\nlateral_grip = 60.0\nbackdrive_force = 8.0\n\n"
    "[robot_kind.sonar]\ntransducers = 16\ncone = 0.26\nrays_per_cone = 3\nmin_range = 0.1\n"
    "max_range = 5.0\nnoise_stddev = 0.02\ndropout = 0.02\n\n"
    "[robot_kind.camera]\nfield_of_view = 1.0471975511965976\nmax_range = 6.0\n"
    "image_width = 320\nnoise_px = 1.0\nrange_noise = 0.05\n\n";

struct Object {
  int kind = 0;
  int site = 0;
  int slot = 0;  // within its site
  double x = 0.0, y = 0.0;
};

// The sites along the left wall: each holds its share of every kind, a column per kind.
struct SiteLayout {
  std::vector<std::array<int, 3>> counts;  // per site, blocks of each kind
  std::vector<double> centre_y;            // m
  std::vector<double> half_y;              // m
  double height = 0.0;                     // m the stack of sites needs, walls included
};

double column_height(int kind, int count) {
  return count == 0 ? 0.0 : (count - 1) * kSlotPitch[kind] + 2 * (kHalfY[kind] + kSiteMargin);
}

SiteLayout lay_out_sites(const GenerateParams& p) {
  SiteLayout sites;
  sites.counts.assign(static_cast<std::size_t>(p.sites), {0, 0, 0});
  // Round robin per kind: site s has blocks s, s + sites, ... of each kind.
  for (int kind = 0; kind < 3; ++kind) {
    for (int b = 0; b < p.blocks[kind]; ++b)
      ++sites.counts[static_cast<std::size_t>(b % p.sites)][kind];
  }
  double y = kWallGap;
  for (const auto& count : sites.counts) {
    double h = 0.0;
    for (int kind = 0; kind < 3; ++kind)
      h = std::max(h, column_height(kind, count[kind]));
    sites.centre_y.push_back(y + h / 2);
    sites.half_y.push_back(h / 2);
    y += h + kSiteGap;
  }
  sites.height = y - kSiteGap + kWallGap;
  return sites;
}

int robot_rows(double height) {
  return static_cast<int>(std::floor((height - 2 * kRobotWallGap) / kRobotPitch + 1e-9)) + 1;
}
int cell_rows(double height) {
  return static_cast<int>(std::floor((height - 2 * kCellClearance) / kCellY + 1e-9)) + 1;
}
double cells_x0(const GenerateParams& p, double height) {
  const int columns = (p.robots + robot_rows(height) - 1) / robot_rows(height);
  return kRobotX + (columns - 1) * kRobotPitch + kCellClearance;
}
// The width the layout needs at `height`: the team, then the cells of blocks and pillars.
double width_needed(const GenerateParams& p, double height) {
  const int cells = p.blocks[0] + p.blocks[1] + p.blocks[2] + p.obstacles;
  const int columns = (cells + cell_rows(height) - 1) / cell_rows(height);
  return std::ceil(cells_x0(p, height) + (columns - 1) * kCellX + kCellClearance);
}

std::string size_text(double width, double height) {
  return number(width) + " m x " + number(height) + " m";
}

// The arena: the given one if the layout fits it, else the lowest of about 4:3 that holds it.
std::array<double, 2> arena_size(const GenerateParams& p, const SiteLayout& sites) {
  const double least_height =
      std::max({std::ceil(sites.height), 2 * kCellClearance, 2 * kRobotWallGap + kRobotPitch});
  if (p.arena) {
    const auto [width, height] = *p.arena;
    if (height < least_height) {
      throw GenerateError("--arena", "--arena: a height of " + number(height) +
                                         " m is too low for " + std::to_string(p.sites) +
                                         " site(s) of these blocks along the wall: at least " +
                                         number(least_height) + " m");
    }
    if (width < width_needed(p, height)) {
      throw GenerateError("--arena", "--arena: " + size_text(width, height) +
                                         " is too narrow for " + std::to_string(p.robots) +
                                         " robots, " + "the blocks and pillars: at least " +
                                         number(width_needed(p, height)) +
                                         " m wide at that height");
    }
    return {width, height};
  }
  // The width needed falls as the height grows: the first height at which it is within the
  // aspect, or the largest side when none is.
  for (double height = std::max(kMinSide, least_height); height <= kGenerateMaxSide;
       height += 1.0) {
    const double width = std::max(width_needed(p, height), kMinSide);
    if (width <= kAspect * height ||
        (height + 1.0 > kGenerateMaxSide && width <= kGenerateMaxSide)) {
      return {width, height};
    }
  }
  throw GenerateError("--robots",
                      "--robots, --blocks, --obstacles, --sites: the layout needs an "
                      "arena larger than the scene format's " +
                          number(kGenerateMaxSide) + " m a side");
}

// Team sizes of each role from the mix by largest remainders; every block kind in the mission
// gets the robots it needs.
std::array<int, 3> team_of(const GenerateParams& p) {
  const double total = p.mix[0] + p.mix[1] + p.mix[2];
  std::array<int, 3> team{};
  std::array<double, 3> rest{};
  int given = 0;
  for (int r = 0; r < 3; ++r) {
    const double exact = p.robots * p.mix[r] / total;
    team[r] = static_cast<int>(std::floor(exact));
    rest[r] = exact - team[r];
    given += team[r];
  }
  for (; given < p.robots; ++given) {
    const auto most = std::max_element(rest.begin(), rest.end()) - rest.begin();
    ++team[most];
    rest[most] = -1.0;
  }
  const auto need = [&](int role, int robots, const std::string& what) {
    if (team[role] >= robots) return;
    throw GenerateError("--mix", "--mix: " + what + " need " + std::to_string(robots) +
                                     " robots with " + (role == 1 ? "prod_ac" : "prod_b") +
                                     ", the mix gives " + std::to_string(team[role]) + " of " +
                                     std::to_string(p.robots));
  };
  if (p.blocks[2] > 0) need(1, kNeeded[2], "the C blocks");
  if (p.blocks[0] > 0) need(1, kNeeded[0], "the A blocks");
  if (p.blocks[1] > 0) need(2, kNeeded[1], "the B blocks");
  return team;
}

// Robot i's role: the one furthest behind its share so far, so every part of the team has the mix.
std::vector<int> roles_of(const std::array<int, 3>& team, int robots) {
  std::vector<int> roles;
  std::array<int, 3> given{};
  for (int i = 0; i < robots; ++i) {
    int best = -1;
    double behind = -1e300;
    for (int r = 0; r < 3; ++r) {
      if (given[r] >= team[r]) continue;
      const double d = static_cast<double>(team[r]) * (i + 1) / robots - given[r];
      if (d > behind) {
        behind = d;
        best = r;
      }
    }
    ++given[best];
    roles.push_back(best);
  }
  return roles;
}

void check(const GenerateParams& p) {
  const int blocks = p.blocks[0] + p.blocks[1] + p.blocks[2];
  if (blocks < 1 || blocks > kGenerateMaxBlocks) {
    throw GenerateError("--blocks", "--blocks: expected 1.." + std::to_string(kGenerateMaxBlocks) +
                                        " blocks in all, got " + std::to_string(blocks));
  }
  if (p.sites > blocks) {
    throw GenerateError("--sites", "--sites: expected at most one site per block (" +
                                       std::to_string(blocks) + "), got " +
                                       std::to_string(p.sites));
  }
  if (p.mix[0] + p.mix[1] + p.mix[2] <= 0.0) {
    throw GenerateError("--mix", "--mix: expected a share above 0 for some role");
  }
}

}  // namespace

GeneratedScene generate_scene(const GenerateParams& p) {
  check(p);
  const std::array<int, 3> team = team_of(p);
  const SiteLayout sites = lay_out_sites(p);
  const auto [width, height] = arena_size(p, sites);
  const double sites_offset = (height - sites.height) / 2;  // m: the stack in the wall's middle
  coord::Rng rng(coord::derive_seed(p.seed, coord::Stream::scene, kGenerateStream));

  // Objects by kind (A's, then B's, then C's), each in the site and slot of the round robin.
  std::vector<Object> objects;
  std::vector<std::array<int, 3>> placed(sites.counts.size(), {0, 0, 0});
  for (int kind = 0; kind < 3; ++kind) {
    for (int b = 0; b < p.blocks[kind]; ++b) {
      Object o;
      o.kind = kind;
      o.site = b % p.sites;
      auto& count = placed[static_cast<std::size_t>(o.site)];
      o.slot = count[0] + count[1] + count[2];  // slots listed A's, then B's, then C's
      ++count[kind];
      objects.push_back(o);
    }
  }
  // The cells beyond the team: the pillars take cells drawn at random; the blocks the others,
  // nearest the sites first in the order they are built (A's, B's, C's), at random within a
  // column, so a block's way to its site never passes a block that waits for it.
  const int rows = cell_rows(height);
  const double x0 = cells_x0(p, height);
  const int columns =
      static_cast<int>(std::floor((width - kCellClearance - x0) / kCellX + 1e-9)) + 1;
  std::vector<int> cells(static_cast<std::size_t>(rows * columns));
  std::iota(cells.begin(), cells.end(), 0);
  for (std::size_t i = cells.size() - 1; i > 0; --i)
    std::swap(cells[i], cells[rng.below(i + 1)]);
  const auto pillars_end = cells.begin() + p.obstacles;
  std::stable_sort(pillars_end, cells.end(), [&](int a, int b) { return a / rows < b / rows; });
  std::vector<int> block_cells(pillars_end, cells.end());
  const double y0 = (height - (rows - 1) * kCellY) / 2;
  const auto cell_centre = [&](int cell) {
    return std::array<double, 2>{x0 + (cell / rows) * kCellX, y0 + (cell % rows) * kCellY};
  };
  for (std::size_t b = 0; b < objects.size(); ++b) {
    const auto at = cell_centre(block_cells[b]);
    objects[b].x = at[0];
    objects[b].y = at[1];
  }

  const auto share = [](double v) {  // as a flag takes it: 2 for 2.0, exact
    std::string text = scene_text::exact(v);
    if (text.size() > 2 && text.compare(text.size() - 2, 2, ".0") == 0)
      text.resize(text.size() - 2);
    return text;
  };
  std::string s = "# Written by: cobuild generate --robots " + std::to_string(p.robots) +
                  " --mix " + share(p.mix[0]) + "," + share(p.mix[1]) + "," + share(p.mix[2]) +
                  " --blocks " + std::to_string(p.blocks[0]) + "," + std::to_string(p.blocks[1]) +
                  "," + std::to_string(p.blocks[2]) + " --sites " + std::to_string(p.sites) +
                  (p.arena ? " --arena " + share(width) + "x" + share(height) : "") +
                  (p.range ? " --range " + share(*p.range) : "") + " --obstacles " +
                  std::to_string(p.obstacles) + " --seed " + std::to_string(p.seed) + " --name " +
                  p.name + "\n# The team: " + std::to_string(team[0]) + " finders, " +
                  std::to_string(team[1]) + " A/C pushers, " + std::to_string(team[2]) +
                  " B pushers.\n";
  s += "name = \"" + p.name + "\"\n";
  s += "capabilities = [\"blob_finder\", \"sonar\", \"prod_ac\", \"prod_b\"]\n\n";
  s += "[arena]\nwidth = " + scene_text::exact(width) + "\nheight = " + scene_text::exact(height) +
       "\n\n";
  for (std::size_t site = 0; site < sites.counts.size(); ++site) {
    const double centre_y = sites.centre_y[site] + sites_offset;
    s += "[[site]]\narea = { center = [1.8, " + number(centre_y) + "], half_extent = [1.5, " +
         number(sites.half_y[site]) + "] }\ntolerance = 0.25\n\n";
    for (int kind = 0; kind < 3; ++kind) {
      const int n = sites.counts[site][kind];
      for (int k = 0; k < n; ++k) {
        const double y = centre_y + (k - (n - 1) / 2.0) * kSlotPitch[kind];
        s += "[[site.slot]]\nposition = [" + number(kSlotColumnX[kind]) + ", " + number(y) +
             "]\norder = " + std::to_string(kind) + "\nentry = [-1.0, 0.0]\n\n";
      }
    }
  }
  for (int k = 0; k < p.obstacles; ++k) {
    const auto at = cell_centre(cells[static_cast<std::size_t>(k)]);
    const double hx = std::round(rng.uniform(kPillarMin, kPillarMax) * 20) / 20;
    const double hy = std::round(rng.uniform(kPillarMin, kPillarMax) * 20) / 20;
    s += "[[obstacle]]\ncenter = [" + number(at[0]) + ", " + number(at[1]) + "]\nhalf_extent = [" +
         number(hx) + ", " + number(hy) + "]\n\n";
  }
  s += kPioneer;
  s += scene_text::paper_block_kinds();
  for (std::size_t b = 0; b < objects.size(); ++b) {
    const Object& o = objects[b];
    s += "[[object]]\nid = " + std::to_string(b) + "\nname = \"" + kKindNames[o.kind] +
         std::to_string(b) + "\"\nkind = \"" + kKindNames[o.kind] + "\"\nregion = { center = [" +
         number(o.x) + ", " + number(o.y) + "], half_extent = [" + number(kRegionHalf) + ", " +
         number(kRegionHalf) + "] }\nsite = " + std::to_string(o.site) +
         "\nslot = " + std::to_string(o.slot) + "\n\n";
  }
  const std::vector<int> roles = roles_of(team, p.robots);
  const int robot_row_count = robot_rows(height);
  const double robots_y0 = (height - (std::min(p.robots, robot_row_count) - 1) * kRobotPitch) / 2;
  for (int i = 0; i < p.robots; ++i) {
    const char* const caps[3] = {"", ", \"prod_ac\"", ", \"prod_b\""};
    s += "[[robot]]\nid = " + std::to_string(i) +
         "\nkind = \"pioneer\"\ncapabilities = [\"blob_finder\", \"sonar\"" +
         caps[roles[static_cast<std::size_t>(i)]] + "]\nstart = [" +
         number(kRobotX + (i / robot_row_count) * kRobotPitch) + ", " +
         number(robots_y0 + (i % robot_row_count) * kRobotPitch) + ", 0.0]\n\n";
  }
  // A find per block (tasks 0..n-1), then a push per block (n..2n-1): a push hard-depends on its
  // find and soft on the pushes of its site's level below (B on A, C on B), the paper's order.
  const int n = static_cast<int>(objects.size());
  for (int b = 0; b < n; ++b) {
    s += "[[task]]\nid = " + std::to_string(b) + "\nname = \"find-" + kKindNames[objects[b].kind] +
         std::to_string(b) + "\"\nkind = \"find\"\nobject = " + std::to_string(b) +
         "\ncapabilities = [\"blob_finder\", \"sonar\"]\n\n";
  }
  for (int b = 0; b < n; ++b) {
    const Object& o = objects[static_cast<std::size_t>(b)];
    std::vector<int> soft;
    for (int below = o.kind - 1; below >= 0 && soft.empty(); --below) {
      for (int other = 0; other < n; ++other) {
        const Object& q = objects[static_cast<std::size_t>(other)];
        if (q.site == o.site && q.kind == below) soft.push_back(n + other);
      }
    }
    s += "[[task]]\nid = " + std::to_string(n + b) + "\nname = \"push-" + kKindNames[o.kind] +
         std::to_string(b) + "\"\nkind = \"push\"\nobject = " + std::to_string(b) + "\nhard = [" +
         std::to_string(b) + "]\n";
    if (!soft.empty()) s += "soft = " + id_list(soft) + "\n";
    s += std::string("capabilities = [\"blob_finder\", \"sonar\", ") +
         (o.kind == 1 ? "\"prod_b\"" : "\"prod_ac\"") +
         "]\nrobots = " + std::to_string(kNeeded[o.kind]) + "\n\n";
  }
  // 200 steps (the paper's) for its five blocks a site, 40 more per further block of the fullest.
  int fullest = 0;
  for (const auto& count : sites.counts)
    fullest = std::max(fullest, count[0] + count[1] + count[2]);
  const int steps = std::min(kMostSteps, 200 + 40 * std::max(0, fullest - 5));
  if (p.range) {
    s += "[radio]\nrange = " + scene_text::exact(*p.range) + "\nrange_limited = true\n\n";
  }
  // One query message per robot and step instead of one per task (robust batch_queries): a big
  // team's traffic grows with the team, not with the team times the tasks.
  s += "[agent.robust]\nbatch_queries = true\n\n";
  s += "[run]\nmax_steps = " + std::to_string(steps) + "\n";
  return GeneratedScene{s, width, height, team};
}

}  // namespace cobuild::sim
