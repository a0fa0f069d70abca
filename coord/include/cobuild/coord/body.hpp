#pragma once
// The boundary between a coordination agent and its robot's body (any world backend).
// Each step the body reports (sense) and the agent commands (decide); the agent sees nothing else.
#include <cstdint>
#include <vector>

#include "cobuild/coord/types.hpp"

namespace cobuild::coord {

// What the body is doing for its current task.
enum class BodyTaskState : std::uint8_t {
  idle,        // no task
  travelling,  // going to the task's place (search area, push pose)
  searching,   // find: covering the search area
  ready,       // push: at the push pose, waiting for the coalition to be synchronised
  pushing,     // push: pushing with the coalition
  done,        // the task's goal holds (object found, block in its slot)
  stuck,       // cannot make progress (blocked, lost the object)
};
std::string_view body_task_state_name(BodyTaskState state);

// The body's estimate of what a task would take it: energy to reach the task and do its share.
struct TaskEstimate {
  bool feasible = false;  // the body can reach and do the task at all
  double reach = 0.0;     // m, path length to where the task starts
  double work = 0.0;      // m-equivalent, effort of doing the robot's share of the task
};

struct ObjectSighting {
  ObjectId object = kNone;
  Vec2 position;  // m, estimated
  friend bool operator==(const ObjectSighting&, const ObjectSighting&) = default;
};

// What a coalition's bodies must agree on to push together (which block, along which route,
// which face, which lane each rank takes, when everyone re-grips). Coordination does not read it:
// the leader's body sets it, the leader's synchronisation carries it, and a member's body gets the
// last one its agent heard, so it is lost and late with the radio like any message.
struct Formation {
  std::uint32_t revision = 0;  // 0: none; the leader's body raises it with every change
  int face = -1;               // the body's face index, -1 none yet
  std::vector<int> lanes;      // lane of each coalition rank (empty: rank order)
  std::uint32_t regrip = 0;    // raised each time the whole coalition is to re-grip
  int block = -1;              // the body's block (backend-defined index), -1 none yet
  std::vector<Vec2> route;     // m, the block's route to its slot (empty: none yet)
  friend bool operator==(const Formation&, const Formation&) = default;
};

// What a pusher's partners need to know of its body, carried by its execution, sync and max-cost
// messages. Coordination counts `in_place` and `pressing`; the rest it carries unread.
struct BodyStatus {
  std::uint8_t phase = 0;  // the body's own phase code (backend-defined)
  bool in_place = false;   // stands at its push pose or pushes (counts as in place for partners)
  bool pressing = false;   // presses on its block (for its partners' stall clocks)
  bool shoving = false;    // drives, in its coalition's column, into a crashed robot
  bool jammed = false;     // on its way to its push pose, it got stuck (its leader may trade lanes)
  friend bool operator==(const BodyStatus&, const BodyStatus&) = default;
};

// The latest a robot heard of one partner's body (its coalition's execution / sync messages).
struct PartnerNews {
  RobotId robot = kNone;
  int rank = 0;  // the partner's coalition rank (0 leader, 1.. members in id order)
  Pose2 pose;    // m, rad: where the partner's body believed it was when it sent the news
  BodyStatus status;
  int age = 0;  // steps since the news arrived
  friend bool operator==(const PartnerNews&, const PartnerNews&) = default;
};

struct BodyReport {
  int step = 0;
  Pose2 pose;
  TaskId task = kNone;  // the task the body worked on in the last act
  BodyTaskState task_state = BodyTaskState::idle;
  bool has_object_estimate = false;       // find done: where the object is
  Vec2 object_estimate;                   // m
  std::vector<TaskEstimate> estimates;    // indexed by task id, one per mission task
  std::vector<ObjectSighting> sightings;  // objects the sensors recognised this step
  // Push tasks whose goal the sensors see holding this step (their block resting in its slot),
  // in task id order: evidence of completion by the robot's own eyes.
  std::vector<TaskId> observed_done;
  // Push: the formation the body wants for its task (read when its agent leads the coalition),
  // and whether it wants the coalition to re-grip (a pusher left its lane).
  Formation formation;
  bool regrip_wanted = false;
  // Push: the body's status, which its agent tells the coalition (with the pose above).
  BodyStatus status;
};

// A robot that fell silent while it executed a task: its last message was a heartbeat (execution,
// sync or max cost, sent every step while it executes), none came for `steps` (at least the
// silence after which a leader gives a member up), and its task is not known completed. It may
// well have crashed, where its body last said it was.
struct SilentRobot {
  RobotId robot = kNone;
  int steps = 0;
  Pose2 pose;  // m, rad, from its last heartbeat
  friend bool operator==(const SilentRobot&, const SilentRobot&) = default;
};

// A push task's block as the latest formation heard for it named it: the radio carries every
// coalition's syncs and heartbeats to whoever is in range, so a body knows which blocks other
// coalitions move.
struct BlockClaim {
  TaskId task = kNone;
  int block = -1;  // the body's block index (backend-defined)
  int age = 0;     // steps since the message that named it was sent
  friend bool operator==(const BlockClaim&, const BlockClaim&) = default;
};

enum class ExecutionRole : std::uint8_t { none, leader, member };

struct Command {
  TaskId task = kNone;  // kNone: stop and stay idle
  ExecutionRole role = ExecutionRole::none;
  // Push: the coalition is synchronised this step (leader sent / member received a sync),
  // so the body may push; otherwise it goes to its push pose and waits.
  bool push_enabled = false;
  int coalition_size = 0;  // robots the task requires
  int coalition_rank = 0;  // 0 leader, 1.. members in id order: where to stand at the block
  // Every soft dependency of `task` is completed in the agent's model: the body may complete the
  // task (a push places its block, a find reports its object); otherwise it holds short and waits.
  bool soft_deps_completed = true;
  // Objects the agent knows of (from its finds and from messages), for navigation and estimates.
  std::vector<ObjectSighting> known_objects;
  // Tasks completed in the agent's model, id order: a push completed has its block in its slot,
  // which the body may take for built (a find completed reported its object).
  std::vector<TaskId> completed;
  // Push: the coalition's formation as the agent knows it (leader: its own body's; member: the
  // last its leader's synchronisation brought), and, for a leader, whether a member (or its own
  // body) asked for a re-grip since the last command.
  Formation formation;
  bool regrip_requested = false;
  // Push: the other robots of the coalition as their latest execution or sync messages told
  // (none older than the sync hold: a partner that fell silent is not among them), in id order,
  // and how many of them stand in place / press on the block.
  std::vector<PartnerNews> partners;
  int partners_in_place = 0;
  int partners_pressing = 0;
  // How many steps ago the agent last heard each robot, by id (-1 never, or itself): a robot
  // that fell silent may have crashed, one heard lately has not.
  std::vector<int> heard_ago;
  std::vector<SilentRobot> silent;  // id order
  // Blocks that coalitions of tasks not known completed move, heard within the sync hold, in task
  // id order (the robot's own task's among them).
  std::vector<BlockClaim> claims;
  friend bool operator==(const Command&, const Command&) = default;
};

// Every field of `command` back to Command{}'s, whatever fields Command has, its lists emptied
// but keeping their storage (the run loop reuses one command per robot step after step).
void reset_keeping_storage(Command& command);

}  // namespace cobuild::coord
