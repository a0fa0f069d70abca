#pragma once
// Test support for driving coordination agents without physics (installed with coord; header
// only, STL and coord, no test framework):
//  - builders for tasks, robots, messages and body reports;
//  - Driver: one agent stepped by hand, message by message;
//  - ToyWorld: a trivial one-dimensional body model (robots move along a line to their task's
//    place; a find takes a few steps there; a push progresses only while `required_robots`
//    executors stand there with push_enabled, its soft dependencies hold back its completion);
//  - Team: several agents on an in-memory radio (delivery one step later, independent loss per
//    receiver, broadcasts to every other live robot) over a ToyWorld.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "cobuild/coord/agent.hpp"
#include "cobuild/coord/random.hpp"

namespace cobuild::coord::testing {

inline CapabilitySet caps(std::initializer_list<Capability> list) {
  CapabilitySet set;
  for (Capability c : list)
    set.add(c);
  return set;
}

inline Task make_task(TaskId id, TaskKind kind, int required_robots, std::vector<TaskId> hard = {},
                      std::vector<TaskId> soft = {},
                      CapabilitySet required = caps({Capability::blob_finder})) {
  Task t;
  t.id = id;
  t.name = std::to_string(id);
  t.kind = kind;
  t.object = id;
  t.hard_deps = std::move(hard);
  t.soft_deps = std::move(soft);
  t.required_caps = required;
  t.required_robots = required_robots;
  return t;
}

inline std::vector<RobotSpec> uniform_team(int n,
                                           CapabilitySet set = caps({Capability::blob_finder})) {
  std::vector<RobotSpec> team;
  for (int i = 0; i < n; ++i)
    team.push_back({i, set});
  return team;
}

// Paper variant with its fixed timeouts: the rules exactly as written.
inline AgentParams paper_params() {
  AgentParams p;
  p.variant = ProtocolVariant::paper;
  return p;
}

// The robust variant with the configured (not loss-adapted) timeouts, so tests can count steps.
inline AgentParams fixed_robust() {
  AgentParams p;
  p.robust.adaptive_timeouts = false;
  return p;
}

// A mission of one task, id 0.
inline Mission single_task(TaskKind kind, int required_robots) {
  Mission m;
  m.tasks.push_back(make_task(0, kind, required_robots));
  return m;
}

inline Message msg(MessageType type, RobotId sender, TaskId task, RobotId receiver = kBroadcast,
                   int step = 0) {
  Message m;
  m.type = type;
  m.sender = sender;
  m.task = task;
  m.receiver = receiver;
  m.step = step;
  return m;
}

// An auctioneer's offer of `task` to `coalition`, whose first robot is the leader.
inline Message offer(RobotId auctioneer, TaskId task, std::vector<RobotId> coalition) {
  Message m = msg(MessageType::offer, auctioneer, task);
  m.leader = coalition.front();
  m.members = std::move(coalition);
  return m;
}

// A body that does nothing, with the given reach per task (feasible when >= 0).
inline BodyReport idle_body(const std::vector<double>& reach, int step = 0) {
  BodyReport body;
  body.step = step;
  for (double r : reach)
    body.estimates.push_back({r >= 0.0, std::max(r, 0.0), 1.0});
  return body;
}

// Copies (not pointers): tests often filter the outbox of a temporary StepOutput.
inline std::vector<Message> of_type(const std::vector<Message>& messages, MessageType type,
                                    TaskId task = kNone) {
  std::vector<Message> out;
  for (const Message& m : messages) {
    if (m.type == type && (task == kNone || m.task == task)) out.push_back(m);
  }
  return out;
}

// One agent stepped by hand.
class Driver {
 public:
  Driver(RobotId id, Mission mission, std::vector<RobotSpec> team, AgentParams params = {})
      : model_{team[static_cast<std::size_t>(id)], std::move(mission), std::move(team), params, 7},
        state_(make_agent_state(model_)) {
    reach_.assign(model_.mission->tasks.size(), 1.0);
  }
  // Reach the body reports per task (negative: infeasible).
  void set_reach(std::vector<double> reach) { reach_ = std::move(reach); }
  void set_body(BodyReport body) { body_ = std::move(body); }
  StepOutput step(std::vector<Message> inbox = {}) {
    BodyReport body = body_;
    body.step = step_;
    if (body.estimates.empty()) body.estimates = idle_body(reach_).estimates;
    for (Message& m : inbox) {
      if (m.step == 0 && step_ > 0) m.step = step_ - 1;
    }
    StepInput input{step_, inbox, body};
    last_ = agent_step(model_, state_, input);
    body_.task_state = BodyTaskState::idle;
    body_.has_object_estimate = false;
    ++step_;
    return last_;
  }
  // Steps with an empty inbox until `stop(output)` or `limit` steps; returns the steps taken.
  template <class Stop>
  int step_until(Stop stop, int limit = 100) {
    for (int i = 1; i <= limit; ++i) {
      if (stop(step())) return i;
    }
    return -1;
  }
  AgentState& state() { return state_; }
  const AgentModel& model() const { return model_; }
  int now() const { return step_; }  // the step the next call runs
  const StepOutput& last() const { return last_; }

 private:
  AgentModel model_;
  AgentState state_;
  std::vector<double> reach_;
  BodyReport body_;
  StepOutput last_;
  int step_ = 0;
};

// A trivial body model on a line.
class ToyWorld {
 public:
  ToyWorld(const Mission& mission, std::vector<double> robot_x, std::vector<double> task_x)
      : mission_(mission), robot_x_(std::move(robot_x)), task_x_(std::move(task_x)) {
    done.assign(mission.tasks.size(), false);
    progress_.assign(mission.tasks.size(), 0);
    commanded_.assign(robot_x_.size(), Command{});
  }

  BodyReport report(RobotId r, const RobotSpec& spec, int step) const {
    BodyReport body;
    body.step = step;
    const auto i = static_cast<std::size_t>(r);
    body.pose = {robot_x_[i], 0.0, 0.0};
    for (const Task& t : mission_.tasks) {
      const double reach = std::abs(robot_x_[i] - task_x_[static_cast<std::size_t>(t.id)]);
      body.estimates.push_back({spec.caps.covers(t.required_caps), reach, 1.0});
    }
    const TaskId task = commanded_[i].task;
    body.task = task;
    if (task == kNone) return body;
    const auto ti = static_cast<std::size_t>(task);
    if (done[ti]) {
      body.task_state = BodyTaskState::done;
      if (mission_.tasks[ti].kind == TaskKind::find) {
        body.has_object_estimate = true;
        body.object_estimate = {task_x_[ti], 0.0};
      }
    } else if (!at_site(r, task)) {
      body.task_state = BodyTaskState::travelling;
    } else {
      body.task_state = mission_.tasks[ti].kind == TaskKind::find ? BodyTaskState::searching
                                                                  : BodyTaskState::ready;
    }
    return body;
  }

  void act(const std::vector<Command>& commands, const std::vector<bool>& alive) {
    for (std::size_t i = 0; i < commands.size(); ++i) {
      commanded_[i] = alive[i] ? commands[i] : Command{};
      const TaskId task = commanded_[i].task;
      if (task == kNone) continue;
      const double target = task_x_[static_cast<std::size_t>(task)];
      const double gap = target - robot_x_[i];
      robot_x_[i] += std::clamp(gap, -speed, speed);
    }
    for (const Task& t : mission_.tasks) {
      const auto ti = static_cast<std::size_t>(t.id);
      if (done[ti]) continue;
      if (!std::all_of(t.hard_deps.begin(), t.hard_deps.end(),
                       [&](TaskId d) { return done[static_cast<std::size_t>(d)]; })) {
        continue;  // nothing starts before its hard dependencies
      }
      int present = 0;
      for (std::size_t i = 0; i < commanded_.size(); ++i) {
        const Command& c = commanded_[i];
        const bool enabled = t.kind == TaskKind::find || c.push_enabled;
        if (c.task == t.id && enabled && at_site(static_cast<RobotId>(i), t.id)) ++present;
      }
      const int needed = t.kind == TaskKind::find ? 1 : t.required_robots;
      if (present < needed) continue;
      const int length = t.kind == TaskKind::find ? find_steps : push_steps;
      if (progress_[ti] < length) ++progress_[ti];
      const bool soft_done = std::all_of(t.soft_deps.begin(), t.soft_deps.end(), [&](TaskId d) {
        return done[static_cast<std::size_t>(d)];
      });
      if (progress_[ti] >= length && soft_done) done[ti] = true;
    }
  }

  bool all_done() const {
    return std::all_of(done.begin(), done.end(), [](bool d) { return d; });
  }
  bool at_site(RobotId r, TaskId t) const {
    return std::abs(robot_x_[static_cast<std::size_t>(r)] - task_x_[static_cast<std::size_t>(t)]) <
           1e-9;
  }

  std::vector<bool> done;
  int find_steps = 2;
  int push_steps = 3;
  double speed = 1.0;  // m per step

 private:
  const Mission& mission_;
  std::vector<double> robot_x_;
  std::vector<double> task_x_;
  std::vector<int> progress_;
  std::vector<Command> commanded_;
};

// Several agents on an in-memory radio over a ToyWorld.
class Team {
 public:
  Team(Mission mission, std::vector<RobotSpec> team, std::vector<double> robot_x,
       std::vector<double> task_x, AgentParams params = {}, double loss = 0.0,
       std::uint64_t seed = 1)
      : mission_(std::move(mission)),
        world(mission_, std::move(robot_x), std::move(task_x)),
        loss_(loss),
        rng_(derive_seed(seed, Stream::medium)) {
    for (const RobotSpec& spec : team) {
      models_.push_back({spec, mission_, team, params, seed});
    }
    for (const AgentModel& model : models_)
      states.push_back(make_agent_state(model));
    alive.assign(team.size(), true);
  }

  void crash(RobotId r) { alive[static_cast<std::size_t>(r)] = false; }

  // One step: deliver last step's messages, every live agent decides, the world acts.
  void run_step() {
    const std::size_t n = states.size();
    std::vector<std::vector<Message>> inbox(n);
    for (const Message& m : in_flight_) {
      for (std::size_t r = 0; r < n; ++r) {
        if (!alive[r] || static_cast<RobotId>(r) == m.sender) continue;
        if (m.receiver != kBroadcast && m.receiver != static_cast<RobotId>(r)) continue;
        if (loss_ > 0.0 && rng_.chance(loss_)) continue;
        inbox[r].push_back(m);
      }
    }
    in_flight_.clear();
    std::vector<Command> commands(n);
    last_sent.clear();
    for (std::size_t r = 0; r < n; ++r) {
      if (!alive[r]) continue;
      const auto id = static_cast<RobotId>(r);
      StepInput input{step, inbox[r], world.report(id, models_[r].self, step)};
      StepOutput out = agent_step(models_[r], states[r], input);
      commands[r] = out.command;
      for (Message& m : out.outbox) {
        last_sent.push_back(m);
        in_flight_.push_back(std::move(m));
      }
    }
    world.act(commands, alive);
    last_commands = commands;
    ++step;
  }

  // Runs until the world holds every task's goal; returns the steps taken or -1.
  template <class Check>
  int run_until_done(int max_steps, Check check) {
    for (int i = 0; i < max_steps; ++i) {
      run_step();
      check(*this);
      if (world.all_done()) return step;
    }
    return -1;
  }
  int run_until_done(int max_steps) {
    return run_until_done(max_steps, [](const Team&) {});
  }

  const Mission& mission() const { return mission_; }

  std::vector<AgentState> states;
  std::vector<bool> alive;
  std::vector<Message> last_sent;
  std::vector<Command> last_commands;
  int step = 0;

 private:
  Mission mission_;
  std::vector<AgentModel> models_;

 public:
  ToyWorld world;

 private:
  double loss_;
  Rng rng_;
  std::vector<Message> in_flight_;
};

}  // namespace cobuild::coord::testing
