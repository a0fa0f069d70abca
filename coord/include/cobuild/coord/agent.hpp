#pragma once
// One robot's coordination agent: world knowledge, roles, auctions, coalitions, precautions.
// Immutable model (AgentModel) apart from mutable state (AgentState); agent_step takes both and
// maps (inbox, body report) to (outbox, command), once per step. No clocks, files or threads.
#include <span>
#include <vector>

#include "cobuild/coord/body.hpp"
#include "cobuild/coord/message.hpp"
#include "cobuild/coord/mission.hpp"

namespace cobuild::coord {

// `paper`: the protocol as the paper writes it. `robust`: cobuild's improvements, measured side by
// side with the paper's in bench/results (see docs in agent_params.hpp for what each changes).
enum class ProtocolVariant : std::uint8_t { paper, robust };
std::string_view protocol_variant_name(ProtocolVariant variant);

// Timeouts are in steps (one step = one coordination period). The paper leaves their values open;
// these are cobuild's choices, each a scene parameter.
struct AgentParams {
  ProtocolVariant variant = ProtocolVariant::robust;
  int auction_duration = 2;          // steps from announce to deadline
  int execution_timeout = 10;        // no execution message this long: under_execution -> free
  int auction_timeout = 6;           // no auction news this long: under_auction -> free
  int coalition_countdown = 6;       // member: steps without sync before leaving
  int leader_countdown = 6;          // leader: steps without every member's update before cancel
  int leader_query_after = 2;        // member: steps of silence before a leader query
  int understaffed_timeout = 8;      // leader: steps with too few members before cancelling
  int recently_executing = 3;        // auctioneer skips bidders seen executing within this many steps
  double exchange_cost = 5.0;        // cost units added to a task other than the current one
};

enum class Role : std::uint8_t { idle, auctioneer, leader, member };
std::string_view role_name(Role role);

// One robot's model of one task (FSM of Fig. 2).
struct TaskBelief {
  TaskStatus status = TaskStatus::free;
  int since_step = 0;         // step of the last message or event supporting `status`
  RobotId holder = kNone;     // auctioneer or leader the belief is about
  double max_cost = 0.0;      // coalition max cost last broadcast by its leader
  bool has_object = false;    // estimate of the task's object position
  Vec2 object;                // m
};

// One robot's model of another robot.
struct RobotBelief {
  bool known = false;          // ever heard of (counts towards the robot-model number)
  int last_heard_step = -1;
  TaskId executing = kNone;    // task it was last seen executing
  int executing_step = -1;
};

struct AgentModel {
  RobotSpec self;
  Mission mission;
  std::vector<RobotSpec> team;
  AgentParams params;
};

// Internal negotiation and coalition bookkeeping lives in AgentState too; its first fields are
// the summary every other module reads (trace, metrics, render, invariants).
struct Bid {
  RobotId bidder = kNone;
  double cost = 0.0;
  int step = 0;
};

struct Auction {
  TaskId task = kNone;
  int auction_id = 0;
  int start_step = 0;
  int deadline_step = 0;
  std::vector<Bid> bids;
};

struct CoalitionMember {
  RobotId robot = kNone;
  double cost = 0.0;
  int last_update_step = 0;  // last execution/updated cost message from it
};

struct AgentState {
  // Summary.
  Role role = Role::idle;
  TaskId role_task = kNone;      // the task of the auctioneer / leader / member role
  TaskId executing = kNone;      // the task the body is told to execute (kNone: idle)
  RobotId leader = kNone;        // as member or leader: the coalition's leader
  std::vector<RobotId> coalition;  // as leader: members including itself, in id order
  bool synchronised = false;     // push_enabled of the last command
  std::vector<TaskBelief> tasks;   // indexed by task id
  std::vector<RobotBelief> robots; // indexed by robot id
  std::vector<TaskId> bidding;     // tasks it has an open bid for, ascending

  // Negotiation and coalition bookkeeping.
  int auction_counter = 0;
  Auction auction;                          // valid while role == auctioneer
  std::vector<CoalitionMember> members;     // as leader, id order
  int countdown = 0;                        // coalition countdown (member or leader)
  int last_leader_contact_step = 0;         // member: last message from the leader
  int understaffed_steps = 0;               // leader: consecutive steps below required count
  std::vector<Message> pending_offers;      // offers received and not yet decided
  double current_cost = 0.0;                // its cost for the executing task
  bool released = true;                     // free to leave its task for a better one
};

AgentState make_agent_state(const AgentModel& model);

struct StepInput {
  int step = 0;
  std::span<const Message> inbox;
  BodyReport body;
};

struct StepOutput {
  std::vector<Message> outbox;
  Command command;
};

StepOutput agent_step(const AgentModel& model, AgentState& state, const StepInput& input);

}  // namespace cobuild::coord
