// Bad input in a scene file: one SceneError naming file, line, field and what was expected
// (DESIGN.md "Bad input"; the paper's III.A mission validation: ids, cycles, feasibility).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scene_test_util.hpp"

namespace cobuild::sim {
namespace {

using namespace scene_test;

TEST(SceneErrors, ValidBaseSceneLoads) {
  const Scene scene = parse_scene(kValidScene, "good.toml");
  EXPECT_EQ(scene.team.size(), 3u);
  EXPECT_EQ(scene.mission.tasks.size(), 2u);
  EXPECT_EQ(scene.radio.loss, 0.1);
}

TEST(SceneErrors, MalformedTomlNamesTheLine) {
  const std::string text = replaced(kValidScene, "height = 6.0", "height = = 6.0");
  expect_scene_error(text, line_containing(text, "height = = 6.0"), "toml", {"malformed TOML"});
}

TEST(SceneErrors, UnterminatedStringIsMalformed) {
  const std::string text = replaced(kValidScene, "name = \"find-B\"", "name = \"find-B");
  expect_scene_error(text, line_containing(text, "name = \"find-B"), "toml", {"malformed TOML"});
}

TEST(SceneErrors, UnknownKeyIsNotSilentlyIgnored) {
  const std::string text = replaced(kValidScene, "height = 6.0", "height = 6.0\nwidht = 8.0");
  expect_scene_error(text, line_containing(text, "widht"), "arena.widht",
                     {"unknown key 'widht'", "expected one of: width, height"});
}

TEST(SceneErrors, UnknownTopLevelSectionIsAnUnknownKey) {
  const std::string text = replaced(kValidScene, "[radio]", "[raido]");
  expect_scene_error(text, line_containing(text, "[raido]"), "raido",
                     {"unknown key 'raido' at the top level"});
}

TEST(SceneErrors, UnknownKeyInArrayOfTables) {
  const std::string text = replaced(kValidScene, "robots = 2", "robots = 2\nrobts = 2");
  expect_scene_error(text, line_containing(text, "robts"), "task[1].robts", {"unknown key"});
}

TEST(SceneErrors, WrongTypeSaysWhatWasExpected) {
  const std::string text = replaced(kValidScene, "width = 8.0", "width = \"eight\"");
  expect_scene_error(text, line_containing(text, "width = \"eight\""), "arena.width",
                     {"expected a number", "got a string"});
}

TEST(SceneErrors, FloatWhereAnIntegerIsExpected) {
  const std::string text = replaced(kValidScene, "robots = 2", "robots = 2.5");
  expect_scene_error(text, line_containing(text, "robots = 2.5"), "task[1].robots",
                     {"expected an integer", "got a floating-point number"});
}

TEST(SceneErrors, WrongTypeInsideAnArray) {
  const std::string text =
      replaced(kValidScene, "start = [3.0, 3.0, 0.0]", "start = [3.0, \"y\", 0.0]");
  expect_scene_error(text, line_containing(text, "\"y\""), "robot[1].start[1]",
                     {"expected a number", "got a string"});
}

TEST(SceneErrors, WrongArrayLength) {
  const std::string text = replaced(kValidScene, "start = [3.0, 3.0, 0.0]", "start = [3.0, 3.0]");
  expect_scene_error(text, line_containing(text, "start = [3.0, 3.0]"), "robot[1].start",
                     {"array of 3 numbers [x, y, theta]", "got 2 elements"});
}

TEST(SceneErrors, MissingRequiredFieldNamesTheTableLine) {
  // Task 0 without its kind: reported at the [[task]] header of task 0.
  const std::string text = replaced(kValidScene, "kind = \"find\"\n", "");
  expect_scene_error(text, line_containing(text, "[[task]]", 0), "task[0].kind",
                     {"missing required field 'kind'"});
}

TEST(SceneErrors, MissingRequiredSection) {
  const std::string text = replaced(kValidScene, "[arena]\nwidth = 8.0\nheight = 6.0\n", "");
  expect_scene_error(text, 1, "arena", {"missing required field 'arena'", "a table"});
}

TEST(SceneErrors, NegativeCountIsOutOfRange) {
  const std::string text = replaced(kValidScene, "failures = 1", "failures = -1");
  expect_scene_error(text, line_containing(text, "failures = -1"), "faults.failures",
                     {"expected an integer >= 0", "got -1"});
}

TEST(SceneErrors, NegativeRobotCountOfATask) {
  const std::string text = replaced(kValidScene, "robots = 2", "robots = -2");
  expect_scene_error(text, line_containing(text, "robots = -2"), "task[1].robots",
                     {"expected an integer in 1..1024", "got -2"});
}

TEST(SceneErrors, NegativeMassIsOutOfRange) {
  const std::string text = replaced(kValidScene, "mass = 15.0", "mass = -15.0");
  expect_scene_error(text, line_containing(text, "mass = -15.0"), "block_kind.B.mass",
                     {"expected a number in [0.001, 1000000]", "got -15"});
}

TEST(SceneErrors, NegativeBackdriveForceIsOutOfRange) {
  const std::string text = replaced(kValidScene, "max_wheel_force = 25.0",
                                    "max_wheel_force = 25.0\nbackdrive_force = -8.0");
  expect_scene_error(text, line_containing(text, "backdrive_force = -8.0"),
                     "robot_kind[0].backdrive_force",
                     {"expected a number in [0, 10000000]", "got -8"});
}

TEST(SceneErrors, LossAboveOne) {
  const std::string text = replaced(kValidScene, "loss = 0.1", "loss = 1.5");
  expect_scene_error(text, line_containing(text, "loss = 1.5"), "radio.loss",
                     {"expected a number in [0, 1]", "got 1.5"});
}

TEST(SceneErrors, NonFiniteNumber) {
  const std::string text =
      replaced(kValidScene, "start = [3.0, 3.0, 0.0]", "start = [3.0, 3.0, nan]");
  expect_scene_error(text, line_containing(text, "nan"), "robot[1].start[2]",
                     {"expected a finite number"});
}

TEST(SceneErrors, DuplicateIdNamesBothEntries) {
  const std::string text = replaced(kValidScene, "id = 2\n", "id = 1\n");
  expect_scene_error(text, line_containing(text, "id = 1", 1), "robot[2].id",
                     {"duplicate id 1", "robot[1] at line"});
}

TEST(SceneErrors, IdsMustBeDense) {
  const std::string text = replaced(kValidScene, "id = 2\n", "id = 5\n");
  expect_scene_error(text, line_containing(text, "id = 5"), "robot[2].id",
                     {"id 5 is out of range", "dense ids 0..2"});
}

TEST(SceneErrors, IdsInAnyOrderAreStoredSortedById) {
  std::string text =
      replaced(kValidScene, "id = 0\nkind = \"pioneer\"", "id = 2\nkind = \"pioneer\"");
  text = replaced(text, "id = 2\nkind = \"pioneer\"\ncapabilities = [\"blob_finder\", \"sonar\"]\n",
                  "id = 0\nkind = \"pioneer\"\ncapabilities = [\"blob_finder\", \"sonar\"]\n");
  const Scene scene = parse_scene(text, "order.toml");
  ASSERT_EQ(scene.world.robots.size(), 3u);
  EXPECT_EQ(scene.world.robots[0].start.y, 4.0);  // the last [[robot]] of the file has id 0
  EXPECT_EQ(scene.world.robots[2].start.y, 2.0);
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(scene.team[static_cast<std::size_t>(i)].id, i);
  EXPECT_FALSE(scene.team[0].caps.has(coord::Capability::prod_b));
  EXPECT_TRUE(scene.team[2].caps.has(coord::Capability::prod_b));
}

TEST(SceneErrors, UnknownCapabilityListsTheKnownOnes) {
  const std::string text =
      replaced(kValidScene, "capabilities = [\"blob_finder\", \"sonar\"]\nstart",
               "capabilities = [\"blob_finder\", \"sonr\"]\nstart");
  expect_scene_error(text, line_containing(text, "\"sonr\""), "robot[2].capabilities[1]",
                     {"unknown capability 'sonr'", "blob_finder, sonar, prod_ac, prod_b"});
}

TEST(SceneErrors, AnUndeclaredGripperIsUnknownAndTheMessageSaysWhereToDeclareIt) {
  const std::string text =
      replaced(kValidScene, "capabilities = [\"blob_finder\", \"sonar\"]\nstart",
               "capabilities = [\"blob_finder\", \"gripper\"]\nstart");
  expect_scene_error(text, line_containing(text, "\"gripper\""), "robot[2].capabilities[1]",
                     {"unknown capability 'gripper'", "blob_finder, sonar, prod_ac, prod_b",
                      "implied", "capabilities = [...]"});
}

// kValidScene declaring its capabilities and a gripper.
std::string declaring_gripper(std::string text = kValidScene) {
  return replaced(std::move(text), "name = \"test\"\n",
                  "name = \"test\"\ncapabilities = [\"blob_finder\", \"sonar\", \"prod_b\", "
                  "\"gripper\"]\n");
}

TEST(SceneErrors, UnknownCapabilityOfARobotNamesItsFieldAndTheDeclaration) {
  const std::string text =
      declaring_gripper(replaced(kValidScene, "capabilities = [\"blob_finder\", \"sonar\"]\nstart",
                                 "capabilities = [\"blob_finder\", \"sonar\", \"grip\"]\nstart"));
  expect_scene_error(text, line_containing(text, "\"grip\""), "robot[2].capabilities[2]",
                     {"unknown capability 'grip'",
                      "capabilities = [...] declares: blob_finder, sonar, prod_b, gripper"});
}

TEST(SceneErrors, UnknownCapabilityOfATaskNamesItsField) {
  // A declaring scene drops the implied four: prod_ac is unknown here.
  const std::string text = declaring_gripper(
      replaced(kValidScene, "capabilities = [\"blob_finder\", \"sonar\", \"prod_b\"]\nrobots",
               "capabilities = [\"blob_finder\", \"sonar\", \"prod_ac\"]\nrobots"));
  expect_scene_error(
      text, line_containing(text, "\"prod_ac\""), "task[1].capabilities[2]",
      {"unknown capability 'prod_ac'", "declares: blob_finder, sonar, prod_b, gripper"});
}

TEST(SceneErrors, ACapabilityDeclaredTwiceNamesBothEntries) {
  const std::string text =
      replaced(kValidScene, "name = \"test\"\n",
               "name = \"test\"\ncapabilities = [\n  \"blob_finder\",\n  \"sonar\",\n  "
               "\"prod_b\",\n  \"sonar\",\n]\n");
  expect_scene_error(
      text, line_containing(text, "\"sonar\"", 1), "capabilities[3]",
      {"capability 'sonar' is declared twice",
       "capabilities[1] at line " + std::to_string(line_containing(text, "\"sonar\""))});
}

TEST(SceneErrors, ACapabilityNameIsOneWord) {
  for (const std::string_view bad : {"\"\"", "\"two words\"", "\"a,b\""}) {
    const std::string text =
        replaced(kValidScene, "name = \"test\"\n",
                 "name = \"test\"\ncapabilities = [\"blob_finder\", " + std::string(bad) + "]\n");
    expect_scene_error(text, line_containing(text, "capabilities = [\"blob"), "capabilities[1]",
                       {"expected a capability name of 1 to 64 letters, digits, '_' or '-'"});
  }
}

TEST(SceneErrors, TheCapabilityDeclarationIsAnArrayOfStrings) {
  std::string text =
      replaced(kValidScene, "name = \"test\"\n", "name = \"test\"\ncapabilities = \"gripper\"\n");
  expect_scene_error(text, line_containing(text, "capabilities = \"gripper\""), "capabilities",
                     {"expected an array of capability names", "got a string"});
  text = replaced(kValidScene, "name = \"test\"\n",
                  "name = \"test\"\ncapabilities = [\"sonar\", 3]\n");
  expect_scene_error(text, line_containing(text, "capabilities = [\"sonar\", 3]"),
                     "capabilities[1]", {"expected a string", "got an integer"});
}

TEST(SceneErrors, AtMost1024CapabilitiesMayBeDeclared) {
  std::string names = "[\"blob_finder\", \"sonar\", \"prod_b\"";
  for (int i = 3; i < 1025; ++i) {
    names += ",\n\"c";
    names += std::to_string(i);
    names += '"';
  }
  names += "]";
  const std::string text =
      replaced(kValidScene, "name = \"test\"\n", "name = \"test\"\ncapabilities = " + names + "\n");
  expect_scene_error(text, line_containing(text, "\"c1024\""), "capabilities[1024]",
                     {"too many capabilities: 1025", "limit is 1024"});
}

TEST(SceneErrors, UnknownRobotKind) {
  const std::string text = replaced(kValidScene, "kind = \"pioneer\"", "kind = \"peoneer\"");
  expect_scene_error(text, line_containing(text, "peoneer"), "robot[0].kind",
                     {"unknown robot kind 'peoneer'", "'pioneer'"});
}

TEST(SceneErrors, UnknownObjectKind) {
  const std::string text = replaced(kValidScene, "kind = \"B\"", "kind = \"D\"");
  expect_scene_error(text, line_containing(text, "kind = \"D\""), "object[0].kind",
                     {"unknown block kind 'D'; the scene's [block_kind.NAME] tables declare 'B' "
                      "(A, B and C may be used undeclared)"});
}

TEST(SceneErrors, UnknownObjectIdOfATask) {
  const std::string text = replaced(kValidScene, "object = 0\nhard", "object = 3\nhard");
  expect_scene_error(text, line_containing(text, "object = 3"), "task[1].object",
                     {"unknown object id 3", "objects are 0..0"});
}

TEST(SceneErrors, SlotIndexOutOfRange) {
  const std::string text = replaced(kValidScene, "slot = 0", "slot = 1");
  expect_scene_error(text, line_containing(text, "slot = 1"), "object[0].slot",
                     {"slot 1 is out of range", "slots are 0..0"});
}

TEST(SceneErrors, UnknownDependencyId) {
  const std::string text = replaced(kValidScene, "hard = [0]", "hard = [0, 7]");
  expect_scene_error(text, line_containing(text, "hard = [0, 7]"), "task[1].hard[1]",
                     {"unknown task id 7", "tasks are 0..1"});
}

TEST(SceneErrors, DependencyCycleIsNamed) {
  // Task 0 softly depends on task 1, which hard-depends on 0.
  const std::string text =
      replaced(kValidScene, "object = 0\ncapabilities = [\"blob_finder\", \"sonar\"]",
               "object = 0\nsoft = [1]\ncapabilities = [\"blob_finder\", \"sonar\"]");
  expect_scene_error(text, line_containing(text, "hard = [0]"), "task[1].hard[0]",
                     {"dependency cycle task 0 -> 1 -> 0", "acyclic"});
}

TEST(SceneErrors, SelfDependencyIsACycle) {
  const std::string text = replaced(kValidScene, "hard = [0]", "hard = [0]\nsoft = [1]");
  expect_scene_error(text, line_containing(text, "soft = [1]"), "task[1].soft[0]",
                     {"dependency cycle task 1 -> 1"});
}

TEST(SceneErrors, LongerCycleThroughThreeTasks) {
  // 0 -> 2 -> 1 -> 0 (find 0 soft on push 2, a second push chain).
  std::string text =
      replaced(kValidScene, "object = 0\ncapabilities = [\"blob_finder\", \"sonar\"]",
               "object = 0\nsoft = [2]\ncapabilities = [\"blob_finder\", \"sonar\"]");
  text +=
      "\n[[task]]\nid = 2\nkind = \"find\"\nobject = 0\nhard = [1]\n"
      "capabilities = [\"blob_finder\"]\n";
  expect_scene_error(text, line_containing(text, "hard = [0]"), "task[1].hard[0]",
                     {"dependency cycle task 0 -> 2 -> 1 -> 0"});
}

TEST(SceneErrors, TaskNoRobotCanDoIsInfeasible) {
  const std::string text =
      replaced(kValidScene, "\"sonar\", \"prod_b\"]\nrobots", "\"sonar\", \"prod_ac\"]\nrobots");
  expect_scene_error(
      text, line_containing(text, "\"prod_ac\"]"), "task[1].capabilities",
      {"no robot of the team has all of the capabilities", "blob_finder,sonar,prod_ac"});
}

TEST(SceneErrors, TaskNeedingMoreRobotsThanTheTeamHasIsInfeasible) {
  const std::string text = replaced(kValidScene, "robots = 2", "robots = 3");
  expect_scene_error(text, line_containing(text, "robots = 3"), "task[1].robots",
                     {"needs 3 robots", "the team has only 2 (robots 0, 1)"});
}

TEST(SceneErrors, RobotOutsideTheArena) {
  const std::string text =
      replaced(kValidScene, "start = [3.0, 2.0, 0.0]", "start = [9.0, 2.0, 0.0]");
  expect_scene_error(text, line_containing(text, "start = [9.0"), "robot[0].start",
                     {"must lie inside the arena [0, 8] x [0, 6]"});
}

TEST(SceneErrors, RobotTouchingTheWallFromInsideIsOutside) {
  // Its body (radius 0.25) would stick out of the arena.
  const std::string text =
      replaced(kValidScene, "start = [3.0, 2.0, 0.0]", "start = [3.0, 0.1, 0.0]");
  expect_scene_error(text, line_containing(text, "start = [3.0, 0.1"), "robot[0].start",
                     {"radius 0.25", "must lie inside the arena"});
}

TEST(SceneErrors, RobotsOverlapping) {
  const std::string text =
      replaced(kValidScene, "start = [3.0, 3.0, 0.0]", "start = [3.0, 2.3, 0.0]");
  expect_scene_error(text, line_containing(text, "start = [3.0, 2.3"), "robot[1].start",
                     {"overlaps robot 0"});
}

TEST(SceneErrors, AnyFiniteHeadingIsAccepted) {
  const std::string text =
      replaced(kValidScene, "start = [3.0, 2.0, 0.0]", "start = [3.0, 2.0, -7.5]");
  EXPECT_EQ(parse_scene(text, "heading.toml").world.robots[0].start.theta, -7.5);
}

TEST(SceneErrors, ObjectRegionOutsideTheArena) {
  const std::string text = replaced(kValidScene, "center = [6.0, 3.0]", "center = [7.5, 3.0]");
  expect_scene_error(text, line_containing(text, "center = [7.5"), "object[0].region.center",
                     {"must lie inside the arena"});
}

TEST(SceneErrors, SlotOutsideTheSiteArea) {
  const std::string text = replaced(kValidScene, "position = [0.8, 3.0]", "position = [3.0, 3.0]");
  expect_scene_error(text, line_containing(text, "position = [3.0"), "site.slot[0].position",
                     {"must lie inside the site area"});
}

TEST(SceneErrors, StepDurationMustBeAWholeMultipleOfPhysicsDt) {
  const std::string text = kValidScene + "\n[world]\nstep_duration = 1.0\nphysics_dt = 0.3\n";
  expect_scene_error(text, line_containing(text, "physics_dt = 0.3"), "world.physics_dt",
                     {"whole multiple of physics_dt"});
}

TEST(SceneErrors, PhysicsDtMustBePositive) {
  const std::string text = kValidScene + "\n[world]\nphysics_dt = 0.0\n";
  expect_scene_error(text, line_containing(text, "physics_dt = 0.0"), "world.physics_dt",
                     {"expected a number in [1e-04, 1]", "got 0"});
}

TEST(SceneErrors, MaxStepsHasAnExplicitLimit) {
  const std::string text = replaced(kValidScene, "max_steps = 50", "max_steps = 100001");
  expect_scene_error(text, line_containing(text, "max_steps"), "run.max_steps",
                     {"expected an integer in 1..100000", "got 100001"});
}

TEST(SceneErrors, FailuresBeyondTheTeam) {
  const std::string text = replaced(kValidScene, "failures = 1", "failures = 4");
  expect_scene_error(text, line_containing(text, "failures = 4"), "faults.failures",
                     {"at most the team's 3 robots"});
}

TEST(SceneErrors, RobotCountHasAnExplicitLimit) {
  std::string text = replaced(kValidScene, "width = 8.0", "width = 100.0");
  text = replaced(text, "height = 6.0", "height = 100.0");
  for (int id = 3; id < 1025; ++id) {
    text += "\n[[robot]]\nid = " + std::to_string(id) +
            "\nkind = \"pioneer\"\ncapabilities = []\nstart = [" +
            std::to_string(10 + 2 * (id % 40)) + ".0, " + std::to_string(10 + 3 * (id / 40)) +
            ".0, 0.0]\n";
  }
  // The 1025th [[robot]] table of the file.
  expect_scene_error(text, line_containing(text, "[[robot]]", 1024), "robot[1024]",
                     {"too many robots: 1025", "limit is 1024"});
}

TEST(SceneErrors, PushWithoutItsFindAmongHardDependencies) {
  const std::string text = replaced(kValidScene, "hard = [0]\n", "");
  expect_scene_error(text, line_containing(text, "[[task]]", 1), "task[1].hard",
                     {"must have its find task 0 among its hard dependencies"});
}

TEST(SceneErrors, PushCoalitionSmallerThanTheBlockNeeds) {
  const std::string text = replaced(kValidScene, "robots = 2", "robots = 1");
  expect_scene_error(text, line_containing(text, "robots = 1"), "task[1].robots",
                     {"expected at least 2 robots", "block of kind B"});
}

TEST(SceneErrors, AgentVariantMustBeKnown) {
  const std::string text = kValidScene + "\n[agent]\nvariant = \"fast\"\n";
  expect_scene_error(text, line_containing(text, "variant"), "agent.variant",
                     {"unknown protocol variant 'fast'", "\"paper\" or \"robust\""});
}

TEST(SceneErrors, AgentParametersAreRead) {
  const std::string text =
      kValidScene + "\n[agent]\nvariant = \"paper\"\nauction_duration = 4\nexchange_cost = 2.5\n";
  const Scene scene = parse_scene(text, "agent.toml");
  EXPECT_EQ(scene.agent.variant, coord::ProtocolVariant::paper);
  EXPECT_EQ(scene.agent.auction_duration, 4);
  EXPECT_EQ(scene.agent.exchange_cost, 2.5);
  EXPECT_EQ(scene.agent.execution_timeout, coord::AgentParams{}.execution_timeout);
}

TEST(SceneErrors, UnreadableFileNamesThePath) {
  try {
    (void)load_scene("/nonexistent/scene.toml");
    ADD_FAILURE() << "expected an error";
  } catch (const SceneError& error) {
    EXPECT_EQ(error.file(), "/nonexistent/scene.toml");
    EXPECT_THAT(std::string(error.what()), ::testing::HasSubstr("cannot open the scene file"));
  }
}

TEST(SceneErrors, FixtureFileReportsItsPathAndLine) {
  const std::string path = std::string(COBUILD_SOURCE_DIR) + "/tests/sim/data/cycle.toml";
  try {
    (void)load_scene(path);
    ADD_FAILURE() << "expected an error";
  } catch (const SceneError& error) {
    EXPECT_EQ(error.file(), path);
    EXPECT_EQ(error.field(), "task[1].hard[0]");
    EXPECT_THAT(std::string(error.what()),
                ::testing::StartsWith(path + ":" + std::to_string(error.line()) + ": task[1]"));
    EXPECT_THAT(std::string(error.what()),
                ::testing::HasSubstr("dependency cycle task 0 -> 1 -> 0"));
  }
}

}  // namespace
}  // namespace cobuild::sim
