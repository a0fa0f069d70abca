// Rules that hold under an impaired radio (bursty loss, delay, duplication, reordering: cobuild
// torture's radio models), each found by torture and driven here message by message.
#include <gtest/gtest.h>

#include "cobuild/coord/testing/harness.hpp"

namespace cobuild::coord {
namespace {

using testing::Driver;
using testing::fixed_robust;
using testing::make_task;
using testing::msg;
using testing::of_type;
using testing::uniform_team;

// Two pushes of two robots each; leader 0 leads push 0, leader 2 push 1, each short of a member.
Mission two_pushes() {
  Mission m;
  m.tasks.push_back(make_task(0, TaskKind::push, 2));
  m.tasks.push_back(make_task(1, TaskKind::push, 2));
  return m;
}

Message open_slot(RobotId leader, TaskId task) {
  Message m = msg(MessageType::max_cost, leader, task);
  m.leader = leader;
  m.members = {leader};
  m.cost = 1e9;  // open slots: any capable robot may join
  return m;
}

// Found by torture (seed 1, mission 20959 at 5e5b6d5: two_coalitions, robot 5 listed by leaders 0
// and 6 for 39 steps under bursty loss 0.65): an idle robot whose join accepts were all lost
// asked leader 6, then leader 0, then 6 again, by turns as the costs moved; each leader adds a
// joiner at once and counts it until its member timeout, so both counted it all along.
TEST(RejoinGuard, ARobotWhoseJoinRequestIsOutAsksNoOtherLeaderWhileThatOneMayCountIt) {
  Driver d(4, two_pushes(), uniform_team(5), fixed_robust());
  d.set_reach({1.0, 3.0});
  const auto first =
      of_type(d.step({open_slot(0, 0), open_slot(2, 1)}).outbox, MessageType::join_request);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].receiver, 0);
  // Leader 0's accepts are lost and it falls silent; push 1 has become the cheaper one and only
  // leader 2 is heard. The robot may ask leader 0 again, but leader 2 only once leader 0 no
  // longer counts it: a member timeout after its last request to leader 0.
  d.set_reach({3.0, 1.0});
  const int member_timeout = d.model().params.member_timeout;
  int last_to_0 = d.now() - 1;
  int first_to_2 = -1;
  for (int i = 0; i < 40 && first_to_2 < 0; ++i) {
    const int now = d.now();
    for (const Message& join :
         of_type(d.step({open_slot(2, 1)}).outbox, MessageType::join_request)) {
      if (join.receiver == 0) last_to_0 = now;
      if (join.receiver == 2) first_to_2 = now;
    }
  }
  ASSERT_GE(first_to_2, 0) << "never asked leader 2";
  EXPECT_GT(first_to_2 - last_to_0, member_timeout);
}

}  // namespace
}  // namespace cobuild::coord
