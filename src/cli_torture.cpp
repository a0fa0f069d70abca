// `cobuild torture`: random missions under random radio and fault models, safety checked every
// step, failures shrunk to scene files (docs/torture.md).
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "cli_common.hpp"
#include "cobuild/sim/torture.hpp"

namespace cobuild::sim::cli {
namespace {

const char* const kTortureHelp =
    "usage: cobuild torture [options]\n"
    "\n"
    "Generates random missions (task DAGs with hard and soft dependencies, capabilities, crews),\n"
    "random feasible teams and arenas, random radio models (independent, gilbert_elliott,\n"
    "distance; delay, duplication, reordering) and fault schedules (waves, spread, given\n"
    "crashes, aimed at leaders or auctioneers), each a scene file run through the loader; checks\n"
    "the safety invariants every step and liveness where a mission stays feasible with loss\n"
    "<= 0.3. A failure is shrunk to a minimal scene, written to --out with its command.\n"
    "  --missions N         missions to run (default 1000)\n"
    "  --seed S             the torture run's seed (default 1): mission i is the same for (S, i)\n"
    "  --backend kinematic|box2d   the backend of every mission (default kinematic)\n"
    "  --box2d-every K      also run every K-th mission on box2d (small worlds; default 0: none);\n"
    "                       box2d violations are reported, they do not change the exit code\n"
    "  --jobs N             worker threads (default 1)\n"
    "  --out DIR            where failures are written (default torture-failures)\n"
    "  --shrink N           shrink at most N failures (default 5); later ones are written as is\n"
    "  --keep N             write at most N failures (default 50); the rest are only counted\n"
    "exit: 0 no kinematic safety violation and every scene loaded; 3 a safety violation; 1 a\n"
    "generated scene the loader refused.\n";

using Options = TortureRequest;

// What one mission contributes to the summary.
struct Record {
  RadioModel model = RadioModel::independent;
  bool delay = false, duplicate = false, reorder = false;
  FaultTarget target = FaultTarget::random;
  bool waves = false, spread = false, given = false, crashes = false;
  TortureOutcome kinematic;  // (or the --backend's)
  bool box2d_run = false;
  TortureOutcome box2d;
};

bool failed(const TortureOutcome& o) {
  return !o.loaded || !o.safety.empty() || o.liveness_failed;
}

std::string describe(const TortureOutcome& o) {
  if (!o.loaded) return "the loader refused the scene: " + o.load_error;
  if (!o.safety.empty()) {
    const InvariantViolation& v = o.safety.front();
    return "step " + std::to_string(v.step) + " " + v.invariant + ": " + v.what;
  }
  return "liveness (" + std::string(liveness_class_name(o.liveness_class)) +
         "): not completed within its " + std::to_string(o.steps) +
         " steps, feasible and loss <= 0.3";
}

void write_failure(const Options& options, int index, BackendKind backend,
                   const TortureMission& original, const TortureOutcome& outcome,
                   const TortureRanges& ranges, bool shrink, std::ostream& out) {
  namespace fs = std::filesystem;
  fs::create_directories(options.out);
  const std::string stem =
      "mission-" + std::to_string(index) + "-" + std::string(backend_name(backend));
  TortureMission minimal = original;
  int tries = 0;
  if (shrink && outcome.loaded) minimal = shrink_mission(original, backend, ranges, outcome, tries);
  const std::string scene_path = (fs::path(options.out) / (stem + ".toml")).string();
  std::ofstream(scene_path) << mission_scene_text(minimal, stem);
  std::ofstream(fs::path(options.out) / (stem + ".original.toml"))
      << mission_scene_text(original, stem);
  const std::string command = "cobuild run " + scene_path + " --backend " +
                              std::string(backend_name(backend)) + " --seed " +
                              std::to_string(minimal.seed) + " --strict";
  std::ofstream(fs::path(options.out) / (stem + ".txt"))
      << "mission " << index << " of cobuild torture --seed " << options.seed << "\n"
      << describe(outcome) << "\n"
      << (shrink ? "shrunk in " + std::to_string(tries) + " runs to " : "not shrunk: ")
      << minimal.tasks.size() << " tasks, " << minimal.objects.size() << " objects, "
      << minimal.robots.size() << " robots\nreproduce: " << command << "\n";
  out << "  FAILURE mission " << index << " (" << backend_name(backend)
      << "): " << describe(outcome) << "\n          " << command << "\n";
}

// Box2d runs are small worlds: at most 4 robots, 2 objects.
TortureRanges box2d_ranges(TortureRanges ranges) {
  ranges.max_robots = 4;
  ranges.max_objects = 2;
  return ranges;
}

}  // namespace

std::optional<TortureRequest> parse_torture_request(const std::vector<std::string>& argv) {
  Args args("torture", argv);
  TortureRequest o;
  while (!args.done()) {
    const std::string flag = args.next();
    if (flag == "--help" || flag == "-h") {
      return std::nullopt;
    } else if (flag == "--missions") {
      o.missions = static_cast<int>(parse_integer(flag, args.value(flag), 1, kMaxTortureMissions));
    } else if (flag == "--seed") {
      o.seed = parse_seed(flag, args.value(flag));
    } else if (flag == "--backend") {
      o.backend = parse_backend(args.value(flag));
    } else if (flag == "--box2d-every") {
      o.box2d_every =
          static_cast<int>(parse_integer(flag, args.value(flag), 0, kMaxTortureMissions));
    } else if (flag == "--jobs") {
      o.jobs = static_cast<int>(parse_integer(flag, args.value(flag), 1, kMaxJobs));
    } else if (flag == "--out") {
      o.out = args.value(flag);
      if (o.out.empty()) throw UsageError("--out: expected a directory, got ''");
    } else if (flag == "--keep") {
      o.keep = static_cast<int>(parse_integer(flag, args.value(flag), 0, 1'000'000));
    } else if (flag == "--shrink") {
      o.shrink = static_cast<int>(parse_integer(flag, args.value(flag), 0, 1'000'000));
    } else {
      throw UsageError("unknown argument '" + flag + "' (see cobuild torture --help)");
    }
  }
  return o;
}

int torture_command(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  const std::optional<TortureRequest> request = parse_torture_request(argv);
  if (!request) {
    out << kTortureHelp;
    return kExitOk;
  }
  const Options& options = *request;
  const TortureRanges ranges;
  const TortureRanges small = box2d_ranges(ranges);
  const auto start = std::chrono::steady_clock::now();
  std::vector<Record> records(static_cast<std::size_t>(options.missions));
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i = next++; i < options.missions; i = next++) {
      Record& r = records[static_cast<std::size_t>(i)];
      const TortureMission m = generate_mission(options.seed, i, ranges);
      r.model = m.radio.model;
      r.delay = m.radio.max_delay > 1;
      r.duplicate = m.radio.duplicate > 0;
      r.reorder = m.radio.reorder > 0;
      r.target = m.faults.target;
      r.crashes = scheduled_crashes(m.faults) > 0;
      r.waves = m.faults.waves > 1 && m.faults.failures > 0;
      r.spread = m.faults.spread > 0;
      r.given = !m.faults.crashes.empty();
      r.kinematic = run_torture_mission(m, options.backend, ranges);
      if (r.kinematic.liveness_failed && r.kinematic.safety.empty()) {
        r.kinematic.liveness_class = classify_liveness_failure(m, options.backend, ranges);
      }
      if (options.box2d_every > 0 && i % options.box2d_every == 0) {
        r.box2d_run = true;
        const TortureMission small_mission = generate_mission(options.seed, i, small);
        r.box2d = run_torture_mission(small_mission, BackendKind::box2d, small);
        // The same classifier, on box2d: its reruns are box2d runs of the same small world.
        if (r.box2d.liveness_failed && r.box2d.safety.empty()) {
          r.box2d.liveness_class =
              classify_liveness_failure(small_mission, BackendKind::box2d, small);
        }
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < options.jobs; ++j)
    threads.emplace_back(worker);
  worker();
  for (std::thread& thread : threads)
    thread.join();

  std::map<std::string, long> models, targets;
  long delay = 0, duplicate = 0, reorder = 0, waves = 0, spread = 0, given = 0, crashed = 0;
  long completed = 0, live_checked = 0, live_failed = 0, violations = 0, unloaded = 0;
  long knowledge_lost = 0;
  long box2d_runs = 0, box2d_violations = 0, box2d_live_failed = 0, box2d_unloaded = 0;
  std::map<std::string, long> by_invariant;
  std::map<std::string, long> by_liveness_class;
  std::map<std::string, long> box2d_by_liveness_class;
  out << "cobuild torture --missions " << options.missions << " --seed " << options.seed
      << " --backend " << backend_name(options.backend) << '\n';
  std::vector<int> safety_failures;  // and load failures
  std::vector<int> liveness_failures;
  int shrunk = 0;
  int written = 0;
  long unwritten = 0;
  // Failures are written in mission order, the first --keep of them.
  auto keep = [&]() {
    if (written < options.keep) {
      ++written;
      return true;
    }
    ++unwritten;
    return false;
  };
  for (int i = 0; i < options.missions; ++i) {
    const Record& r = records[static_cast<std::size_t>(i)];
    ++models[std::string(radio_model_name(r.model))];
    if (r.crashes) ++targets[std::string(fault_target_name(r.target))];
    delay += r.delay;
    duplicate += r.duplicate;
    reorder += r.reorder;
    waves += r.waves;
    spread += r.spread;
    given += r.given;
    crashed += r.crashes;
    completed += r.kinematic.completed;
    live_checked += r.kinematic.liveness_checked;
    knowledge_lost += r.kinematic.knowledge_lost;
    live_failed += r.kinematic.liveness_failed;
    if (r.kinematic.liveness_failed) {
      ++by_liveness_class[std::string(liveness_class_name(r.kinematic.liveness_class))];
    }
    violations += static_cast<long>(r.kinematic.safety.size());
    unloaded += !r.kinematic.loaded;
    for (const InvariantViolation& v : r.kinematic.safety)
      ++by_invariant[v.invariant];
    // Safety failures are written first (below); liveness ones here while room is left.
    if (r.kinematic.safety.empty() && r.kinematic.loaded && failed(r.kinematic)) {
      liveness_failures.push_back(i);
    } else if (failed(r.kinematic)) {
      safety_failures.push_back(i);
    }
    if (r.box2d_run) {
      ++box2d_runs;
      box2d_violations += static_cast<long>(r.box2d.safety.size());
      box2d_live_failed += r.box2d.liveness_failed;
      if (r.box2d.liveness_failed) {
        ++box2d_by_liveness_class[std::string(liveness_class_name(r.box2d.liveness_class))];
      }
      box2d_unloaded += !r.box2d.loaded;
      if (failed(r.box2d) && keep()) {
        write_failure(options, i, BackendKind::box2d, generate_mission(options.seed, i, small),
                      r.box2d, small, false, out);
      }
    }
  }
  for (const std::vector<int>* list : {&safety_failures, &liveness_failures}) {
    for (const int i : *list) {
      if (!keep()) continue;
      const bool shrink = shrunk < options.shrink;
      shrunk += shrink;
      write_failure(options, i, options.backend, generate_mission(options.seed, i, ranges),
                    records[static_cast<std::size_t>(i)].kinematic, ranges, shrink, out);
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (unwritten > 0)
    out << "  (" << unwritten << " more failure(s) counted, not written: --keep)\n";
  out << "  radio models  ";
  for (const auto& [name, count] : models)
    out << name << ' ' << count << "  ";
  out << "\n  impairments   delay " << delay << ", duplication " << duplicate << ", reordering "
      << reorder << " missions\n  faults        " << crashed << " missions with crashes (";
  for (const auto& [name, count] : targets)
    out << name << ' ' << count << ", ";
  out << "waves " << waves << ", spread " << spread << ", given crashes " << given << ")\n";
  out << "  completed     " << completed << " of " << options.missions << '\n';
  out << "  liveness      " << live_checked
      << " checked (feasible, loss <= " << ranges.liveness_max_loss
      << ", a distance model's range at least the arena's diagonal), " << live_failed << " failed";
  for (const auto& [name, count] : by_liveness_class)
    out << (name == by_liveness_class.begin()->first ? ": " : ", ") << name << ' ' << count;
  out << "; not asked of " << knowledge_lost
      << " whose needed knowledge died with the crashed robots\n";
  out << "  safety        " << violations << " violation(s)";
  for (const auto& [name, count] : by_invariant)
    out << (name == by_invariant.begin()->first ? ": " : ", ") << name << ' ' << count;
  out << '\n';
  out << "  not loaded    " << unloaded << " (generator defects)\n";
  if (box2d_runs > 0) {
    out << "  box2d         " << box2d_runs << " small missions: " << box2d_violations
        << " violation(s), " << box2d_live_failed << " liveness failure(s)";
    for (const auto& [name, count] : box2d_by_liveness_class)
      out << (name == box2d_by_liveness_class.begin()->first ? " (" : ", ") << name << ' ' << count;
    out << (box2d_by_liveness_class.empty() ? "" : ")") << ", " << box2d_unloaded
        << " not loaded (reported, not failing: issue 18)\n";
  }
  out << "  wall time     " << fixed(seconds, 1) << " s (" << options.jobs << " job(s))\n";
  (void)err;
  if (unloaded > 0) return kExitFailure;
  return violations > 0 ? kExitViolations : kExitOk;
}

}  // namespace cobuild::sim::cli
