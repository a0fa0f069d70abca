// Torture missions: random and feasible by construction, written as scene files (docs/torture.md).
#include <algorithm>
#include <cmath>
#include <string>

#include "cobuild/coord/random.hpp"
#include "cobuild/sim/torture.hpp"
#include "scene_text.hpp"

namespace cobuild::sim {
namespace {

// The scene's fixed parts: block kinds A, B, C (1, 2, 3 robots), the slot column of the site.
constexpr int kNeeded[3] = {1, 2, 3};
constexpr double kSlotPitch = 2.0;   // m between slot centres (a C block is 1.6 m tall)
constexpr double kSiteX = 1.6;       // m, the slot column
constexpr double kRegionHalf = 0.5;  // m, an object's search region's half side
constexpr double kRegionGapX = 2.0;  // m between region centres in x (or in y:)
constexpr double kRegionGapY = 2.8;  // m
// m from a region's centre to the walls: room for a crew on every side of any block.
constexpr double kWallClearance = 2.2;
constexpr double kRobotPitch = 0.8;                   // m between robot starts
constexpr std::uint64_t kTortureStream = 0x746f7274;  // "tort": index of derive_seed

int slot_rows(double height) {
  return std::max(1, static_cast<int>(std::floor((height - 1.0) / kSlotPitch)));
}

double round_to(double value, double step) {
  return std::round(value / step) * step;
}

void generate_team(coord::Rng& rng, TortureMission& m, const TortureRanges& r, int crew) {
  const int lo = std::max(r.min_robots, crew);
  const int count =
      lo +
      static_cast<int>(rng.below(static_cast<std::uint64_t>(std::max(0, r.max_robots - lo) + 1)));
  for (int i = 0; i < count; ++i) {
    TortureRobot robot;
    robot.eye = rng.chance(0.7);
    robot.arm = rng.chance(0.8);
    robot.lift = rng.chance(0.4);
    // Two columns of starts in the arena's middle.
    robot.x = 4.0 + (i % 2) * 1.0;
    robot.y = 1.0 + (i / 2) * kRobotPitch * 2.0 + (i % 2) * kRobotPitch;
    m.robots.push_back(robot);
  }
  m.robots[0].eye = true;
  // Enough arms for the biggest crew: the first `crew` robots get one.
  for (int i = 0; i < crew; ++i)
    m.robots[static_cast<std::size_t>(i)].arm = true;
}

// Regions apart by a C block's extents (the loader checks each region grown by its block), inside
// the arena's right part; returns false when no room is found.
bool place_object(coord::Rng& rng, const TortureMission& m, TortureObject& object) {
  const double x_lo = std::max(6.6, m.width * 0.45);
  const double x_hi = m.width - kWallClearance;
  for (int attempt = 0; attempt < 200; ++attempt) {
    object.x = round_to(rng.uniform(x_lo, x_hi), 0.1);
    object.y = round_to(rng.uniform(kWallClearance, m.height - kWallClearance), 0.1);
    bool clear = true;
    for (const TortureObject& other : m.objects) {
      clear = clear && (std::abs(other.x - object.x) >= kRegionGapX ||
                        std::abs(other.y - object.y) >= kRegionGapY);
    }
    if (clear) return true;
  }
  return false;
}

void generate_tasks(coord::Rng& rng, TortureMission& m, const TortureRanges& r) {
  std::vector<int> pushes;  // task indices
  for (std::size_t o = 0; o < m.objects.size(); ++o) {
    TortureTask find;
    find.object = static_cast<int>(o);
    for (int t = 0; t < static_cast<int>(m.tasks.size()); ++t) {
      if (rng.chance(r.soft_dependency / 2)) find.soft.push_back(t);
    }
    const int find_index = static_cast<int>(m.tasks.size());
    m.tasks.push_back(find);
    if (!m.objects[o].pushed) continue;
    TortureTask push;
    push.push = true;
    push.object = static_cast<int>(o);
    push.robots = kNeeded[m.objects[o].kind];
    push.lift = m.objects[o].kind == 2 && rng.chance(0.5);
    push.hard.push_back(find_index);
    for (const int earlier : pushes) {
      if (rng.chance(r.hard_dependency)) push.hard.push_back(earlier);
    }
    for (int t = 0; t < find_index; ++t) {
      if (std::find(push.hard.begin(), push.hard.end(), t) == push.hard.end() &&
          rng.chance(r.soft_dependency)) {
        push.soft.push_back(t);
      }
    }
    pushes.push_back(static_cast<int>(m.tasks.size()));
    m.tasks.push_back(push);
  }
}

// Lift pushes the team cannot staff lose the lift requirement.
void make_feasible(TortureMission& m) {
  int lifters = 0;
  for (const TortureRobot& robot : m.robots)
    lifters += robot.arm && robot.lift ? 1 : 0;
  for (TortureTask& task : m.tasks) {
    if (task.lift && lifters < task.robots) task.lift = false;
  }
}

void generate_radio(coord::Rng& rng, TortureMission& m, const TortureRanges& r) {
  RadioParams& radio = m.radio;
  radio.model = static_cast<RadioModel>(rng.below(3));
  radio.loss = rng.chance(0.25) ? 0.0 : round_to(rng.uniform(0.0, r.max_loss), 0.05);
  radio.burst_length = static_cast<double>(1 + rng.below(10));
  radio.burst_scope = rng.chance(0.5) ? BurstScope::link : BurstScope::receiver;
  radio.range = round_to(rng.uniform(4.0, std::hypot(m.width, m.height)), 0.5);
  radio.max_delay =
      rng.chance(0.5)
          ? 1
          : 2 + static_cast<int>(rng.below(static_cast<std::uint64_t>(r.max_delay - 1)));
  radio.duplicate = rng.chance(0.3) ? round_to(rng.uniform(0.0, 0.3), 0.01) : 0.0;
  radio.reorder = rng.chance(0.3) ? round_to(rng.uniform(0.0, 1.0), 0.05) : 0.0;
}

void generate_faults(coord::Rng& rng, TortureMission& m, const TortureRanges& r) {
  FaultParams& f = m.faults;
  const int robots = static_cast<int>(m.robots.size());
  const int spare = robots - 1;  // someone survives
  f.failures =
      static_cast<int>(rng.below(static_cast<std::uint64_t>(std::min(r.max_failures, spare) + 1)));
  f.target = static_cast<FaultTarget>(rng.below(3));
  f.fail_step = 1 + static_cast<int>(rng.below(80));
  if (f.failures > 0 && rng.chance(0.3)) {
    f.waves = std::max(1, std::min(3, spare / f.failures));
    f.wave_interval = 5 + static_cast<int>(rng.below(40));
  }
  if (rng.chance(0.3)) f.spread = 1 + static_cast<int>(rng.below(20));
  if (scheduled_crashes(f) < spare && rng.chance(0.2)) {
    ScheduledCrash crash;
    crash.step = 1 + static_cast<int>(rng.below(120));
    if (rng.chance(0.5)) crash.robot = static_cast<coord::RobotId>(rng.below(robots));
    f.crashes.push_back(crash);
  }
}

using scene_text::id_list;
using scene_text::number;

// Where object `o`'s slot is: the column of mission_scene_text, one slot per object.
coord::Vec2 slot_position(const TortureMission& m, std::size_t o) {
  const int rows = std::max(1, static_cast<int>(m.objects.size()));
  return {kSiteX, m.height / 2 + (static_cast<double>(o) - (rows - 1) / 2.0) * kSlotPitch};
}

}  // namespace

// docs/torture.md, "Budget": the steps of executing the tasks one at a time, each from anywhere in
// the arena, plus a recovery per scheduled crash. Timeouts and speeds are the defaults every
// torture scene runs with.
int mission_step_budget(const TortureMission& m, const TortureRanges& ranges) {
  const coord::AgentParams agent;
  const physics::WorldParams world;
  const double step = world.step_duration;  // s
  const double loss = std::min(m.radio.loss, ranges.liveness_max_loss);
  // An auction and its extensions, the retry jitter, the offer: each message repeated until one
  // gets through, 1 / (1 - loss) times on average.
  const double handshake = ((1 + agent.robust.auction_extensions) * agent.auction_duration +
                            agent.auction_retry_jitter + agent.offer_validity) /
                           (1.0 - loss);
  const double reach = std::hypot(m.width, m.height) / (world.robot_speed * step);
  const double region_perimeter = 8.0 * kRegionHalf;                 // m
  const double region_half_diagonal = std::sqrt(2.0) * kRegionHalf;  // m
  double serial = 0.0;
  double longest = 0.0;
  for (const TortureTask& task : m.tasks) {
    const std::size_t o = static_cast<std::size_t>(task.object);
    const TortureObject& object = m.objects[o];
    const coord::Vec2 slot = slot_position(m, o);
    const double work =
        task.push ? (std::hypot(object.x - slot.x, object.y - slot.y) + region_half_diagonal) /
                        (world.push_speed * step)
                  : region_perimeter / (world.robot_speed * step);
    serial += handshake + reach + work;
    longest = std::max(longest, handshake + reach + work);
  }
  // A crash is noticed after the execution and understaffed timeouts, its block may have to be
  // searched for, and its task is done again from the start.
  const double recovery = agent.execution_timeout + agent.understaffed_timeout +
                          world.block_search_time / step + longest;
  return ranges.base_steps +
         static_cast<int>(std::ceil(serial + scheduled_crashes(m.faults) * recovery));
}

TortureMission generate_mission(std::uint64_t seed, int index, const TortureRanges& ranges) {
  coord::Rng rng(coord::derive_seed(seed, coord::Stream::scene,
                                    kTortureStream + static_cast<std::uint64_t>(index)));
  TortureMission m;
  m.seed = coord::derive_seed(seed, coord::Stream::scene, static_cast<std::uint64_t>(index));
  m.width = round_to(rng.uniform(11.0, 16.0), 0.5);
  m.height = round_to(rng.uniform(8.0, 12.0), 0.5);
  const int rows = slot_rows(m.height);
  // Every object names a slot of its own (the loader's rule), found-only ones too.
  const int objects =
      1 +
      static_cast<int>(rng.below(static_cast<std::uint64_t>(std::min(ranges.max_objects, rows))));
  int crew = 1;
  for (int o = 0; o < objects; ++o) {
    TortureObject object;
    object.kind = static_cast<int>(
        rng.below(static_cast<std::uint64_t>(std::min(3, ranges.max_push_robots))));
    object.pushed = rng.chance(0.8);
    if (!place_object(rng, m, object)) break;  // a crowded arena holds fewer objects
    if (object.pushed) crew = std::max(crew, kNeeded[object.kind]);
    m.objects.push_back(object);
  }
  generate_team(rng, m, ranges, crew);
  generate_tasks(rng, m, ranges);
  make_feasible(m);
  generate_radio(rng, m, ranges);
  generate_faults(rng, m, ranges);
  m.max_steps = std::max(mission_step_budget(m, ranges), last_crash_step(m.faults));
  return m;
}

std::string mission_scene_text(const TortureMission& m, const std::string& name) {
  std::string s;
  s += "# A torture mission (cobuild torture, docs/torture.md).\n";
  s += "name = \"" + name + "\"\n";
  s += "capabilities = [\"blob_finder\", \"arm\", \"lift\"]\n\n";
  s += "[arena]\nwidth = " + number(m.width) + "\nheight = " + number(m.height) + "\n\n";
  const int rows = std::max(1, static_cast<int>(m.objects.size()));
  const double half_y = rows * kSlotPitch / 2.0 + 0.2;
  s += "[site]\narea = { center = [" + number(kSiteX) + ", " + number(m.height / 2) +
       "], half_extent = [1.2, " + number(half_y) + "] }\ntolerance = 0.25\n\n";
  for (int row = 0; row < rows; ++row) {
    const coord::Vec2 slot = slot_position(m, static_cast<std::size_t>(row));
    s +=
        "[[site.slot]]\nposition = [" + number(slot.x) + ", " + number(slot.y) + "]\norder = 0\n\n";
  }
  s += "[[robot_kind]]\nname = \"pioneer\"\nradius = 0.25\nmass = 9.0\nwheel_base = 0.33\n"
       "max_wheel_speed = 0.6\nmax_wheel_force = 25.0\n\n";
  s += scene_text::paper_block_kinds();
  int slot = 0;
  for (std::size_t o = 0; o < m.objects.size(); ++o) {
    const TortureObject& object = m.objects[o];
    const char kind = static_cast<char>('A' + object.kind);
    s += "[[object]]\nid = " + std::to_string(o) + "\nname = \"" + kind + std::to_string(o) +
         "\"\nkind = \"" + kind + "\"\nregion = { center = [" + number(object.x) + ", " +
         number(object.y) + "], half_extent = [" + number(kRegionHalf) + ", " +
         number(kRegionHalf) + "] }\n";
    s += "slot = " + std::to_string(slot++) + "\n\n";
  }
  for (std::size_t i = 0; i < m.robots.size(); ++i) {
    const TortureRobot& robot = m.robots[i];
    std::vector<std::string> caps;
    if (robot.eye) caps.push_back("\"blob_finder\"");
    if (robot.arm) caps.push_back("\"arm\"");
    if (robot.lift) caps.push_back("\"lift\"");
    std::string list;
    for (std::size_t c = 0; c < caps.size(); ++c)
      list += (c ? ", " : "") + caps[c];
    s += "[[robot]]\nid = " + std::to_string(i) + "\nkind = \"pioneer\"\ncapabilities = [" + list +
         "]\nstart = [" + number(robot.x) + ", " + number(robot.y) + ", 0.0]\n\n";
  }
  for (std::size_t t = 0; t < m.tasks.size(); ++t) {
    const TortureTask& task = m.tasks[t];
    s += "[[task]]\nid = " + std::to_string(t) + "\nkind = \"" + (task.push ? "push" : "find") +
         "\"\nobject = " + std::to_string(task.object) + "\n";
    s += std::string("capabilities = ") +
         (task.push ? (task.lift ? "[\"arm\", \"lift\"]" : "[\"arm\"]") : "[\"blob_finder\"]") +
         "\n";
    if (!task.hard.empty()) s += "hard = " + id_list(task.hard) + "\n";
    if (!task.soft.empty()) s += "soft = " + id_list(task.soft) + "\n";
    if (task.push) s += "robots = " + std::to_string(task.robots) + "\n";
    s += "\n";
  }
  const RadioParams& r = m.radio;
  s += "[radio]\nmodel = \"" + std::string(radio_model_name(r.model)) +
       "\"\nloss = " + number(r.loss) + "\nburst_length = " + number(r.burst_length) +
       "\nburst_scope = \"" + std::string(burst_scope_name(r.burst_scope)) +
       "\"\nrange = " + number(r.range) + "\nmax_delay = " + std::to_string(r.max_delay) +
       "\nduplicate = " + number(r.duplicate) + "\nreorder = " + number(r.reorder) + "\n\n";
  const FaultParams& f = m.faults;
  s += "[faults]\nfailures = " + std::to_string(f.failures) +
       "\nfail_step = " + std::to_string(f.fail_step) + "\ntarget = \"" +
       std::string(fault_target_name(f.target)) + "\"\nwaves = " + std::to_string(f.waves) +
       "\nwave_interval = " + std::to_string(f.wave_interval) +
       "\nspread = " + std::to_string(f.spread) + "\n";
  if (!f.crashes.empty()) {
    s += "crash = [";
    for (std::size_t i = 0; i < f.crashes.size(); ++i) {
      s += (i ? ", " : "") + std::string("{step = ") + std::to_string(f.crashes[i].step);
      if (f.crashes[i].robot != coord::kNone)
        s += ", robot = " + std::to_string(f.crashes[i].robot);
      s += "}";
    }
    s += "]\n";
  }
  s += "\n[run]\nmax_steps = " + std::to_string(m.max_steps) + "\n";
  return s;
}

}  // namespace cobuild::sim
