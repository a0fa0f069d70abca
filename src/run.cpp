// The run loop: DESIGN.md's step, in its one fixed order (faults, medium, sense, decide, act,
// record). Steps are numbered from 1; a run that completes in step k has steps = k.
#include "cobuild/sim/run.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "cobuild/sim/faults.hpp"
#include "cobuild/sim/invariants.hpp"
#include "cobuild/sim/medium.hpp"
#include "cobuild/sim/trace.hpp"

namespace cobuild::sim {

std::string_view backend_name(BackendKind kind) {
  return kind == BackendKind::kinematic ? "kinematic" : "box2d";
}

namespace {
#ifdef NDEBUG
constexpr bool kDebugBuild = false;
#else
constexpr bool kDebugBuild = true;  // invariants are always checked in debug builds
#endif
}  // namespace

RunConfig default_config(const Scene& scene) {
  RunConfig config;
  config.loss = scene.radio.loss;
  config.radio = scene.radio;
  config.failures = scene.faults.failures;
  config.fail_step = scene.faults.fail_step;
  config.faults = scene.faults;
  config.max_steps = scene.limits.max_steps;
  config.check_invariants = true;  // sweeps and tests; `cobuild run` asks for it
  return config;
}

namespace {

// Contiguous bools (std::vector<bool> cannot be viewed as a span).
class Flags {
 public:
  explicit Flags(std::size_t size, bool value = false)
      : data_(std::make_unique<bool[]>(size)), size_(size) {
    for (std::size_t i = 0; i < size; ++i)
      data_[i] = value;
  }
  bool& operator[](std::size_t i) { return data_[i]; }
  bool operator[](std::size_t i) const { return data_[i]; }
  std::span<const bool> view() const { return {data_.get(), size_}; }
  void assign(const std::vector<bool>& values) {
    for (std::size_t i = 0; i < size_ && i < values.size(); ++i)
      data_[i] = values[i];
  }

 private:
  std::unique_ptr<bool[]> data_;
  std::size_t size_;
};

// The run's fault schedule: the scene's, with the run's failure count and first step.
FaultParams fault_plan(const RunConfig& config) {
  FaultParams plan = config.faults;
  plan.failures = config.failures;
  plan.fail_step = config.fail_step;
  return plan;
}

void validate_config(const Scene& scene, const RunConfig& config) {
  const int robots = static_cast<int>(scene.team.size());
  if (!(config.loss >= 0.0 && config.loss <= 1.0)) {
    throw std::invalid_argument("loss must be a probability in [0, 1], got " +
                                std::to_string(config.loss));
  }
  if (config.failures < 0 || config.failures > robots) {
    throw std::invalid_argument("failures must be in [0, " + std::to_string(robots) +
                                "] (the team's size), got " + std::to_string(config.failures));
  }
  if (const int total = scheduled_crashes(fault_plan(config)); total > robots) {
    throw std::invalid_argument("the fault schedule crashes " + std::to_string(total) +
                                " robots; expected at most the team's " + std::to_string(robots));
  }
  if (config.fail_step < 1) {
    throw std::invalid_argument("fail step must be >= 1 (steps count from 1), got " +
                                std::to_string(config.fail_step));
  }
  if (config.max_steps < 1) {
    throw std::invalid_argument("max steps must be >= 1, got " + std::to_string(config.max_steps));
  }
  if (scene.world.robots.size() != scene.team.size()) {
    throw std::invalid_argument("scene: the world has " +
                                std::to_string(scene.world.robots.size()) +
                                " robots but the team " + std::to_string(scene.team.size()));
  }
}

std::unique_ptr<physics::WorldBackend> make_backend(const Scene& scene, const RunConfig& config) {
  const std::uint64_t seed = config.seed;
  if (config.backend == BackendKind::kinematic) {
    return physics::make_kinematic_backend(scene.world, scene.mission, seed);
  }
  auto backend = physics::make_box2d_backend(scene.world, scene.mission, seed);
  if (!backend) throw std::runtime_error("this cobuild was built without the box2d backend");
  return backend;
}

std::string role_text(const coord::AgentState& agent) {
  std::string out(coord::role_name(agent.role));
  if (agent.role_task != coord::kNone) out += " of task " + std::to_string(agent.role_task);
  return out;
}

void trace_state_changes(int step, coord::RobotId robot, const coord::AgentState& before,
                         const coord::AgentState& after, std::vector<std::string>& trace) {
  const std::string prefix = std::to_string(step) + " robot " + std::to_string(robot) + ' ';
  if (before.role != after.role || before.role_task != after.role_task) {
    trace.push_back(prefix + "role " + role_text(before) + " -> " + role_text(after));
  }
  if (before.executing != after.executing) {
    trace.push_back(prefix + "executes task " + std::to_string(before.executing) + " -> " +
                    std::to_string(after.executing));
  }
  for (std::size_t t = 0; t < after.tasks.size(); ++t) {
    const coord::TaskStatus old_status =
        t < before.tasks.size() ? before.tasks[t].status : coord::TaskStatus::free;
    if (old_status == after.tasks[t].status) continue;
    trace.push_back(prefix + "believes task " + std::to_string(t) + ' ' +
                    std::string(coord::task_status_name(old_status)) + " -> " +
                    std::string(coord::task_status_name(after.tasks[t].status)));
  }
}

}  // namespace

RunMetrics run_mission(const Scene& scene, const RunConfig& config, RunObserver* observer,
                       std::vector<std::string>* trace) {
  validate_config(scene, config);
  const int robots = static_cast<int>(scene.team.size());
  const int tasks = static_cast<int>(scene.mission.tasks.size());
  auto world = make_backend(scene, config);
  physics::StepProfile* const profile = config.profile;
  world->set_profile(profile);

  coord::AgentParams params = scene.agent;
  if (config.variant) params.variant = *config.variant;
  std::vector<coord::AgentModel> models;
  std::vector<coord::AgentState> agents;
  models.reserve(robots);
  agents.reserve(robots);
  // One mission and one team list, shared by every agent's model.
  const coord::Shared<coord::Mission> mission(scene.mission);
  const coord::Shared<std::vector<coord::RobotSpec>> team(scene.team);
  for (const coord::RobotSpec& self : scene.team) {
    models.push_back({self, mission, team, params, config.seed});
    agents.push_back(coord::make_agent_state(models.back()));
  }

  Medium medium(robots, make_loss_model(config.radio, config.loss, robots, config.seed),
                config.seed, impairments_of(config.radio));
  FaultInjector faults(fault_plan(config), robots, config.seed);
  InvariantChecker checker(scene.mission, scene.team, params,
                           oldest_delivery(config.radio.max_delay, config.radio.duplicate));
  const bool check = config.check_invariants || kDebugBuild;
  TraceHasher hasher;

  RunMetrics metrics;
  metrics.task_completed_step.assign(tasks, -1);
  Flags alive(robots, true);
  Flags done_before(tasks);
  Flags done_after(tasks);
  done_after.assign(world->tasks_done());
  const bool initially_feasible =
      coord::mission_feasible(scene.mission, scene.team, world->tasks_done());
  std::vector<coord::Command> commands(robots);
  std::vector<coord::Message> sent;
  // One agent's input and outbox, their storage reused robot after robot.
  coord::StepInput input;
  std::vector<coord::Message> outbox;
  coord::AgentState before;         // traced runs: a robot's state before its step
  std::vector<coord::Pose2> poses;  // for range-aware loss models
  physics::WorldSnapshot snapshot = world->snapshot();
  double snapshot_distance = 0.0;  // m, used when the backend does not count distance
  const bool backend_counts_distance = world->distance_travelled() >= 0.0;

  if (observer) observer->on_start(scene, config, snapshot);
  physics::SubstepSink* sink = observer ? observer->substep_sink() : nullptr;

  auto record_violation = [&](InvariantViolation violation) {
    if (trace) {
      trace->push_back(std::to_string(violation.step) + " VIOLATION " + violation.invariant + ": " +
                       violation.what);
    }
    metrics.violations.push_back(std::move(violation));
  };

  auto all_done = [&] {
    for (int t = 0; t < tasks; ++t) {
      if (!done_after[t]) return false;
    }
    return true;
  };

  for (int step = 1; step <= config.max_steps && !all_done(); ++step) {
    const physics::ProfileTimer step_timer(profile, &physics::StepProfile::total);
    if (profile != nullptr) ++profile->steps;
    // 1. Faults.
    const std::vector<coord::RobotId> doomed = faults.crashes_at(step, agents, alive.view());
    if (!doomed.empty()) {
      for (coord::RobotId robot : doomed) {
        if (agents[robot].role == coord::Role::leader) metrics.failed_leader = true;
        if (trace) {
          trace->push_back(std::to_string(step) + " robot " + std::to_string(robot) +
                           " crashes as " + role_text(agents[robot]));
        }
        alive[robot] = false;
        world->crash(robot);
        metrics.crashed.push_back(robot);
      }
      std::vector<coord::RobotSpec> survivors;
      for (const coord::RobotSpec& spec : scene.team) {
        if (alive[spec.id]) survivors.push_back(spec);
      }
      metrics.feasible = coord::mission_feasible(scene.mission, survivors, world->tasks_done());
      metrics.aimed_crashes = faults.aimed();
    }

    // 2. Medium.
    poses.clear();
    for (const physics::RobotSnapshot& robot : snapshot.robots)
      poses.push_back(robot.pose);
    {
      const physics::ProfileTimer radio(profile, &physics::StepProfile::medium);
      medium.deliver(step, alive.view(), poses);
    }
    const MediumCounters& delivery = medium.last_step();
    hasher.add_int(step);
    for (const Reception& reception : medium.receptions()) {
      hasher.add_int(reception.message);
      hasher.add_int(reception.receiver);
      hasher.add(reception.delivered ? 1u : 0u);
    }
    if (trace && delivery.receptions > 0) {
      trace->push_back(std::to_string(step) + " medium " + std::to_string(delivery.delivered) +
                       " delivered, " + std::to_string(delivery.lost) + " lost of " +
                       std::to_string(delivery.receptions) + " receptions");
    }

    // 3. Sense and 4. Decide, robot by robot in id order (agents see only their own inputs).
    sent.clear();
    for (coord::RobotId robot = 0; robot < robots; ++robot) {
      if (!alive[robot]) {
        commands[robot] = coord::Command{};
        continue;
      }
      input.step = step;
      input.inbox = medium.inbox(robot);
      {
        const physics::ProfileTimer sensing(profile, &physics::StepProfile::sensing);
        world->sense_into(robot, step, input.body);
      }
      if (trace) before = agents[robot];
      {
        const physics::ProfileTimer decide(profile, &physics::StepProfile::agents);
        coord::agent_step(models[robot], agents[robot], input, outbox, commands[robot]);
      }
      if (trace) trace_state_changes(step, robot, before, agents[robot], *trace);
      for (coord::Message& message : outbox) {
        // The radio knows who transmitted and when, whatever the agent wrote.
        message.sender = robot;
        message.step = step;
        sent.push_back(std::move(message));
      }
    }
    for (const coord::Message& message : sent) {
      hasher.add_message(message);
      if (trace) trace->push_back(std::to_string(step) + " send " + describe_message(message));
    }
    {
      const physics::ProfileTimer radio(profile, &physics::StepProfile::medium);
      medium.send(step, std::move(sent));  // taken over, not copied: `sent` comes back empty
    }
    const std::span<const coord::Message> sent_now = medium.last_sent();

    // 5. Act.
    for (int t = 0; t < tasks; ++t)
      done_before[t] = done_after[t];
    world->act(commands, sink);

    // 6. Record.
    done_after.assign(world->tasks_done());
    const physics::WorldSnapshot previous = std::move(snapshot);
    snapshot = world->snapshot();
    for (coord::RobotId robot = 0; robot < robots; ++robot) {
      hasher.add_command(commands[robot]);
      const coord::Pose2& pose = snapshot.robots[robot].pose;
      hasher.add_length(pose.x);
      hasher.add_length(pose.y);
      hasher.add_length(pose.theta);
      if (alive[robot] && commands[robot].task != coord::kNone) ++metrics.active_time;
      if (!backend_counts_distance) {
        const double dx = pose.x - previous.robots[robot].pose.x;
        const double dy = pose.y - previous.robots[robot].pose.y;
        snapshot_distance += std::sqrt(dx * dx + dy * dy);
      }
    }
    for (int t = 0; t < tasks; ++t) {
      if (done_after[t] && !done_before[t]) {
        if (metrics.task_completed_step[t] < 0) metrics.task_completed_step[t] = step;
        if (trace) {
          trace->push_back(std::to_string(step) + " task " + std::to_string(t) + " (" +
                           scene.mission.tasks[t].name + ") done");
        }
      }
    }
    metrics.steps = step;
    metrics.messages = medium.totals().sent;
    metrics.receptions = medium.totals().receptions;
    metrics.delivered = medium.totals().delivered;
    metrics.lost = medium.totals().lost;
    metrics.delayed = medium.totals().delayed;
    metrics.duplicated = medium.totals().duplicated;
    metrics.reordered = medium.totals().reordered;
    metrics.expired = medium.totals().expired;
    const double counted = world->distance_travelled();
    metrics.distance = counted >= 0.0 ? counted : snapshot_distance;
    metrics.completed = all_done();

    const std::vector<physics::PushProgress> pushes = world->last_push_progress();
    if (check) {
      StepFacts facts;
      facts.step = step;
      facts.agents = agents;
      facts.alive = alive.view();
      facts.commands = commands;
      facts.done_before = done_before.view();
      facts.done_after = done_after.view();
      facts.pushes = pushes;
      facts.messages = medium.delivered_messages();
      facts.receptions = medium.receptions();
      for (InvariantViolation& violation : checker.check(facts))
        record_violation(std::move(violation));
    }
    metrics.trace_hash = hasher.value();

    if (observer) {
      StepView view;
      view.step = step;
      view.time = snapshot.time;
      view.world = &snapshot;
      view.agents = agents;
      view.alive = alive.view();
      view.sent = sent_now;
      view.receptions = medium.receptions();
      view.delivered_messages = medium.delivered_messages();
      view.truth_done = done_after.view();
      view.metrics = &metrics;
      observer->on_step(view);
    }
    if (config.stop != nullptr && config.stop->load()) {
      metrics.interrupted = true;
      break;
    }
  }
  metrics.completed = all_done();
  metrics.trace_hash = hasher.value();
  if (check && !metrics.interrupted) {
    // Bounded liveness: no loss, no crash, the whole budget: a feasible mission completes.
    LivenessFacts end;
    end.completed = metrics.completed;
    end.steps = metrics.steps;
    end.max_steps = config.max_steps;
    end.budget = scene.limits.max_steps;
    end.loss = config.loss;
    end.crashed = static_cast<int>(metrics.crashed.size());
    end.feasible = initially_feasible;
    end.done = done_after.view();
    for (InvariantViolation& violation : check_liveness(scene.mission, end))
      record_violation(std::move(violation));
  }
  if (observer) observer->on_end(metrics);
  return metrics;
}

}  // namespace cobuild::sim
