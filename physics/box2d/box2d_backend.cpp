// The box2d world backend: real bodies, wheels with bounded forces, sonar and blob finder, and
// task behaviours closing their loops at the physics rate (see behaviours.hpp).
#include <algorithm>
#include <cmath>

#include "box2d/behaviours.hpp"
#include "box2d/box2d_world.hpp"
#include "box2d/contact_impulses.hpp"
#include "box2d/site.hpp"
#include "cobuild/physics/backend.hpp"

namespace cobuild::physics {
namespace {

using namespace box2d;

constexpr int kVelocityIterations = 6;
constexpr int kPositionIterations = 2;
constexpr double kCostResolution = 0.25;  // m, grid of the cost distance fields

class Box2dBackend final : public WorldBackend {
 public:
  Box2dBackend(const WorldModel& world, const coord::Mission& mission, std::uint64_t seed)
      : model_(world),
        mission_(mission),
        physics_(build_world(model_, draw_block_starts(model_, seed))),
        costs_(model_, kCostResolution),
        coalitions_(mission_.tasks.size()),
        found_(model_.objects.size(), false),
        sweep_lengths_(model_.robot_kinds.size() * mission_.tasks.size() * 4, std::nan("")) {
    for (const RobotKind& kind : model_.robot_kinds) {
      robot_maps_.emplace_back(model_, 0.1, kind.radius + 0.05);
    }
    for (const BlockKindSpec& kind : model_.block_kinds) {
      block_maps_.push_back(block_map(model_, kind));
      const BlockRouteParams& route = model_.behaviour.block_route;
      block_maps_.back().set_path_style(
          PathStyle{route.clearance, route.clearance_weight, route.turn_cost});
    }
    // The map is fixed, so is every slot's entry direction.
    for (const ObjectSpec& object : model_.objects) {
      entry_axes_.push_back(slot_entry_direction(block_maps_[static_cast<std::size_t>(object.kind)],
                                                 site_of(model_, object), slot_of(model_, object)));
    }
    for (const RobotPlacement& placement : model_.robots) {
      RobotRuntime robot;
      robot.id = placement.id;
      robot.kind_index = placement.kind;
      robot.kind = &model_.robot_kinds[placement.kind];
      robot.behaviour = &model_.behaviour;
      robot.body = physics_.robots[placement.id].body;
      robot.rng = coord::Rng(coord::derive_seed(seed, coord::Stream::robot_sensors,
                                                static_cast<std::uint64_t>(placement.id)));
      robot.last_position = Vec2{placement.start.x, placement.start.y};
      robots_.push_back(robot);
    }
    for (std::size_t i = 0; i < model_.objects.size(); ++i) {
      const BlockKindSpec& spec = kind_of(model_, model_.objects[i]);
      camera_targets_.push_back(CameraTarget{physics_.blocks[i], BodyTag::block,
                                             static_cast<int>(i), spec.channel, spec.half_extent,
                                             false});
    }
    for (const RobotRuntime& robot : robots_) {
      camera_targets_.push_back(CameraTarget{robot.body,
                                             BodyTag::robot,
                                             robot.id,
                                             kRobotBlobChannel,
                                             {robot.kind->radius, robot.kind->radius},
                                             true});
    }
    physics_.world->SetContactListener(&impulses_);
    dt_ = model_.params.physics_dt;
    substeps_ = std::max(1, static_cast<int>(std::lround(model_.params.step_duration / dt_)));
    BehaviourContext ctx = context();
    for (RobotRuntime& robot : robots_)
      sense_all(ctx, robot);
    update_truth();
  }

  std::string_view name() const override { return "box2d"; }

  coord::BodyReport sense(RobotId id, int step) override {
    RobotRuntime& robot = robots_[id];
    coord::BodyReport report;
    report.step = step;
    const b2Vec2 p = robot.body->GetPosition();
    report.pose = Pose2{p.x, p.y, robot.body->GetAngle()};
    report.task = robot.task;
    report.task_state = robot.state;
    report.has_object_estimate = robot.has_estimate;
    report.object_estimate = robot.estimate;
    report.estimates = estimates(robot);
    report.sightings = sightings(robot);
    if (robot.command.role == coord::ExecutionRole::leader) report.formation = robot.formation;
    report.regrip_wanted = robot.regrip_wanted;
    const bool pushes =
        robot.task != coord::kNone && mission_.tasks[robot.task].kind == coord::TaskKind::push;
    report.status = body_status(robot, pushes, time_);
    robot.regrip_wanted = false;
    return report;
  }

  void act(std::span<const coord::Command> commands, SubstepSink* sink) override {
    BehaviourContext ctx = context();
    {
      const ProfileTimer controllers(profile_, &StepProfile::behaviours);
      for (RobotRuntime& robot : robots_) {
        if (!robot.alive || static_cast<std::size_t>(robot.id) >= commands.size()) continue;
        const coord::Command& command = commands[robot.id];
        const bool new_task = command.task != robot.task;
        robot.command = command;
        note_known_built(ctx, robot);
        if (new_task) start_task(ctx, robot);
        absorb_formation(robot, time_);
        hear_crashes(robot, time_);
      }
    }
    std::vector<Vec2> blocks_before;
    std::vector<double> speeds_before;  // m/s
    for (const b2Body* block : physics_.blocks) {
      blocks_before.push_back(from_b2(block->GetPosition()));
      speeds_before.push_back(block->GetLinearVelocity().Length());
    }
    impulses_.reset(robots_.size(), physics_.blocks.size());
    for (RobotRuntime& robot : robots_) {
      robot.drive_impulse = 0.0;
      robot.wheel_impulse = Vec2{};
    }
    const double sample = sink != nullptr ? sink->sample_period() : 0.0;
    for (int sub = 0; sub < substeps_; ++sub) {
      ctx.time = time_;
      {
        const ProfileTimer controllers(profile_, &StepProfile::behaviours);
        for (RobotRuntime& robot : robots_) {
          if (!robot.alive) continue;
          const DriveCommand drive = step_behaviour(ctx, robot);
          const double force = apply_drive(*robot.body, *robot.kind, drive, dt_, robot.drive);
          const b2Vec2 forward = robot.body->GetWorldVector(b2Vec2(1.0f, 0.0f));
          robot.wheel_impulse.x += force * forward.x * dt_;
          robot.wheel_impulse.y += force * forward.y * dt_;
          if (robot.task != coord::kNone && robot.plan.block >= 0) {
            // The part of the wheels' force that drives it towards its task's block (a robot
            // braking, or backing away, does not push it).
            const b2Vec2 to_block =
                physics_.blocks[robot.plan.block]->GetPosition() - robot.body->GetPosition();
            const double towards = b2Dot(forward, to_block) / std::max(1e-6f, to_block.Length());
            robot.drive_impulse += std::max(0.0, force * towards) * dt_;
          }
        }
      }
      {
        const ProfileTimer motion(profile_, &StepProfile::physics);
        physics_.world->Step(static_cast<float>(dt_), kVelocityIterations, kPositionIterations);
      }
      ++substep_count_;
      time_ = static_cast<double>(substep_count_) * dt_;
      for (RobotRuntime& robot : robots_) {
        const Vec2 p = from_b2(robot.body->GetPosition());
        // A robot standing still adds hypot(0, 0) = 0: skipped (most of the team waits).
        if (p.x == robot.last_position.x && p.y == robot.last_position.y) continue;
        robot.distance += std::hypot(p.x - robot.last_position.x, p.y - robot.last_position.y);
        robot.last_position = p;
      }
      if (sink != nullptr && sample > 0.0 && time_ + 1e-9 >= next_sample_) {
        next_sample_ = time_ + sample;
        sink->on_substep(snapshot());
      }
    }
    ctx.time = time_;
    {
      const ProfileTimer sensors(profile_, &StepProfile::sensing);
      for (RobotRuntime& robot : robots_) {
        if (!robot.alive) continue;
        sense_all(ctx, robot);
        if (robot.task != coord::kNone && robot.has_estimate &&
            mission_.tasks[robot.task].kind == coord::TaskKind::find) {
          found_[mission_.tasks[robot.task].object] = true;
        }
      }
    }
    update_truth();
    record_push_progress(blocks_before, speeds_before);
  }

  std::vector<PushProgress> last_push_progress() const override { return push_progress_; }

  double distance_travelled() const override {
    double total = 0.0;
    for (const RobotRuntime& robot : robots_)
      total += robot.distance;
    return total;
  }

  void crash(RobotId id) override {
    RobotRuntime& robot = robots_[id];
    if (!robot.alive) return;
    robot.alive = false;
    robot.task = coord::kNone;
    robot.state = coord::BodyTaskState::idle;
    robot.sonar.clear();
    robot.sightings.clear();
    // Crash-stop: the body stops dead and its motors lose power; it stays where it died unless
    // something shoves it, rolling on its unpowered wheels or skidding on its tyres.
    robot.body->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
    robot.body->SetAngularVelocity(0.0f);
    fit_unpowered_wheels(physics_, id, *robot.kind);
  }

  WorldSnapshot snapshot() const override {
    WorldSnapshot snap;
    snap.time = time_;
    for (const RobotRuntime& robot : robots_) {
      RobotSnapshot r;
      r.id = robot.id;
      const b2Vec2 p = robot.body->GetPosition();
      r.pose = Pose2{p.x, p.y, robot.body->GetAngle()};
      r.alive = robot.alive;
      r.task = robot.task;
      r.task_state = robot.state;
      r.sonar = robot.sonar;
      for (const Sighting& s : robot.sightings)
        r.blobs.push_back(s.blob);
      snap.robots.push_back(std::move(r));
    }
    for (std::size_t i = 0; i < physics_.blocks.size(); ++i) {
      BlockSnapshot b;
      b.id = static_cast<ObjectId>(i);
      const b2Vec2 p = physics_.blocks[i]->GetPosition();
      b.pose = Pose2{p.x, p.y, physics_.blocks[i]->GetAngle()};
      b.placed = placed_slot_[i] >= 0;
      b.found = found_block_[i];
      snap.blocks.push_back(b);
    }
    return snap;
  }

  std::vector<bool> tasks_done() const override { return done_; }

 private:
  BehaviourContext context() {
    BehaviourContext ctx{model_,      mission_,    physics_, robot_maps_,     block_maps_,
                         entry_axes_, coalitions_, robots_,  camera_targets_, time_,
                         dt_,         {},          {}};
    ctx.block_placed_for = [this](coord::TaskId task, int block) {
      const ObjectSpec& object = model_.objects[mission_.tasks[task].object];
      return resting_in(block, object) && model_.objects[block].kind == object.kind;
    };
    ctx.block_in_site = [this](int block) { return in_any_slot(block) >= 0; };
    return ctx;
  }

  // The farthest a block of `spec` can slide in `step` seconds from speed `v0` when robots of
  // `carried` kilograms in all ride along against it and drive it with at most `drive` newtons:
  // the whole train brakes by the block's ground friction less the drive. A block at rest that the
  // drive cannot overcome does not move at all. Zero when the drive can overcome the friction.
  static double farthest_slide(const BlockKindSpec& spec, double v0, double drive, double carried,
                               double step) {
    const double friction = spec.friction * spec.mass * kGravity;     // N
    const double accel = (drive - friction) / (spec.mass + carried);  // m/s^2
    if (accel >= 0.0) return 0.0;  // they can drive it: any motion may be their push
    if (v0 + accel * step <= 0.0) return v0 * v0 / (-2.0 * accel);  // stops within the step
    return v0 * step + accel * step * step / 2.0;
  }

  // Push progress for the invariant check: a task's block that moved in this step further than the
  // robots in contact could have slid it (farthest_slide: coasting after a stop, or a block that
  // k - 1 robots keep sliding a little longer, is no progress), with the live robots of the task
  // that pushed it: drove forwards and pressed on it, directly or through another body, with
  // an impulse of at least a fiftieth of one robot's full drive over the step. Bumps by robots of
  // other tasks add force but are not the task's push.
  // The block each push task's robots move, for the books, in one pass over the team: its
  // leader's, else the first live member's (in id order) that has one; -1 none.
  std::vector<int> task_blocks() const {
    std::vector<int> blocks(mission_.tasks.size(), -1);
    std::vector<bool> from_leader(mission_.tasks.size(), false);
    for (const RobotRuntime& robot : robots_) {
      if (!robot.alive || robot.task == coord::kNone || robot.plan.block < 0) continue;
      const auto t = static_cast<std::size_t>(robot.task);
      if (from_leader[t]) continue;
      const bool leads = robot.command.role == coord::ExecutionRole::leader;
      if (leads || blocks[t] < 0) blocks[t] = robot.plan.block;
      from_leader[t] = leads;
    }
    return blocks;
  }

  void record_push_progress(const std::vector<Vec2>& blocks_before,
                            const std::vector<double>& speeds_before) {
    constexpr double kNudge = 0.05;       // m, a robot bumping into it and the solver's slop
    const double step = substeps_ * dt_;  // s
    push_progress_.clear();
    const std::vector<int> blocks = task_blocks();
    impulses_.index_contacts();
    std::vector<RobotId> candidates;  // the robots that may push a task's block
    std::vector<bool> pushing;        // per candidate
    for (const coord::Task& task : mission_.tasks) {
      const int block = blocks[static_cast<std::size_t>(task.id)];
      if (task.kind != coord::TaskKind::push || block < 0) continue;
      const BlockKindSpec& spec = kind_of(model_, model_.objects[block]);
      PushProgress progress;
      progress.task = task.id;
      // An impulse that counts: a fiftieth of the robot's full drive (both wheels) over the step.
      const auto pressing = [&](const RobotRuntime& robot, double impulse) {
        return impulse > 0.02 * 2.0 * robot.kind->max_wheel_force * step;
      };
      // A robot pushes with its wheels driving forwards, not with the momentum it brakes off.
      const auto driving = [&](const RobotRuntime& robot) {
        return robot.alive && pressing(robot, robot.drive_impulse);
      };
      // A push needs a contact with the block: only the robots touching it, or touching a robot
      // that does, can push it or be carried with it (in id order, as the sums go).
      const std::vector<RobotId>& touching = impulses_.touching(block);
      if (touching.empty()) continue;
      candidates.assign(touching.begin(), touching.end());
      for (RobotId robot : touching) {
        const std::vector<RobotId>& behind = impulses_.pressed_by(robot);
        candidates.insert(candidates.end(), behind.begin(), behind.end());
      }
      std::sort(candidates.begin(), candidates.end());
      candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
      double drive = 0.0;    // N, the most the robots in contact driving forwards could give it
      double carried = 0.0;  // kg of the robots in contact, riding along with it
      pushing.assign(candidates.size(), false);
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        const RobotRuntime& robot = robots_[static_cast<std::size_t>(candidates[i])];
        pushing[i] = driving(robot) && robot.task == task.id &&
                     pressing(robot, impulses_.on(robot.id, block));
      }
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        const RobotRuntime& robot = robots_[static_cast<std::size_t>(candidates[i])];
        bool behind_a_body = false;  // pressing on a body that touches the block
        for (RobotId other_id : touching) {
          if (other_id == robot.id) continue;
          const RobotRuntime& other = robots_[static_cast<std::size_t>(other_id)];
          if (impulses_.between(robot.id, other.id) > 0.0) behind_a_body = true;
          // A member pushing the block through another body that presses on it (a partner on
          // crowded lanes, a crashed robot it pushes through) pushes too.
          if (driving(robot) && robot.task == task.id &&
              pressing(other, impulses_.on(other.id, block)) &&
              pressing(robot, impulses_.between(robot.id, other.id))) {
            pushing[i] = true;
          }
        }
        if (!(impulses_.on(robot.id, block) > 0.0) && !behind_a_body) continue;
        carried += robot.kind->mass;
        // Its own pushers at their full drive; anyone else driving into it at theirs (a block
        // that runs into a robot standing in its way presses on it, but is not driven by it).
        const bool others =
            robot.alive && robot.task != task.id &&
            pressing(robot, impulses_.on(robot.id, block)) &&
            pressing(robot, impulse_towards(robot.wheel_impulse, from_b2(robot.body->GetPosition()),
                                            from_b2(physics_.blocks[block]->GetPosition())));
        if (pushing[i] || others) drive += 2.0 * robot.kind->max_wheel_force;
      }
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        if (pushing[i]) progress.pushers.push_back(candidates[i]);
      }
      const double coast = farthest_slide(spec, speeds_before[block], drive, carried, step);
      const Vec2 now = from_b2(physics_.blocks[block]->GetPosition());
      const Vec2 before = blocks_before[block];
      if (std::hypot(now.x - before.x, now.y - before.y) < coast + kNudge) continue;
      if (!progress.pushers.empty()) push_progress_.push_back(progress);
    }
  }

  // The slot a block is built into: one meant for its kind (a block resting in another kind's
  // slot is in the way, not built).
  // Block `block` rests in the slot of `object` (in that object's site).
  bool resting_in(int block, const ObjectSpec& object) const {
    return resting_in_slot(
        *physics_.blocks[static_cast<std::size_t>(block)],
        kind_of(model_, model_.objects[static_cast<std::size_t>(block)]).half_extent,
        site_of(model_, object), slot_of(model_, object));
  }

  // The object whose slot the block is built into, -1 none.
  int in_any_slot(int block) const {
    for (const ObjectSpec& object : model_.objects) {
      if (object.kind != model_.objects[block].kind) continue;
      if (resting_in(block, object)) return object.id;
    }
    return -1;
  }

  // A block built into a slot stays there while it is within the slot's tolerances
  // (placed_in_slot); otherwise it is built into the first slot of its kind it rests in.
  int built_into(int block, int was) const {
    if (was >= 0) {
      const ObjectSpec& object = model_.objects[static_cast<std::size_t>(was)];
      if (placed_in_slot(
              *physics_.blocks[static_cast<std::size_t>(block)],
              kind_of(model_, model_.objects[static_cast<std::size_t>(block)]).half_extent,
              site_of(model_, object), slot_of(model_, object), true)) {
        return was;
      }
    }
    return in_any_slot(block);
  }

  bool slot_built(const ObjectSpec& object) const {
    return std::find(placed_slot_.begin(), placed_slot_.end(), object.id) != placed_slot_.end();
  }

  void update_truth() {
    placed_slot_.resize(physics_.blocks.size(), -1);
    found_block_.assign(physics_.blocks.size(), false);
    for (std::size_t b = 0; b < physics_.blocks.size(); ++b) {
      placed_slot_[b] = built_into(static_cast<int>(b), placed_slot_[b]);
    }
    for (std::size_t o = 0; o < found_.size(); ++o) {
      if (found_[o]) found_block_[o] = true;
    }
    done_.assign(mission_.tasks.size(), false);
    for (const coord::Task& task : mission_.tasks) {
      const ObjectSpec& object = model_.objects[task.object];
      done_[task.id] =
          task.kind == coord::TaskKind::find ? bool(found_[task.object]) : slot_built(object);
    }
  }

  // The body's estimate of every mission task: path lengths from where it stands, read from
  // cached fields once its start cell is found, and the work of the task's share.
  std::vector<coord::TaskEstimate> estimates(RobotRuntime& robot) {
    std::vector<coord::TaskEstimate> out(mission_.tasks.size());
    const Vec2 p = from_b2(robot.body->GetPosition());
    const CapabilitySet& caps = model_.robots[robot.id].caps;
    const int from_cell = costs_.robot_cell(robot.kind_index, p);
    // Where the robot believes each object is (believed_object_position): the first of its
    // command's known objects naming it, else its region's centre.
    believed_.assign(model_.objects.size(), -1);
    const std::vector<coord::ObjectSighting>& known = robot.command.known_objects;
    for (std::size_t i = known.size(); i-- > 0;)
      believed_[static_cast<std::size_t>(known[i].object)] = static_cast<int>(i);
    for (const coord::Task& task : mission_.tasks) {
      coord::TaskEstimate& e = out[task.id];
      const ObjectSpec& object = model_.objects[task.object];
      if (!caps.covers(task.required_caps)) continue;
      if (task.kind == coord::TaskKind::find) {
        const Rect& r = object.region;
        const bool inside = std::abs(p.x - r.center.x) <= r.half_extent.x &&
                            std::abs(p.y - r.center.y) <= r.half_extent.y;
        e.reach = inside ? 0.0 : costs_.robot_path_from(robot.kind_index, from_cell, r.center);
        // Work: the sweep of the region (m driven).
        e.work = sweep_length(robot, task, p);
        e.feasible = e.reach >= 0.0;
      } else {
        const int seen = believed_[static_cast<std::size_t>(task.object)];
        const Vec2 at =
            seen >= 0 ? known[static_cast<std::size_t>(seen)].position : object.region.center;
        const BlockKindSpec& spec = kind_of(model_, object);
        e.reach = costs_.robot_path_from(robot.kind_index, from_cell, at);
        const double haul = costs_.block_path(object, at);
        // Work in m-equivalent: the friction work of the robot's share of the haul
        // (mu m g * haul / robots, in J) over the robot's full drive force (2 wheels, in N),
        // i.e. how far the robot could drive at full force on the same energy.
        const double friction = spec.friction * spec.mass * kGravity;
        e.work = friction * std::max(0.0, haul) / std::max(1, task.required_robots) /
                 (2.0 * robot.kind->max_wheel_force);
        e.feasible = e.reach >= 0.0 && haul >= 0.0;
      }
    }
    return out;
  }

  // The length of the robot's sweep of a find task's region from `p`: it depends on `p` only
  // through the corner the sweep starts from, so each kind's four are computed once.
  double sweep_length(const RobotRuntime& robot, const coord::Task& task, Vec2 p) {
    constexpr double kMargin = 0.5;  // m, the sweep's margin inside the region
    const Rect& r = model_.objects[task.object].region;
    const std::size_t at = (static_cast<std::size_t>(robot.kind_index) * mission_.tasks.size() +
                            static_cast<std::size_t>(task.id)) *
                               4 +
                           static_cast<std::size_t>(sweep_corner(r, kMargin, p));
    if (std::isnan(sweep_lengths_[at])) {
      const double spacing = std::max(1.5, robot.kind->camera.max_range * 0.8);
      sweep_lengths_[at] = polyline_length(sweep_waypoints(r, spacing, kMargin, p));
    }
    return sweep_lengths_[at];
  }

  std::vector<coord::ObjectSighting> sightings(RobotRuntime& robot) const {
    std::vector<coord::ObjectSighting> out;
    if (robot.has_estimate && robot.task != coord::kNone) {
      out.push_back(coord::ObjectSighting{mission_.tasks[robot.task].object, robot.estimate});
    }
    // Blocks the camera sees that match an object the agent knows: its updated position.
    for (const Sighting& s : robot.sightings) {
      if (s.tag != BodyTag::block) continue;
      const int kind = block_kind_of_channel(model_.block_kinds, s.blob.channel);
      if (kind < 0) continue;
      const BlockKindSpec& spec = model_.block_kinds[static_cast<std::size_t>(kind)];
      const Vec2 at = estimate_position(*robot.body, *robot.kind, s.blob,
                                        std::min(spec.half_extent.x, spec.half_extent.y));
      coord::ObjectId best = coord::kNone;
      double best_d = 1.2;
      for (const coord::ObjectSighting& known : robot.command.known_objects) {
        if (model_.objects[known.object].kind != kind) continue;
        const double d = std::hypot(known.position.x - at.x, known.position.y - at.y);
        if (d < best_d) {
          best_d = d;
          best = known.object;
        }
      }
      if (best != coord::kNone) out.push_back(coord::ObjectSighting{best, at});
    }
    return out;
  }

  WorldModel model_;
  coord::Mission mission_;
  ContactImpulses impulses_;  // before physics_: the world holds a pointer to it
  PhysicsWorld physics_;
  CostFields costs_;
  std::vector<GridMap> robot_maps_;
  std::vector<GridMap> block_maps_;
  std::vector<Vec2> entry_axes_;  // per object, see BehaviourContext
  std::vector<CoalitionPlan> coalitions_;
  std::vector<RobotRuntime> robots_;
  std::vector<CameraTarget> camera_targets_;
  std::vector<bool> found_;        // per object: some robot's find located it
  std::vector<int> placed_slot_;   // per block: the object whose slot it rests in, -1 none
  std::vector<bool> found_block_;  // per block, for the renderer
  std::vector<bool> done_;
  std::vector<PushProgress> push_progress_;
  std::vector<int> believed_;  // per object, scratch of estimates(): its known sighting, -1 none
  std::vector<double> sweep_lengths_;  // m, per robot kind, find task and corner (NaN: not yet)
  double dt_ = 1.0 / 60.0;
  int substeps_ = 60;
  long substep_count_ = 0;
  double time_ = 0.0;
  double next_sample_ = 0.0;
};

}  // namespace

std::unique_ptr<WorldBackend> make_box2d_backend(const WorldModel& world,
                                                 const coord::Mission& mission,
                                                 std::uint64_t seed) {
  return std::make_unique<Box2dBackend>(world, mission, seed);
}

}  // namespace cobuild::physics
