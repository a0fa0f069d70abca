#include "cobuild/sim/faults.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

#include "cobuild/coord/random.hpp"

namespace cobuild::sim {
namespace {

// Stream::faults' streams: 0 the random robots (as always), 1 the targets' picks, 2 the spread.
constexpr std::uint64_t kTargetStream = 1;
constexpr std::uint64_t kSpreadStream = 2;

// `count` distinct robots in the order a partial Fisher-Yates draws them.
std::vector<coord::RobotId> draw_order(std::uint64_t seed, int robots, int count) {
  if (count < 0 || count > robots) {
    throw std::invalid_argument("failures must be in [0, " + std::to_string(robots) +
                                "] (the team's size), got " + std::to_string(count));
  }
  coord::Rng rng(coord::derive_seed(seed, coord::Stream::faults));
  std::vector<coord::RobotId> ids(static_cast<std::size_t>(robots));
  std::iota(ids.begin(), ids.end(), 0);
  for (int i = 0; i < count; ++i) {
    const auto j = static_cast<std::size_t>(i) + rng.below(static_cast<std::uint64_t>(robots - i));
    std::swap(ids[static_cast<std::size_t>(i)], ids[j]);
  }
  ids.resize(static_cast<std::size_t>(count));
  return ids;
}

bool is_target(FaultTarget target, const coord::AgentState& agent) {
  if (target == FaultTarget::leaders) return agent.role == coord::Role::leader;
  if (target == FaultTarget::auctioneers) return agent.role == coord::Role::auctioneer;
  return false;
}

}  // namespace

std::string_view fault_target_name(FaultTarget target) {
  switch (target) {
    case FaultTarget::random:
      return "random";
    case FaultTarget::leaders:
      return "leaders";
    case FaultTarget::auctioneers:
      return "auctioneers";
  }
  return "random";
}

int scheduled_crashes(const FaultParams& faults) {
  return faults.failures * faults.waves + static_cast<int>(faults.crashes.size());
}

int last_crash_step(const FaultParams& faults) {
  int last = 0;
  if (faults.failures > 0 && faults.waves > 0) {
    last = faults.fail_step + (faults.waves - 1) * faults.wave_interval + faults.spread;
  }
  for (const ScheduledCrash& crash : faults.crashes)
    last = std::max(last, crash.step);
  return last;
}

std::vector<coord::RobotId> pick_crashes(std::uint64_t seed, int robots, int failures) {
  std::vector<coord::RobotId> ids = draw_order(seed, robots, failures);
  std::sort(ids.begin(), ids.end());
  return ids;
}

FaultInjector::FaultInjector(const FaultParams& faults, int robots, std::uint64_t seed)
    : target_(faults.target),
      target_rng_(coord::derive_seed(seed, coord::Stream::faults, kTargetStream)) {
  const int total = scheduled_crashes(faults);
  if (faults.failures < 0 || faults.waves < 0 || total > robots) {
    throw std::invalid_argument("the fault schedule crashes " + std::to_string(total) +
                                " robots; expected at most the team's " + std::to_string(robots));
  }
  // Random targets are drawn up front (the first wave exactly as a single wave always was);
  // aimed ones at their step, from what the agents are doing then.
  const int random_count =
      faults.target == FaultTarget::random ? faults.failures * faults.waves : 0;
  const std::vector<coord::RobotId> drawn = draw_order(seed, robots, random_count);
  coord::Rng spread_rng(coord::derive_seed(seed, coord::Stream::faults, kSpreadStream));
  for (int wave = 0; wave < faults.waves; ++wave) {
    std::vector<coord::RobotId> robots_of_wave;
    if (faults.target == FaultTarget::random) {
      const auto first = drawn.begin() + static_cast<std::ptrdiff_t>(wave) * faults.failures;
      robots_of_wave.assign(first, first + faults.failures);
      std::sort(robots_of_wave.begin(), robots_of_wave.end());
    } else {
      robots_of_wave.assign(static_cast<std::size_t>(faults.failures), coord::kNone);
    }
    const int wave_step = faults.fail_step + wave * faults.wave_interval;
    for (const coord::RobotId robot : robots_of_wave) {
      const int late =
          faults.spread > 0
              ? static_cast<int>(spread_rng.below(static_cast<std::uint64_t>(faults.spread) + 1))
              : 0;
      slots_.push_back({wave_step + late, robot});
    }
  }
  for (const ScheduledCrash& crash : faults.crashes)
    slots_.push_back({crash.step, crash.robot});
  std::stable_sort(slots_.begin(), slots_.end(),
                   [](const Slot& a, const Slot& b) { return a.step < b.step; });
}

coord::RobotId FaultInjector::pick(std::span<const coord::AgentState> agents,
                                   std::span<const bool> alive,
                                   const std::vector<coord::RobotId>& taken) {
  std::vector<coord::RobotId> aimed;
  std::vector<coord::RobotId> others;
  for (coord::RobotId r = 0; r < static_cast<coord::RobotId>(alive.size()); ++r) {
    if (!alive[r] || std::find(taken.begin(), taken.end(), r) != taken.end()) continue;
    const bool hit = static_cast<std::size_t>(r) < agents.size() && is_target(target_, agents[r]);
    (hit ? aimed : others).push_back(r);
  }
  const std::vector<coord::RobotId>& from = aimed.empty() ? others : aimed;
  if (from.empty()) return coord::kNone;
  if (!aimed.empty()) ++aimed_;
  return from[target_rng_.below(from.size())];
}

std::vector<coord::RobotId> FaultInjector::crashes_at(int step,
                                                      std::span<const coord::AgentState> agents,
                                                      std::span<const bool> alive) {
  std::vector<coord::RobotId> out;
  // A slot whose step has passed (a run starting later, or a step skipped) fires now.
  for (; next_ < slots_.size() && slots_[next_].step <= step; ++next_) {
    coord::RobotId robot = slots_[next_].robot;
    if (robot == coord::kNone) robot = pick(agents, alive, out);
    if (robot == coord::kNone || robot >= static_cast<coord::RobotId>(alive.size())) continue;
    if (!alive[robot] || std::find(out.begin(), out.end(), robot) != out.end()) continue;
    out.push_back(robot);
  }
  return out;
}

}  // namespace cobuild::sim
