#pragma once
// Messages of the framework. Every message is broadcast on the radio; `receiver` names the
// addressee of a unicast one (the medium delivers it to that robot only).
#include <cstdint>
#include <string_view>
#include <vector>

#include "cobuild/coord/body.hpp"
#include "cobuild/coord/types.hpp"

namespace cobuild::coord {

enum class MessageType : std::uint8_t {
  auction,           // auctioneer announces an auction for `task` (deadline_step, robot_models)
  bid,               // bidder -> auctioneer: `cost` for `task`
  auction_cancel,    // auctioneer cancels its auction for `task`
  offer,             // auctioneer -> selected robot: become `leader` or a member of `members`
  accept,            // selected robot -> auctioneer/leader: accepts to become a member
  warning,           // to a misinformed auctioneer: `task` is in `status` already
  execution,         // heartbeat of an executor of `task`: alive, its `cost`, its `leader`
  sync,              // leader -> members: synchronisation for `task`
  leave,             // member -> leader: leaves the coalition of `task`
  leader_query,      // member -> leader: are you still leading `task`?
  leader_reply,      // leader -> member: yes (a sync also answers)
  max_cost,          // leader broadcast: max cost among the members of `task`
  join_request,      // released cheaper robot -> leader: `cost` for `task`
  join_accept,       // leader -> robot: added to the coalition of `task`
  release,           // leader -> member: released from the coalition of `task`
  coalition_cancel,  // leader terminates the coalition of `task`
  completed,         // `task` is completed (a find carries the object estimate)
  query,             // asks the team about the state of a free `task`
  status_reply,      // answer to a query: `task` is in `status`
};
inline constexpr int kMessageTypeCount = 19;

std::string_view message_type_name(MessageType type);

// Task states of the world knowledge FSM (Fig. 2).
enum class TaskStatus : std::uint8_t { free, under_auction, under_execution, completed };
inline constexpr int kTaskStatusCount = 4;
std::string_view task_status_name(TaskStatus status);

// One task's answer in a batched status reply (robust batch_queries): what a single status reply
// about `task` would carry.
struct StatusAnswer {
  TaskId task = kNone;
  TaskStatus status = TaskStatus::free;
  RobotId leader = kNone;
  int evidence_step = 0;    // under_execution: the step of the evidence
  bool has_object = false;  // the task's object estimate, as attached to a single reply
  Vec2 object;              // m
  int object_step = 0;
  friend bool operator==(const StatusAnswer&, const StatusAnswer&) = default;
};

struct Message {
  MessageType type = MessageType::query;
  RobotId sender = kNone;
  RobotId receiver = kBroadcast;
  TaskId task = kNone;
  int step = 0;            // step the message was sent in
  int auction_id = 0;      // auctioneer's own counter, tells auctions of one task apart
  int deadline_step = 0;   // auction: last step bids are accepted
  int robot_models = 0;    // auction: how many robot models the auctioneer knows
  double cost = 0.0;       // bid, execution, max_cost, join_request (cost units, see cost.hpp)
  RobotId leader = kNone;  // offer, execution, sync: the coalition's leader
  std::vector<RobotId> members;          // offer, sync: the coalition (leader first)
  TaskStatus status = TaskStatus::free;  // warning, status_reply
  bool has_object = false;  // completed (find) and push messages: the object's estimate
  Vec2 object;              // m
  // Added by coord: the sender's running count of its broadcasts (-1 on unicast messages), so
  // receivers can estimate the loss rate from the gaps (robust variant's adaptive timeouts).
  int seq = -1;
  // Added by coord: warning / status_reply: the step of the evidence behind `status`, so a
  // second-hand belief ages from when it was first-hand instead of being refreshed by gossip.
  int evidence_step = 0;
  int object_step = 0;  // added by coord: step the object estimate was sensed (newest wins)
  // Added by coord: execution, sync, max_cost: the soft dependencies of `task` its sender knows
  // completed (robust relay_dependency_completions), in id order.
  std::vector<TaskId> completed_deps;
  // Added by coord: sync, max_cost: the leader body's formation (see body.hpp); execution: the
  // member's body asks its leader for a re-grip.
  Formation formation;
  bool regrip = false;
  // Added by coord: execution, sync, max_cost: the sender's body's pose and status on the task
  // (see BodyStatus).
  Pose2 pose;
  BodyStatus body;
  // Added by coord, robust batch_queries: a query about several tasks (`task` is kNone) lists
  // them here, in id order; a status reply to it lists its answers here, in id order.
  std::vector<TaskId> queried;
  // The same tasks as a bit set (task t is bit t % 64 of word t / 64), made once by the sender so
  // that each receiver intersects it with what it knows a word at a time; empty: only the list.
  std::vector<std::uint64_t> queried_words;
  std::vector<StatusAnswer> answers;
};

}  // namespace cobuild::coord
