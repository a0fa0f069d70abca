// A program outside cobuild, built against an installed cobuild (find_package(cobuild
// COMPONENTS coord) or add_subdirectory(coord)): two agents on the test harness's in-memory
// radio run one auction for one find task. The nearer robot must win it and do the task, the
// other must bid and learn it is completed; exit 0 when all of that holds.
#include <cstdio>
#include <vector>

#include "cobuild/coord/agent.hpp"
#include "cobuild/coord/message.hpp"
#include "cobuild/coord/testing/harness.hpp"

namespace {

namespace coord = cobuild::coord;

int failures = 0;

void expect(bool holds, const char* what) {
  if (!holds) {
    std::fprintf(stderr, "two_agent_auction: FAILED: %s\n", what);
    ++failures;
  }
}

int count(const std::vector<coord::Message>& messages, coord::MessageType type,
          coord::RobotId sender = coord::kNone) {
  int n = 0;
  for (const coord::Message& m : messages) {
    if (m.type == type && (sender == coord::kNone || m.sender == sender)) ++n;
  }
  return n;
}

}  // namespace

int main() {
  using coord::testing::Team;
  constexpr int kMaxSteps = 60;
  // Robot 0 stands 1 m from the task, robot 1 is 6 m away: 0 is the cheaper bidder.
  Team team(coord::testing::single_task(coord::TaskKind::find, 1), coord::testing::uniform_team(2),
            {0.0, 7.0}, {1.0}, coord::testing::paper_params());

  std::vector<coord::Message> sent;
  const int steps = team.run_until_done(kMaxSteps, [&](const Team& t) {
    sent.insert(sent.end(), t.last_sent.begin(), t.last_sent.end());
  });
  // A few more steps so the completion reaches the other robot over the radio.
  for (int i = 0; i < 3; ++i) {
    team.run_step();
    sent.insert(sent.end(), team.last_sent.begin(), team.last_sent.end());
  }

  expect(steps > 0, "the task is done within the step limit");
  expect(count(sent, coord::MessageType::auction) >= 1, "an auction is announced");
  expect(count(sent, coord::MessageType::bid) >= 1, "a bid is sent");
  expect(count(sent, coord::MessageType::offer) >= 1, "the auctioneer offers the task");
  bool robot0_executed = false;
  for (const coord::Message& m : sent) {
    robot0_executed = robot0_executed || (m.type == coord::MessageType::execution && m.sender == 0);
  }
  expect(robot0_executed, "robot 0, the nearer one, executes the task");
  expect(count(sent, coord::MessageType::execution, 1) == 0, "robot 1 never executes it");
  for (const coord::AgentState& state : team.states) {
    expect(state.tasks.at(0).status == coord::TaskStatus::completed,
           "both robots believe the task completed");
    expect(state.role == coord::Role::idle, "both robots are idle again");
  }
  if (failures == 0) {
    std::printf("two_agent_auction: task done in step %d, %zu messages, robot 0 won\n", steps,
                sent.size());
  }
  return failures == 0 ? 0 : 1;
}
