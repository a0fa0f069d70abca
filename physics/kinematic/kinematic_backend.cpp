// The kinematic backend: the paper's abstract world. Point robots drive straight lines at a
// bounded speed, a find is a coverage sweep of the object's search area until the object is in
// sensor range, a push moves its block toward its slot only while enough synchronised live
// robots stand at it. No collisions, no obstacles: the paper simulates "the message exchange and
// execution of the missions", not bodies.
//
// Choices where the spec is silent (all documented here, see also the sim report):
// - A step is simulated in internal sub-steps of at most kInternalDt; motion and pushing are
//   resolved per sub-step, sub-step samples for video are linear interpolations inside one.
// - Only robots whose capabilities cover a task's make progress on it; others report `stuck`.
// - Sightings need the capability named "blob_finder" (kBlobFinderCapability, resolved once
//   here); estimates carry Gaussian noise of kEstimateNoise from the robot's own sensor stream
//   (Stream::robot_sensors, robot id).
// - Push pose: behind the block on the slot's far side, at block half size + robot radius,
//   coalition ranks spread sideways by one robot diameter. A robot within sensor range of its
//   block perceives the true position. One that reaches the believed pose without seeing the
//   block searches locally, as a real robot would: an Archimedean spiral out from the believed
//   position whose turns are spaced like the find sweep's lanes, for at most block_search_time
//   of driving, reporting `searching`; only then does it report `stuck`. A new belief starts
//   over; the same belief again (the push taken up anew) goes on with the robot's own spiral
//   where it stopped (physics/kinematic/block_search.hpp).
// - Bodies report only what they can know. A push is `done` for a body only when its block is
//   within its sensor range and placed (in its slot within the site tolerance): a body whose
//   block was placed while it was away keeps travelling to its believed push pose (and searches
//   there) until it sees the block in its slot. Its agent may learn it sooner by message.
// - Soft dependencies are the agents' knowledge, not world truth: a body pushes its block past the
//   hold line (one block half size plus the site tolerance short of its slot) only when its
//   command says soft_deps_completed, and a block moves past it only with at least the task's
//   required number of such pushers. A find that has found its object reports `ready` (found,
//   waiting: it stays where it saw the object) until its command says soft_deps_completed, then
//   `done`; the world's find_done_ is set at that moment, so the physical truth of a find is the
//   report of it.
// - Estimates: find reach = distance to the search area's centre, work = half the coverage sweep
//   (expected search path); push reach = distance to the believed block position, work = the
//   block's distance to its slot scaled by robot_speed / push_speed (the same time driving).
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "cobuild/coord/random.hpp"
#include "cobuild/physics/backend.hpp"
#include "kinematic/block_search.hpp"
#include "kinematic/kinematic_body.hpp"
#include "kinematic/push_motion.hpp"

namespace cobuild::physics {
namespace {

using coord::BodyTaskState;
using coord::Command;
using coord::TaskId;
using coord::TaskKind;
using kinematic::Block;
using kinematic::Body;
using kinematic::distance;
using kinematic::kArrived;

constexpr double kInternalDt = 0.25;     // s, longest internal sub-step
constexpr double kEstimateNoise = 0.05;  // m, stddev of reported object positions

class KinematicBackend final : public WorldBackend {
 public:
  KinematicBackend(const WorldModel& world, const coord::Mission& mission, std::uint64_t seed)
      : world_(world), mission_(mission), blob_finder_(mission.capability(kBlobFinderCapability)) {
    kinematic::validate_kinematic_world(world_, mission_);
    coord::Rng world_rng(coord::derive_seed(seed, coord::Stream::world));
    for (const ObjectSpec& object : world_.objects) {
      Block block;
      const Rect& r = object.region;
      block.position = {
          world_rng.uniform(r.center.x - r.half_extent.x, r.center.x + r.half_extent.x),
          world_rng.uniform(r.center.y - r.half_extent.y, r.center.y + r.half_extent.y)};
      block.half_extent = kind_of(world_, object).half_extent;
      block.angle = object.angle;
      blocks_.push_back(block);
    }
    for (const RobotPlacement& placement : world_.robots) {
      Body body;
      body.pose = placement.start;
      body.caps = placement.caps;
      if (placement.kind >= 0 && placement.kind < static_cast<int>(world_.robot_kinds.size())) {
        body.radius = world_.robot_kinds[placement.kind].radius;
      }
      body.sensors = coord::Rng(coord::derive_seed(seed, coord::Stream::robot_sensors,
                                                   static_cast<std::uint64_t>(placement.id)));
      for (const coord::Task& task : mission_.tasks) {
        if (body.caps.covers(task.required_caps)) body.capable_tasks.push_back(task.id);
      }
      bodies_.push_back(body);
    }
    find_done_.assign(mission_.tasks.size(), false);
    sweeps_.resize(mission_.tasks.size());
    sweep_lengths_.assign(mission_.tasks.size(), 0.0);
    search_centres_.assign(mission_.tasks.size(), Vec2{});
    for (const coord::Task& task : mission_.tasks) {
      if (task.kind != TaskKind::find) continue;
      sweeps_[task.id] =
          kinematic::coverage_sweep(world_.objects[task.object].region, world_.params.sensor_range);
      sweep_lengths_[task.id] = sweep_length(task.id);
      search_centres_[task.id] = world_.objects[task.object].region.center;
    }
  }

  std::string_view name() const override { return "kinematic"; }

  coord::BodyReport sense(RobotId robot, int step) override {
    coord::BodyReport report;
    sense_into(robot, step, report);
    return report;
  }

  void sense_into(RobotId robot, int step, coord::BodyReport& report) override {
    Body& body = bodies_.at(robot);
    auto estimates = std::move(report.estimates);
    auto sightings = std::move(report.sightings);
    auto observed_done = std::move(report.observed_done);
    estimates.clear();
    sightings.clear();
    observed_done.clear();
    report = coord::BodyReport{};
    report.estimates = std::move(estimates);
    report.sightings = std::move(sightings);
    report.observed_done = std::move(observed_done);
    report.step = step;
    report.pose = body.pose;
    report.task = body.task;
    report.task_state = body.state;
    if (body.found && body.task != coord::kNone &&
        mission_.tasks[body.task].kind == TaskKind::find) {
      report.has_object_estimate = true;
      report.object_estimate = body.estimate;
    }
    // Infeasible (the default) for the tasks its capabilities do not cover.
    report.estimates.resize(mission_.tasks.size());
    for (const TaskId id : body.capable_tasks)
      report.estimates[static_cast<std::size_t>(id)] = capable_estimate(body, mission_.tasks[id]);
    const bool camera = blob_finder_ && body.caps.has(*blob_finder_);
    // A pusher at its block touches it: without a camera it still knows where the block is, so
    // the block it moved is not lost to the robots that take the push over from it.
    if (!camera && body.at_block && body.task != coord::kNone &&
        mission_.tasks[body.task].kind == TaskKind::push) {
      const ObjectId object = mission_.tasks[body.task].object;
      report.sightings.push_back({object, noisy(body, blocks_[object].position)});
    }
    if (camera) {
      const Vec2 here{body.pose.x, body.pose.y};
      for (std::size_t i = 0; i < blocks_.size(); ++i) {
        if (surely_beyond(here, blocks_[i].position, world_.params.sensor_range) ||
            distance(here, blocks_[i].position) > world_.params.sensor_range)
          continue;
        report.sightings.push_back(
            {static_cast<coord::ObjectId>(i), noisy(body, blocks_[i].position)});
      }
      for (const TaskId id : placed_pushes_) {
        const Vec2 block = blocks_[mission_.tasks[id].object].position;
        if (!surely_beyond(here, block, world_.params.sensor_range) &&
            distance(here, block) <= world_.params.sensor_range) {
          report.observed_done.push_back(id);
        }
      }
    }
  }

  void act(std::span<const Command> commands, SubstepSink* sink) override {
    progress_.clear();
    {
      // Starting tasks (routes, sweeps) is the controllers' part of the profile; advance_robot
      // below is controller and motion in one, all counted as physics.
      const ProfileTimer controllers(profile_, &StepProfile::behaviours);
      for (std::size_t i = 0; i < bodies_.size(); ++i) {
        Body& body = bodies_[i];
        if (!body.alive) continue;
        const Command none;
        const Command& command = i < commands.size() ? commands[i] : none;
        if (command.task != body.task) start_task(body, command.task);
        body.push_enabled = command.push_enabled;
        body.soft_deps_completed = command.soft_deps_completed;
        body.coalition_size = std::max(1, command.coalition_size);
        body.coalition_rank = command.coalition_rank;
        take_known(body, command.known_objects);
      }
    }
    const ProfileTimer motion(profile_, &StepProfile::physics);
    const double step_duration = world_.params.step_duration;
    const int substeps =
        std::max(1, static_cast<int>(std::ceil(step_duration / kInternalDt - 1e-9)));
    const double dt = step_duration / substeps;
    const double step_start = static_cast<double>(steps_) * step_duration;
    const double period = sink != nullptr ? sink->sample_period() : 0.0;
    long next_sample = 0;
    if (period > 0.0) next_sample = static_cast<long>(std::floor(step_start / period + 1e-9)) + 1;
    for (int j = 0; j < substeps; ++j) {
      const WorldSnapshot before =
          period > 0.0 ? snapshot_at(step_start + j * dt) : WorldSnapshot{};
      for (Body& body : bodies_) {
        if (body.alive) advance_robot(body, world_.params.robot_speed * dt);
      }
      advance_blocks(dt);
      if (period <= 0.0) continue;
      const double t0 = step_start + j * dt;
      const double t1 = step_start + (j + 1) * dt;
      if (static_cast<double>(next_sample) * period > t1 + 1e-9) continue;
      const WorldSnapshot after = snapshot_at(t1);
      while (static_cast<double>(next_sample) * period <= t1 + 1e-9) {
        const double t = static_cast<double>(next_sample) * period;
        sink->on_substep(
            kinematic::interpolate(before, after, std::clamp((t - t0) / dt, 0.0, 1.0), t));
        ++next_sample;
      }
    }
    ++steps_;
  }

  void crash(RobotId robot) override {
    Body& body = bodies_.at(robot);
    body.alive = false;
    body.at_block = false;
  }

  WorldSnapshot snapshot() const override {
    return snapshot_at(static_cast<double>(steps_) * world_.params.step_duration);
  }

  std::vector<bool> tasks_done() const override {
    std::vector<bool> done(mission_.tasks.size(), false);
    for (const coord::Task& task : mission_.tasks)
      done[task.id] = task_done(task.id);
    return done;
  }

  std::vector<PushProgress> last_push_progress() const override { return progress_; }
  double distance_travelled() const override { return distance_; }

 private:
  double sweep_length(TaskId task) const {
    const std::vector<Vec2>& points = sweeps_[task];
    double length = 0.0;
    for (std::size_t i = 1; i < points.size(); ++i)
      length += distance(points[i - 1], points[i]);
    return length;
  }

  // True when one coordinate alone puts `b` beyond `range` of `a`, with a margin far above the
  // rounding of distance(), so that the exact test would say the same.
  static bool surely_beyond(Vec2 a, Vec2 b, double range) {
    constexpr double kMargin = 1e-6;  // m
    return std::abs(a.x - b.x) > range + kMargin || std::abs(a.y - b.y) > range + kMargin;
  }

  Vec2 noisy(Body& body, Vec2 truth) const {
    return {truth.x + body.sensors.normal(0.0, kEstimateNoise),
            truth.y + body.sensors.normal(0.0, kEstimateNoise)};
  }

  // The first sighting of `object` in the body's known objects (body.known_first indexes them).
  const coord::ObjectSighting* known_object(const Body& body, ObjectId object) const {
    if (object < 0 || static_cast<std::size_t>(object) >= body.known_first.size()) return nullptr;
    const int at = body.known_first[static_cast<std::size_t>(object)];
    return at < 0 ? nullptr : &body.known[static_cast<std::size_t>(at)];
  }

  // Takes the command's known objects and indexes them by object, first sighting first, as a
  // search of them in order would find (only the old entries are cleared).
  void take_known(Body& body, const std::vector<coord::ObjectSighting>& known) const {
    if (body.known_first.size() != blocks_.size()) body.known_first.assign(blocks_.size(), -1);
    for (const coord::ObjectSighting& old : body.known) {
      if (old.object >= 0 && static_cast<std::size_t>(old.object) < blocks_.size())
        body.known_first[static_cast<std::size_t>(old.object)] = -1;
    }
    body.known = known;
    for (std::size_t k = 0; k < body.known.size(); ++k) {
      const ObjectId object = body.known[k].object;
      if (object < 0 || static_cast<std::size_t>(object) >= blocks_.size()) continue;
      int& first = body.known_first[static_cast<std::size_t>(object)];
      if (first < 0) first = static_cast<int>(k);
    }
  }

  // The estimate of a task the body's capabilities cover.
  coord::TaskEstimate capable_estimate(const Body& body, const coord::Task& task) const {
    coord::TaskEstimate out;
    const Vec2 here{body.pose.x, body.pose.y};
    if (task.kind == TaskKind::find) {
      out.feasible = true;
      out.reach = distance(here, search_centres_[task.id]);
      out.work = 0.5 * sweep_lengths_[task.id];
      return out;
    }
    const coord::ObjectSighting* known = known_object(body, task.object);
    if (known == nullptr) return out;
    const Vec2 slot = slot_position(task.object);
    out.feasible = true;
    out.reach = distance(here, known->position);
    out.work =
        distance(known->position, slot) * world_.params.robot_speed / world_.params.push_speed;
    return out;
  }

  Vec2 slot_position(ObjectId object) const {
    return physics::slot_of(world_, world_.objects[object]).position;
  }

  void start_task(Body& body, TaskId task) {
    body.task = task;
    body.found = false;
    body.at_block = false;
    body.waypoint = 0;
    body.reversed = false;
    kinematic::end_block_search(body);  // its spent searches it keeps: it may take the task again
    body.state = task == coord::kNone ? BodyTaskState::idle : BodyTaskState::travelling;
    if (task == coord::kNone || mission_.tasks[task].kind != TaskKind::find) return;
    // Start the sweep at whichever end of it is nearer.
    const std::vector<Vec2>& points = sweeps_[task];
    const Vec2 here{body.pose.x, body.pose.y};
    body.reversed = distance(here, points.back()) < distance(here, points.front());
  }

  // Moves toward `target` by at most `budget`; returns the budget left.
  double move_toward(Body& body, Vec2 target, double budget) {
    const double travel = kinematic::move_toward(body, target, budget);
    distance_ += travel;
    return budget - travel;
  }

  void advance_robot(Body& body, double budget) {
    if (body.task == coord::kNone) return;
    const coord::Task& task = mission_.tasks[body.task];
    if (!body.caps.covers(task.required_caps)) {
      body.state = BodyTaskState::stuck;
      return;
    }
    if (task.kind == TaskKind::find) {
      advance_find(body, task, budget);
    } else {
      advance_push(body, task, budget);
    }
  }

  void check_sighting(Body& body, const coord::Task& task) {
    const Vec2 truth = blocks_[task.object].position;
    if (distance({body.pose.x, body.pose.y}, truth) > world_.params.sensor_range) return;
    body.found = true;
    body.estimate = noisy(body, truth);
    finish_find(body, task);
  }

  // A find that has found its object completes only once its agent knows the soft dependencies
  // completed; until then it reports `ready` and waits where it is.
  void finish_find(Body& body, const coord::Task& task) {
    if (!body.soft_deps_completed) {
      body.state = BodyTaskState::ready;
      return;
    }
    body.state = BodyTaskState::done;
    find_done_[task.id] = true;
  }

  void advance_find(Body& body, const coord::Task& task, double budget) {
    if (body.found) {
      if (body.state != BodyTaskState::done) finish_find(body, task);
      return;
    }
    check_sighting(body, task);
    const std::vector<Vec2>& points = sweeps_[task.id];
    const Rect& region = world_.objects[task.object].region;
    // Bounded loop: every pass either reaches a waypoint or spends the whole budget.
    for (std::size_t guard = 0; !body.found && budget > 0.0 && guard < 2 * points.size() + 2;
         ++guard) {
      const std::size_t index = body.reversed ? points.size() - 1 - body.waypoint : body.waypoint;
      budget = move_toward(body, points[index], budget);
      const bool inside = std::abs(body.pose.x - region.center.x) <= region.half_extent.x + 1e-9 &&
                          std::abs(body.pose.y - region.center.y) <= region.half_extent.y + 1e-9;
      if (inside || body.state == BodyTaskState::searching) body.state = BodyTaskState::searching;
      check_sighting(body, task);
      if (distance({body.pose.x, body.pose.y}, points[index]) <= kArrived) {
        body.waypoint = (body.waypoint + 1) % points.size();  // sweep again if it was missed
      }
    }
  }

  void advance_push(Body& body, const coord::Task& task, double budget) {
    const Block& block = blocks_[task.object];
    if (block.placed && sees(body, block)) {
      body.state = BodyTaskState::done;  // it sees its block in its slot
      body.at_block = false;
      kinematic::end_block_search(body);
      kinematic::forget_spent_searches(body, task.object);
      return;
    }
    const Vec2 here{body.pose.x, body.pose.y};
    const bool sees_block = distance(here, block.position) <= world_.params.sensor_range;
    Vec2 believed;
    if (sees_block) {
      believed = block.position;
    } else if (const coord::ObjectSighting* known = known_object(body, task.object)) {
      believed = known->position;
    } else {
      body.state = BodyTaskState::stuck;
      body.at_block = false;
      return;
    }
    if (sees_block || distance(believed, body.search.centre) > kArrived) {
      kinematic::end_block_search(body);
      if (sees_block) kinematic::forget_spent_searches(body, task.object);
    }
    if (body.search.active || body.search.over) {
      kinematic::search_for_block(body, task.object, block, budget, search_limits(), distance_);
      return;
    }
    const Vec2 pose = kinematic::push_pose(slot_position(task.object), believed, block.half_extent,
                                           body.radius, body.coalition_rank, body.coalition_size);
    move_toward(body, pose, budget);
    const bool arrived = distance({body.pose.x, body.pose.y}, pose) <= kArrived;
    if (!arrived) {
      body.at_block = false;
      body.state = BodyTaskState::travelling;
      return;
    }
    if (!sees_block && !sees(body, block)) {
      // The block is not where it was believed to be.
      body.at_block = false;
      kinematic::begin_block_search(body, task.object, believed, world_.params.sensor_range);
      kinematic::search_for_block(body, task.object, block, 0.0, search_limits(), distance_);
      return;
    }
    if (!sees_block) return;  // it now sees the block; it goes to the true pose next sub-step
    body.at_block = true;
    if (body.state != BodyTaskState::pushing) body.state = BodyTaskState::ready;
  }

  bool sees(const Body& body, const Block& block) const {
    return distance({body.pose.x, body.pose.y}, block.position) <= world_.params.sensor_range;
  }

  kinematic::SearchLimits search_limits() const {
    return {world_.params.sensor_range,
            world_.params.block_search_time * world_.params.robot_speed};
  }

  bool task_done(TaskId id) const {
    const coord::Task& task = mission_.tasks[id];
    return task.kind == TaskKind::find ? find_done_[id] : blocks_[task.object].placed;
  }

  // Adds the push tasks of `object`, just placed, to placed_pushes_ (kept ascending).
  void note_placed(ObjectId object) {
    for (const coord::Task& task : mission_.tasks) {
      if (task.kind != TaskKind::push || task.object != object) continue;
      const auto at = std::lower_bound(placed_pushes_.begin(), placed_pushes_.end(), task.id);
      if (at == placed_pushes_.end() || *at != task.id) placed_pushes_.insert(at, task.id);
    }
  }

  // Only a push task's own bodies take part in its step: they are gathered once, in id order.
  void gather_bodies_on_tasks() {
    bodies_on_task_.resize(mission_.tasks.size());
    for (std::vector<RobotId>& on_task : bodies_on_task_)
      on_task.clear();
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      const Body& body = bodies_[i];
      if (body.alive && body.task != coord::kNone &&
          static_cast<std::size_t>(body.task) < bodies_on_task_.size()) {
        bodies_on_task_[static_cast<std::size_t>(body.task)].push_back(static_cast<RobotId>(i));
      }
    }
  }

  void advance_blocks(double dt) {
    gather_bodies_on_tasks();
    for (const coord::Task& task : mission_.tasks) {
      if (task.kind != TaskKind::push) continue;
      Block& block = blocks_[task.object];
      if (block.placed) continue;
      const std::vector<RobotId>& on_task = bodies_on_task_[static_cast<std::size_t>(task.id)];
      std::vector<RobotId>& pushers = pushers_;
      pushers.clear();
      for (const RobotId id : on_task) {
        const Body& body = bodies_[id];
        if (body.at_block && body.push_enabled) pushers.push_back(id);
      }
      for (const RobotId id : on_task) {
        Body& body = bodies_[id];
        if (body.at_block) body.state = BodyTaskState::ready;
      }
      if (static_cast<int>(pushers.size()) < task.required_robots) continue;
      int willing = 0;  // pushers whose agents know the soft dependencies completed
      for (RobotId id : pushers) {
        bodies_[id].state = BodyTaskState::pushing;
        willing += bodies_[id].soft_deps_completed ? 1 : 0;
      }
      const ObjectSpec& object = world_.objects[task.object];
      const SiteSpec& site = site_of(world_, object);
      const SlotSpec& slot_spec = physics::slot_of(world_, object);
      const Vec2 slot = slot_spec.position;
      const double gap = distance(block.position, slot);
      const double hold = willing >= task.required_robots
                              ? 0.0
                              : site.tolerance + std::max(block.half_extent.x, block.half_extent.y);
      const double travel = std::min(world_.params.push_speed * dt, std::max(0.0, gap - hold));
      if (travel > 0.0 && gap > 1e-12) {
        kinematic::turn_toward_slot(block, slot_spec, site.tolerance, gap, travel);
        const double dx = (slot.x - block.position.x) / gap * travel;
        const double dy = (slot.y - block.position.y) / gap * travel;
        block.position.x += dx;
        block.position.y += dy;
        for (RobotId id : pushers) {
          bodies_[id].pose.x += dx;
          bodies_[id].pose.y += dy;
          distance_ += travel;
        }
        kinematic::record_progress(progress_, task.id, pushers);
      }
      if (hold == 0.0 && pose_in_slot(site, slot_spec, block.half_extent,
                                      {block.position.x, block.position.y, block.angle})) {
        block.placed = true;
        note_placed(task.object);
        // Done for the bodies that see it placed; the others learn it by sensing it later.
        for (const RobotId id : on_task) {
          Body& body = bodies_[id];
          if (sees(body, block)) {
            body.state = BodyTaskState::done;
            body.at_block = false;
          }
        }
      }
    }
  }

  WorldSnapshot snapshot_at(double time) const {
    return kinematic::snapshot_of(time, bodies_, blocks_, mission_, find_done_);
  }

  WorldModel world_;
  coord::Mission mission_;
  std::optional<coord::Capability> blob_finder_;  // the camera, if the mission declares it
  std::vector<Body> bodies_;
  std::vector<Block> blocks_;
  std::vector<bool> find_done_;
  std::vector<std::vector<Vec2>> sweeps_;
  std::vector<double> sweep_lengths_;  // m, of each find's sweep (0 for a push)
  std::vector<Vec2> search_centres_;   // m, of each find's search area (0 for a push)
  std::vector<TaskId> placed_pushes_;  // the push tasks whose block is placed, ascending
  // Per push task, the live bodies on it (ascending), gathered once per sub-step for
  // advance_blocks.
  std::vector<std::vector<RobotId>> bodies_on_task_;
  std::vector<RobotId> pushers_;
  std::vector<PushProgress> progress_;
  double distance_ = 0.0;  // m
  long steps_ = 0;
};

}  // namespace

std::unique_ptr<WorldBackend> make_kinematic_backend(const WorldModel& world,
                                                     const coord::Mission& mission,
                                                     std::uint64_t seed) {
  return std::make_unique<KinematicBackend>(world, mission, seed);
}

}  // namespace cobuild::physics
