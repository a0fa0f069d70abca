#pragma once
// Task behaviours run at the physics rate: explore (find), navigate (grid path + sonar
// avoidance + stuck recovery), cooperative push (push poses by coalition rank, wait for the
// coalition's synchronisation, push along the block's route, hold at the site's mouth until the
// slots of the task's soft dependencies are filled, re-approach when stalled).
#include <functional>
#include <vector>

#include "box2d/box2d_world.hpp"
#include "box2d/control/crash_belief.hpp"
#include "box2d/control/grid_planner.hpp"
#include "box2d/control/keep_clear.hpp"
#include "box2d/control/navigator.hpp"
#include "box2d/control/push_pace.hpp"
#include "box2d/control/robot_set.hpp"
#include "box2d/control/shove_clock.hpp"
#include "box2d/drive.hpp"
#include "box2d/sensors.hpp"
#include "box2d/site.hpp"
#include "cobuild/coord/body.hpp"
#include "cobuild/coord/mission.hpp"
#include "cobuild/coord/random.hpp"

namespace cobuild::physics::box2d {

using control::Navigation;

// paused: pressing on the block, the coalition's synchronisation lost for now; stopped at the
// block (its push pose) until it comes back.
enum class PushPhase : std::uint8_t {
  approach,
  align,
  ready,
  push,
  paused,
  hold,
  settle,
  back_off,
  done
};

// Whether a (crashed robot's) body is pressed against a block along the unit vector `s`: it
// touches the block, the contact's normal (from the body to the block) within 60 degrees of `s`.
bool pinned_against_block(const b2Body& body, Vec2 s);

// Whether a pusher at the block (`at_block`: its bumper has met it since the push began),
// `along` m from the middle of the pushed face along it, its lane at `lane_along`, has slid past
// the face's edge (`half_width` m from the middle) onto the block's corner. Pushing there shoves
// the block sideways, off its lane: the coalition re-grips. A lane off the face (a formation
// wider than it) does not count, nor a push through a crashed robot (the lanes are where the body
// is then).
constexpr double kCornerSlip = 0.05;  // m past the face's edge
bool rides_the_corner(double along, double lane_along, double half_width, bool at_block,
                      bool pushing_through);

// How fast a pusher drives at its block, `gap` m ahead of its bumper (0 touching), at most
// `full` m/s: it closes a gap gently, since ramming a block nudges it even when it is too heavy
// for the pusher alone, unless it has met the block in this push (`in_contact`) and trails it by
// no more than the rejoin gap (a pusher that drops that little behind a block on the move
// keeps up with it; one farther back closes in gently again: the block has stopped or will).
inline constexpr double kRejoinGap = 0.15;                       // m
double closing_speed(bool in_contact, double gap, double full);  // m/s

// N s: the part of a robot's wheel `impulse` (world frame) at `from` that drives it towards `to`.
double impulse_towards(Vec2 impulse, Vec2 from, Vec2 to);

// Whether a pusher in `phase` counts as pressing on its block for the stall clock at `time`: it
// is pushing and has met the block since this push began (at `pushing_since`), or has pushed for
// the stall time without meeting it (pressing on a crashed robot between them, say). That one
// gets no nearer, and waiting for it would hold the clock still for good.
bool presses_for_stall_clock(PushPhase phase, bool in_contact, double pushing_since, double time);

// Whether a member in `phase` comes to a shove its partners begin, and so counts for the column:
// one on its way to the block, at it or pushing it does; one holding the block until its partners
// are back (it does not push alone then), settling it in its slot or backing off does not.
bool may_join_shove(PushPhase phase);

// What one robot plans for its push: which physical block the task moves and the block's route.
// A leader plans it and puts the block and route into its formation; a member pushes along its
// leader's, once heard, and plans its own only until then.
struct PushPlan {
  int block = -1;  // physical block (object index) the task moves
  BlockRoute route;
  int segment = 0;  // leg of the route the block is on
  // The robots believed crashed when the route was planned, and where they lay: it keeps clear
  // of them.
  struct CrashedBody {
    RobotId robot = coord::kNone;
    Vec2 at;  // m
  };
  std::vector<CrashedBody> crashed_at;
  bool planned_with_deps = false;  // the route was planned once the earlier slots were built
  std::size_t planned_around = 0;  // bodies the coalition routes around when it was planned
  bool nudging = false;  // the block is placed, but near the tolerance's edge: pushed on gently
  bool around_bodies = true;    // the route keeps clear of the bodies asked (false: none was found)
  double route_retry_at = 0.0;  // s, when a route is tried again after none was found
  bool follows_leader = false;  // the block and route are the leader's formation's
};

// What a coalition still shares outside the radio (issue 18 moves it into messages): the shove
// of a crashed robot off its lanes.
struct CoalitionPlan {
  int shove_robot = -1;              // crashed robot the coalition shoves off its lanes, -1 none
  std::vector<RobotId> shove_order;  // the shoving column, head first
  std::size_t shove_column = 0;      // how many of them it takes: the others go on at the block
  std::size_t shove_needed = 0;      // how many it takes at the least, to be strong enough
  Vec2 shove_direction;              // unit, where it is shoved
  ShoveClock shove_clock;
  int shove_given_up = -1;      // crashed robot the coalition could not shove off, -1 none
  double shove_retry_at = 0.0;  // s, when it tries that one again
  // Crashed robot between a lone pusher and the block that the pusher is too weak to shove
  // aside but strong enough to push the block through: it pushes the block by pushing the body.
  int spacer = -1;
  // Crashed robots the coalition can neither shove nor push through: the route goes around them,
  // even near the site.
  control::RobotSet route_around;
};

struct RobotRuntime {
  RobotId id = coord::kNone;
  int kind_index = 0;
  const RobotKind* kind = nullptr;
  const BehaviourParams* behaviour = nullptr;  // the scene's controller tuning
  b2Body* body = nullptr;
  bool alive = true;
  coord::Rng rng;  // sensor noise and jam recovery: derive_seed(seed, robot_sensors, id)
  coord::Command command;
  std::vector<bool> known_built;  // per object: its agent knows the push that builds it completed
  coord::TaskId task = coord::kNone;
  PushPlan plan;  // push: its own plan for the task
  coord::BodyTaskState state = coord::BodyTaskState::idle;
  double task_start = 0.0;  // s

  // find
  bool has_estimate = false;
  Vec2 estimate;
  std::vector<Vec2> explore;
  std::size_t explore_next = 0;
  double spin_left = 0.0;  // rad still to turn on the spot to look around
  bool spun = false;

  // push
  PushPhase phase = PushPhase::approach;
  double phase_until = 0.0;    // s, end of a timed phase (back-off)
  double progress_time = 0.0;  // s, last progress check
  Vec2 progress_block;         // block position at that check
  int stalls = 0;
  bool in_contact = false;     // touched the block since the push phase began
  double push_started = 0.0;   // s
  double facing_at = 0.0;      // s, since then pushing without pressing on the block askew
  double pushing_since = 0.0;  // s, this push phase began (from the waiting pose or paused)
  double ready_since = 0.0;    // s, synchronised at the push pose since
  bool shoving = false;        // in the column shoving a crashed robot off the lanes
  // The coalition's formation as this robot acts on it: as leader its own decision (reported to
  // its agent, which carries it in its syncs), as member the last one its agent heard.
  coord::Formation formation;
  int face = -1;            // face it last pushed on (body frame: +x, -x, +y, -y), -1 none yet
  double regrip_at = -1.0;  // s, when it last decided or was told to re-grip
  std::uint32_t regrip_seen = 0;  // member: the formation's re-grip count it has acted on
  bool regrip_wanted = false;     // member: left its lane since its last report

  Navigation nav;
  DriveState drive;
  double drive_impulse = 0.0;  // N s, wheel force towards its task's block in this act
  Vec2 wheel_impulse;          // N s, its wheels' force along its heading in this act (world frame)

  // sensors (sonar ring and camera at their own rates; last readings kept for sense/snapshot)
  std::vector<SonarReading> sonar;
  std::vector<Sighting> sightings;
  // Where the camera last saw each block (object index), and when: a block out of view now (the
  // robot turned away, or stands against it) is still an obstacle for a while.
  struct SeenBlock {
    int index = -1;
    Vec2 at;            // m, estimated centre
    double seen = 0.0;  // s
  };
  std::vector<SeenBlock> seen_blocks;
  std::vector<Vec2> robots_seen;   // m, where the camera's last look saw robots (by their blobs)
  std::vector<Vec2> at_the_block;  // m, robots standing at its block (approach's storage)
  double next_front_sonar = 0.0;   // s
  double next_camera = 0.0;        // s
  // Which robots it believes crashed, and where they lie (from its agent's news and its camera).
  control::CrashBelief crashes;
  Vec2 last_position;
  double distance = 0.0;  // m travelled
};

// Everything a behaviour may read or share.
struct BehaviourContext {
  const WorldModel& model;
  const coord::Mission& mission;
  PhysicsWorld& physics;
  const std::vector<GridMap>& robot_maps;  // per robot kind
  const std::vector<GridMap>& block_maps;  // per block kind
  const std::vector<Vec2>& entry_axes;     // per object: its slot's entry direction (unit)
  std::vector<CoalitionPlan>& coalitions;  // per task
  std::vector<RobotRuntime>& robots;
  std::vector<CameraTarget>& camera_targets;
  double time = 0.0;  // s
  double dt = 0.0;    // s
  // The block rests in the slot of the task's object.
  std::function<bool(coord::TaskId, int block)> block_placed_for;
  // A block rests in a slot (of any site) meant for its kind.
  std::function<bool(int block)> block_in_site;
};

// What the robot's agent tells its coalition of its body (with its pose): its push phase, in
// place, pressing, shoving.
coord::BodyStatus body_status(const RobotRuntime& robot, bool pushes, double time);

// A pusher in `phase` stands in place at its block: at its waiting pose, pushing, paused against
// the block or holding it (what its partners wait for before they push).
bool in_place(PushPhase phase);

// Takes in what the robot's new command says is built: the objects whose push its agent knows
// completed (once per command, not per query).
void note_known_built(const BehaviourContext& ctx, RobotRuntime& robot);

// Sets up a robot for a newly commanded task (or none).
void start_task(BehaviourContext& ctx, RobotRuntime& robot);

// Takes in the formation of the robot's new command: a member follows its leader's, re-gripping
// when the leader's re-grip count rises; a leader re-grips when a member asked, and raises the
// count so the others do too.
void absorb_formation(RobotRuntime& robot, double time);

// Takes in who the robot's agent heard and who fell silent (control/crash_belief.hpp).
void hear_crashes(RobotRuntime& robot, double time);

// One physics step of the robot's current task: the drive command to apply.
DriveCommand step_behaviour(BehaviourContext& ctx, RobotRuntime& robot);

// Full-rate sensing: the sonar ring and the camera (for sense and the renderer).
void sense_all(BehaviourContext& ctx, RobotRuntime& robot);

// Where a push task's object is believed to be: the command's known objects, the robot's own
// find result, else the object's declared region.
Vec2 believed_object_position(const BehaviourContext& ctx, const RobotRuntime& robot,
                              coord::ObjectId object);

}  // namespace cobuild::physics::box2d
