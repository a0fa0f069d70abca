// Fuzz target: arbitrary bytes decoded into steps of inbox messages and body reports for one robot
// of a four-robot team on a four-task mission (finds, pushes, hard and soft dependencies), fed to
// coord::agent_step. Every message is one the radio could deliver (a peer's id as sender, this
// robot or everyone as receiver), with any field values; the agent must never crash, hang or
// leave its ids out of range. The decoder is the fuzz target's own: coord does no I/O.
#include <cmath>
#include <cstdint>

#include "cobuild/coord/agent.hpp"
#include "cobuild/coord/testing/harness.hpp"
#include "fuzz/fuzz_input.hpp"

namespace {

using namespace cobuild::coord;
using cobuild::fuzz::FuzzInput;

constexpr int kRobots = 4;
constexpr int kTasks = 4;
constexpr int kMaxSteps = 64;
constexpr int kMaxInbox = 6;

Mission fuzz_mission() {
  Mission mission;
  mission.tasks.push_back(testing::make_task(0, TaskKind::find, 1));
  mission.tasks.push_back(testing::make_task(1, TaskKind::find, 1));
  mission.tasks.push_back(testing::make_task(2, TaskKind::push, 2, {0}));
  mission.tasks.push_back(testing::make_task(3, TaskKind::push, 3, {1}, {2}));
  return mission;
}

std::vector<int> ids(FuzzInput& in, int most, int lo, int hi) {
  std::vector<int> out(static_cast<std::size_t>(in.below(most + 1)));
  for (int& id : out)
    id = in.in(lo, hi);
  return out;
}

Message decode_message(FuzzInput& in, RobotId self, int step) {
  Message m;
  m.type = static_cast<MessageType>(in.below(kMessageTypeCount));
  m.sender = (self + 1 + in.below(kRobots - 1)) % kRobots;
  m.receiver = in.flag() ? kBroadcast : self;
  m.task = in.in(kNone, kTasks - 1);
  m.step = step - in.in(1, 3);
  m.auction_id = in.in(0, 8);
  m.deadline_step = step + in.in(-3, 10);
  m.robot_models = in.in(0, 5);
  m.cost = in.fraction(1e4);
  m.leader = in.in(kNone, kRobots - 1);
  m.members = ids(in, kRobots, 0, kRobots - 1);
  m.status = static_cast<TaskStatus>(in.below(kTaskStatusCount));
  m.has_object = in.flag();
  m.object = {in.fraction(20.0), in.fraction(20.0)};
  m.seq = in.in(-1, 100);
  m.evidence_step = in.in(0, step);
  m.object_step = in.in(0, step);
  m.completed_deps = ids(in, 2, 0, kTasks - 1);
  m.formation.revision = static_cast<std::uint32_t>(in.below(4));
  m.formation.face = in.in(-1, 3);
  m.formation.lanes = ids(in, 3, 0, 3);
  m.formation.regrip = static_cast<std::uint32_t>(in.below(3));
  m.regrip = in.flag();
  m.pose = Pose2{in.fraction(20.0), in.fraction(20.0), in.fraction(6.0)};
  m.body.phase = static_cast<std::uint8_t>(in.below(9));
  m.body.in_place = in.flag();
  m.body.pressing = in.flag();
  m.body.shoving = in.flag();
  return m;
}

BodyReport decode_body(FuzzInput& in, const AgentState& state, int step) {
  std::vector<double> reach(kTasks);
  for (double& r : reach)
    r = in.flag() ? -1.0 : in.fraction(30.0);  // negative: infeasible
  BodyReport body = testing::idle_body(reach, step);
  body.task = state.executing;
  body.task_state = static_cast<BodyTaskState>(in.below(7));
  body.has_object_estimate = in.flag();
  body.object_estimate = {in.fraction(20.0), in.fraction(20.0)};
  if (in.flag()) body.observed_done.push_back(in.in(2, 3));
  body.status.phase = static_cast<std::uint8_t>(in.below(9));
  body.status.in_place = in.flag();
  body.status.pressing = in.flag();
  body.status.shoving = in.flag();
  return body;
}

bool valid_task(TaskId task) {
  return task >= kNone && task < kTasks;
}

// What any agent state and output must keep, whatever it heard.
void check(const AgentState& state, const StepOutput& output) {
  bool ok = state.tasks.size() == kTasks && valid_task(state.role_task) &&
            valid_task(state.executing) && valid_task(output.command.task);
  for (const Message& m : output.outbox)
    ok = ok && valid_task(m.task) && std::isfinite(m.cost);
  if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  AgentModel model;
  model.self = {in.below(kRobots), testing::caps({Capability::blob_finder})};
  model.mission = fuzz_mission();
  model.team = testing::uniform_team(kRobots);
  model.params = in.flag() ? testing::paper_params() : AgentParams{};
  model.seed = in.byte();
  AgentState state = make_agent_state(model);
  for (int step = 1; step <= kMaxSteps && !in.empty(); ++step) {
    std::vector<Message> inbox(static_cast<std::size_t>(in.below(kMaxInbox + 1)));
    for (Message& m : inbox)
      m = decode_message(in, model.self.id, step);
    StepInput input;
    input.step = step;
    input.inbox = inbox;
    input.body = decode_body(in, state, step);
    check(state, agent_step(model, state, input));
  }
  return 0;
}
