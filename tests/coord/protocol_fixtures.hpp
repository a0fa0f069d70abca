#pragma once
// Messages and starting states the protocol tests share (protocol_test.cpp, selection_test.cpp).
#include <gtest/gtest.h>

#include <vector>

#include "cobuild/coord/testing/harness.hpp"

namespace cobuild::coord::testing {

// A duty message of `type` from `sender` about `task` in `leader`'s coalition.
inline Message heartbeat(MessageType type, RobotId sender, TaskId task, RobotId leader,
                         double cost = 1.0) {
  Message m = msg(type, sender, task);
  m.leader = leader;
  m.cost = cost;
  if (type == MessageType::sync || type == MessageType::max_cost) m.members = {leader};
  return m;
}

// A robot that has become leader of task 0 (required robots `required`) with members `others`.
inline Driver leader_of(int required, std::vector<RobotId> others, AgentParams params,
                        int team = 5) {
  Driver d(0, single_task(TaskKind::push, required), uniform_team(team), params);
  std::vector<RobotId> coalition{0};
  coalition.insert(coalition.end(), others.begin(), others.end());
  d.step({offer(team - 1, 0, coalition)});
  EXPECT_EQ(d.state().role, Role::leader);
  return d;
}

// Find 0, then push 1 (one robot) and push 2 (two robots), each hard-depending on the one before.
inline Mission chain() {
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::find, 1));
  m.tasks.push_back(make_task(1, TaskKind::push, 1, {0}));
  m.tasks.push_back(make_task(2, TaskKind::push, 2, {1}));
  return m;
}

}  // namespace cobuild::coord::testing
