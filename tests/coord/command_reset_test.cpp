// The run loop hands agent_step the command of the step before: resetting it must leave no field
// of the old command behind, and the lists keep their storage.
#include <gtest/gtest.h>

#include "cobuild/coord/body.hpp"

namespace cobuild::coord {
namespace {

// A command with every field away from its default.
Command used_command() {
  Command c;
  c.task = 3;
  c.role = ExecutionRole::member;
  c.push_enabled = true;
  c.coalition_size = 2;
  c.coalition_rank = 1;
  c.soft_deps_completed = false;
  c.known_objects = {{1, {2.0, 3.0}}, {2, {4.0, 5.0}}};
  c.completed = {0, 1, 2};
  c.formation.revision = 4;
  c.formation.face = 1;
  c.formation.lanes = {0, 1};
  c.formation.regrip = 2;
  c.formation.block = 5;
  c.formation.route = {{1.0, 1.0}};
  c.regrip_requested = true;
  c.partners = {{1, 1, {1.0, 2.0, 0.5}, {1, true, true, false}, 3}};
  c.partners_in_place = 1;
  c.partners_pressing = 1;
  c.heard_ago = {-1, 0, 2};
  c.silent = {{4, 6, {3.0, 4.0, 1.0}}};
  c.claims = {{3, 5, 1}};
  return c;
}

TEST(CommandReset, LeavesEveryFieldAsAFreshCommands) {
  Command c = used_command();
  ASSERT_NE(c, Command{});
  reset_keeping_storage(c);
  EXPECT_EQ(c, Command{});
}

TEST(CommandReset, KeepsTheListsStorage) {
  Command c = used_command();
  const auto* known = c.known_objects.data();
  const auto* completed = c.completed.data();
  const auto* partners = c.partners.data();
  const auto* heard = c.heard_ago.data();
  const auto* silent = c.silent.data();
  const auto* claims = c.claims.data();
  reset_keeping_storage(c);
  EXPECT_EQ(c.known_objects.capacity(), 2u);
  EXPECT_EQ(c.known_objects.data(), known);
  EXPECT_EQ(c.completed.data(), completed);
  EXPECT_EQ(c.partners.data(), partners);
  EXPECT_EQ(c.heard_ago.data(), heard);
  EXPECT_EQ(c.silent.data(), silent);
  EXPECT_EQ(c.claims.data(), claims);
}

}  // namespace
}  // namespace cobuild::coord
