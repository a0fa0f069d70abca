// Torture runs and the shrinker (docs/torture.md).
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "cobuild/sim/invariants.hpp"
#include "cobuild/sim/scene.hpp"
#include "cobuild/sim/torture.hpp"

namespace cobuild::sim {

TortureOutcome run_torture_mission(const TortureMission& mission, BackendKind backend,
                                   const TortureRanges& ranges) {
  TortureOutcome outcome;
  Scene scene;
  try {
    scene = parse_scene(mission_scene_text(mission, "torture"), "torture.toml");
  } catch (const SceneError& error) {
    outcome.loaded = false;
    outcome.load_error = error.what();
    return outcome;
  }
  RunConfig config = default_config(scene);
  config.backend = backend;
  config.seed = mission.seed;
  config.check_invariants = true;
  const RunMetrics metrics = run_mission(scene, config);
  outcome.completed = metrics.completed;
  outcome.steps = metrics.steps;
  for (const InvariantViolation& violation : metrics.violations) {
    if (violation.invariant != invariant::liveness) outcome.safety.push_back(violation);
  }
  // Liveness where the mission stays feasible and the radio lets enough through: it completes
  // within its step budget. The distance model loses everything beyond its range, so a range
  // shorter than the arena's diagonal can cut the team in two for the whole run, whatever its
  // mean loss: liveness is asked of it only when every robot is in range of every other.
  const bool connected = mission.radio.model != RadioModel::distance ||
                         mission.radio.range >= std::hypot(mission.width, mission.height);
  outcome.liveness_checked =
      metrics.feasible && config.loss <= ranges.liveness_max_loss && connected;
  outcome.liveness_failed = outcome.liveness_checked && !metrics.completed;
  return outcome;
}

std::string_view liveness_class_name(LivenessClass c) {
  switch (c) {
    case LivenessClass::none:
      return "none";
    case LivenessClass::slow:
      return "slow";
    case LivenessClass::stuck_radio:
      return "stuck_radio";
    case LivenessClass::stuck_crashes:
      return "stuck_crashes";
    case LivenessClass::stuck_radio_crashes:
      return "stuck_radio_crashes";
    case LivenessClass::stuck:
      return "stuck";
  }
  return "none";
}

LivenessClass classify_liveness_failure(const TortureMission& mission, BackendKind backend,
                                        const TortureRanges& ranges, int* runs) {
  constexpr int kBudgets = 4;        // the reruns' budget, in the mission's budgets
  constexpr int kMaxSteps = 100000;  // a scene's cap
  TortureMission longer = mission;
  longer.max_steps = std::min(kMaxSteps, kBudgets * mission.max_steps);
  const auto completes = [&](const TortureMission& m) {
    if (runs != nullptr) ++*runs;
    return run_torture_mission(m, backend, ranges).completed;
  };
  if (completes(longer)) return LivenessClass::slow;
  TortureMission perfect = longer;  // its crashes kept
  perfect.radio.model = RadioModel::independent;
  perfect.radio.loss = 0.0;
  perfect.radio.max_delay = 1;
  perfect.radio.duplicate = 0.0;
  perfect.radio.reorder = 0.0;
  TortureMission no_crashes = longer;  // its radio kept
  no_crashes.faults.failures = 0;
  no_crashes.faults.crashes.clear();
  const bool with_perfect_radio = completes(perfect);
  const bool without_crashes = completes(no_crashes);
  if (with_perfect_radio) {
    // Removing the crashes instead gets it done as well: the wedge takes both (a crash hitting a
    // state only the impaired radio leads to, or a perfect radio finishing before the crashes).
    return without_crashes ? LivenessClass::stuck_radio_crashes : LivenessClass::stuck_radio;
  }
  if (without_crashes) return LivenessClass::stuck_crashes;
  TortureMission neither = perfect;
  neither.faults = no_crashes.faults;
  return completes(neither) ? LivenessClass::stuck_crashes : LivenessClass::stuck;
}

namespace {

// Whether `outcome` fails as `original` did.
bool same_failure(const TortureOutcome& original, const TortureOutcome& outcome) {
  if (!outcome.loaded) return false;
  if (original.safety.empty()) return outcome.liveness_failed;
  for (const InvariantViolation& v : outcome.safety) {
    if (v.invariant == original.safety.front().invariant) return true;
  }
  return false;
}

// Task `drop` removed: later ids shift down, dependencies on it vanish.
TortureMission without_task(const TortureMission& m, int drop) {
  TortureMission out = m;
  out.tasks.erase(out.tasks.begin() + drop);
  for (TortureTask& task : out.tasks) {
    for (std::vector<int>* deps : {&task.hard, &task.soft}) {
      std::vector<int> kept;
      for (const int d : *deps) {
        if (d != drop) kept.push_back(d > drop ? d - 1 : d);
      }
      *deps = kept;
    }
  }
  return out;
}

// Object `drop` and its tasks removed.
TortureMission without_object(const TortureMission& m, int drop) {
  TortureMission out = m;
  for (int t = static_cast<int>(out.tasks.size()) - 1; t >= 0; --t) {
    if (out.tasks[static_cast<std::size_t>(t)].object == drop) out = without_task(out, t);
  }
  out.objects.erase(out.objects.begin() + drop);
  for (TortureTask& task : out.tasks) {
    if (task.object > drop) --task.object;
  }
  return out;
}

TortureMission without_robot(const TortureMission& m, int drop) {
  TortureMission out = m;
  out.robots.erase(out.robots.begin() + drop);
  std::vector<ScheduledCrash> kept;
  for (ScheduledCrash crash : out.faults.crashes) {
    if (crash.robot == drop) continue;
    if (crash.robot > drop) --crash.robot;
    kept.push_back(crash);
  }
  out.faults.crashes = kept;
  return out;
}

// The candidates one step simpler than `m`, the biggest cuts first.
std::vector<TortureMission> simpler(const TortureMission& m) {
  std::vector<TortureMission> out;
  for (int o = static_cast<int>(m.objects.size()) - 1; o >= 0 && m.objects.size() > 1; --o)
    out.push_back(without_object(m, o));
  for (int t = static_cast<int>(m.tasks.size()) - 1; t >= 0; --t) {
    if (m.tasks[static_cast<std::size_t>(t)].push) out.push_back(without_task(m, t));
  }
  for (int r = static_cast<int>(m.robots.size()) - 1; r >= 0 && m.robots.size() > 1; --r)
    out.push_back(without_robot(m, r));
  auto variant = [&](const std::function<void(TortureMission&)>& change) {
    TortureMission next = m;
    change(next);
    out.push_back(next);
  };
  if (m.radio.model != RadioModel::independent) {
    variant([](TortureMission& x) { x.radio.model = RadioModel::independent; });
  }
  if (m.radio.max_delay > 1) variant([](TortureMission& x) { x.radio.max_delay = 1; });
  if (m.radio.duplicate > 0) variant([](TortureMission& x) { x.radio.duplicate = 0; });
  if (m.radio.reorder > 0) variant([](TortureMission& x) { x.radio.reorder = 0; });
  if (m.radio.loss > 0) variant([](TortureMission& x) { x.radio.loss = 0; });
  if (m.radio.loss > 0.1) {
    variant([](TortureMission& x) { x.radio.loss = std::round(x.radio.loss * 10) / 20; });
  }
  if (!m.faults.crashes.empty()) variant([](TortureMission& x) { x.faults.crashes.clear(); });
  if (m.faults.waves > 1) variant([](TortureMission& x) { x.faults.waves = 1; });
  if (m.faults.spread > 0) variant([](TortureMission& x) { x.faults.spread = 0; });
  if (m.faults.target != FaultTarget::random) {
    variant([](TortureMission& x) { x.faults.target = FaultTarget::random; });
  }
  if (m.faults.failures > 0) variant([](TortureMission& x) { x.faults.failures = 0; });
  for (std::size_t t = 0; t < m.tasks.size(); ++t) {
    if (!m.tasks[t].soft.empty()) variant([t](TortureMission& x) { x.tasks[t].soft.clear(); });
  }
  return out;
}

}  // namespace

TortureMission shrink_mission(const TortureMission& mission, BackendKind backend,
                              const TortureRanges& ranges, const TortureOutcome& outcome,
                              int& tries) {
  constexpr int kMaxTries = 400;  // shrinking stops here, keeping the smallest so far
  TortureMission best = mission;
  bool progress = true;
  while (progress && tries < kMaxTries) {
    progress = false;
    for (TortureMission& candidate : simpler(best)) {
      if (tries >= kMaxTries) break;
      ++tries;
      if (!same_failure(outcome, run_torture_mission(candidate, backend, ranges))) continue;
      // A liveness failure keeps its class: a smaller mission stuck for another reason (or
      // only slow) reproduces another failure.
      if (outcome.safety.empty() && outcome.liveness_class != LivenessClass::none &&
          classify_liveness_failure(candidate, backend, ranges, &tries) != outcome.liveness_class) {
        continue;
      }
      best = std::move(candidate);
      progress = true;
      break;
    }
  }
  return best;
}

}  // namespace cobuild::sim
