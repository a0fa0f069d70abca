// Torture runs and the shrinker (docs/torture.md).
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "cobuild/sim/invariants.hpp"
#include "cobuild/sim/scene.hpp"
#include "cobuild/sim/torture.hpp"

namespace cobuild::sim {

namespace {

// The agents and who is alive at the run's last step (when it runs its whole budget).
class FinalAgents final : public RunObserver {
 public:
  explicit FinalAgents(int last_step) : last_step_(last_step) {}
  void on_start(const Scene&, const RunConfig&, const physics::WorldSnapshot&) override {}
  void on_step(const StepView& view) override {
    if (view.step < last_step_) return;
    agents.assign(view.agents.begin(), view.agents.end());
    alive.assign(view.alive.begin(), view.alive.end());
  }
  void on_end(const RunMetrics&) override {}
  std::vector<coord::AgentState> agents;
  std::vector<bool> alive;

 private:
  int last_step_;
};

// Whether what the remaining tasks need known is still known to, or findable by, a live robot:
// each dependency (hard or soft) of a remaining task is completed in a live robot's model or
// doable by a live robot, and a remaining push's block is known to a live robot or findable by one.
// Else it died with the crashed robots (a finder that crashed before its completion got out, the
// last camera gone): feasible by capabilities, but nobody can ever learn what it takes.
bool knowledge_survives(const Scene& scene, const RunMetrics& metrics, const FinalAgents& end) {
  if (end.agents.size() != scene.team.size() || end.alive.size() != scene.team.size()) return true;
  const auto live_can_do = [&](const coord::Task& t) {
    for (std::size_t r = 0; r < scene.team.size(); ++r) {
      if (end.alive[r] && scene.team[r].caps.covers(t.required_caps)) return true;
    }
    return false;
  };
  const auto live_knows = [&](auto known) {
    for (std::size_t r = 0; r < end.agents.size(); ++r) {
      if (end.alive[r] && known(end.agents[r])) return true;
    }
    return false;
  };
  for (const coord::Task& t : scene.mission.tasks) {
    if (metrics.task_completed_step[static_cast<std::size_t>(t.id)] >= 0) continue;
    std::vector<coord::TaskId> deps = t.hard_deps;  // a push also holds short of its soft ones
    deps.insert(deps.end(), t.soft_deps.begin(), t.soft_deps.end());
    for (const coord::TaskId d : deps) {
      const coord::Task& dep = scene.mission.tasks[static_cast<std::size_t>(d)];
      const bool known = live_knows([d](const coord::AgentState& a) {
        return a.tasks[static_cast<std::size_t>(d)].status == coord::TaskStatus::completed;
      });
      if (!known && !live_can_do(dep)) return false;
    }
    if (t.kind != coord::TaskKind::push) continue;
    const bool block_known = live_knows([&t](const coord::AgentState& a) {
      return static_cast<std::size_t>(t.object) < a.objects.size() &&
             a.objects[static_cast<std::size_t>(t.object)].known;
    });
    bool findable = false;
    for (const coord::Task& find : scene.mission.tasks) {
      findable = findable || (find.kind == coord::TaskKind::find && find.object == t.object &&
                              live_can_do(find));
    }
    if (!block_known && !findable) return false;
  }
  return true;
}

}  // namespace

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
  FinalAgents end(config.max_steps);
  const RunMetrics metrics = run_mission(scene, config, &end);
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
  const bool asked = metrics.feasible && config.loss <= ranges.liveness_max_loss && connected;
  outcome.knowledge_lost = asked && !metrics.completed && !knowledge_survives(scene, metrics, end);
  outcome.liveness_checked = asked && !outcome.knowledge_lost;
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
