// Capabilities are names a scene declares (top-level `capabilities = [...]`, documented at the top
// of scenes/construction.toml): robots and tasks refer to them by name, any number of them, and a
// scene without a declaration has the paper's four implied and runs exactly as before.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cobuild/sim/run.hpp"
#include "scene_test_util.hpp"

namespace cobuild::sim {
namespace {

using namespace scene_test;
using coord::Capability;
using ::testing::ElementsAre;

std::string read_text(const std::string& path) {
  std::ifstream file(path);
  EXPECT_TRUE(file) << path;
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

std::string source_path(const std::string& relative) {
  return std::string(COBUILD_SOURCE_DIR) + "/" + relative;
}

// kValidScene with a top-level declaration after its name.
std::string declaring(std::string_view declaration, std::string text = kValidScene) {
  return replaced(std::move(text), "name = \"test\"\n",
                  "name = \"test\"\ncapabilities = " + std::string(declaration) + "\n");
}

// `text` with robot `robot`'s capabilities (kValidScene's robots 0-2 start at y = 2, 3, 4).
std::string with_robot_caps(std::string text, int robot, std::string_view before,
                            std::string_view after) {
  const std::string start = "\nstart = [3.0, " + std::to_string(2 + robot) + ".0, 0.0]";
  return replaced(std::move(text), "capabilities = " + std::string(before) + start,
                  "capabilities = " + std::string(after) + start);
}

// kValidScene where only robots 0 and 1 carry a gripper and the push needs it.
std::string gripper_scene() {
  std::string text = declaring(R"(["blob_finder", "sonar", "prod_b", "gripper"])");
  for (int robot = 0; robot < 2; ++robot) {
    text = with_robot_caps(text, robot, R"(["blob_finder", "sonar", "prod_b"])",
                           R"(["gripper", "blob_finder", "sonar", "prod_b"])");
  }
  return replaced(
      text, "capabilities = [\"blob_finder\", \"sonar\", \"prod_b\"]\nrobots = 2",
      "capabilities = [\"blob_finder\", \"sonar\", \"prod_b\", \"gripper\"]\nrobots = 2");
}

RunMetrics run_kinematic(const Scene& scene, std::uint64_t seed = 1) {
  RunConfig config = default_config(scene);
  config.backend = BackendKind::kinematic;
  config.loss = 0.0;
  config.failures = 0;
  config.seed = seed;
  config.max_steps = 200;
  return run_mission(scene, config);
}

TEST(SceneCapabilities, AGripperUsedByRobotsAndATaskLoadsAndTheMissionCompletes) {
  const Scene scene = parse_scene(gripper_scene(), "gripper.toml");
  EXPECT_THAT(scene.mission.capability_names,
              ElementsAre("blob_finder", "sonar", "prod_b", "gripper"));
  const auto gripper = scene.mission.capability("gripper");
  ASSERT_TRUE(gripper.has_value());
  EXPECT_EQ(gripper->index, 3);
  EXPECT_TRUE(scene.team[0].caps.has(*gripper));
  EXPECT_TRUE(scene.team[1].caps.has(*gripper));
  EXPECT_FALSE(scene.team[2].caps.has(*gripper));
  EXPECT_TRUE(scene.mission.tasks[1].required_caps.has(*gripper));
  EXPECT_EQ(scene.mission.capability_list(scene.mission.tasks[1].required_caps),
            "blob_finder,sonar,prod_b,gripper");
  const RunMetrics m = run_kinematic(scene);
  EXPECT_TRUE(m.completed) << "steps " << m.steps;
  EXPECT_TRUE(m.feasible);
}

TEST(SceneCapabilities, AGripperOnlyOneRobotHasMakesATwoRobotPushInfeasible) {
  const std::string text =
      with_robot_caps(gripper_scene(), 0, R"(["gripper", "blob_finder", "sonar", "prod_b"])",
                      R"(["blob_finder", "sonar", "prod_b"])");
  expect_scene_error(text, line_containing(text, "robots = 2"), "task[1].robots",
                     {"needs 2 robots with [blob_finder,sonar,prod_b,gripper]", "robot 1"});
}

TEST(SceneCapabilities, ADeclaredButUnusedCapabilityIsFine) {
  const Scene scene =
      parse_scene(declaring(R"(["blob_finder", "sonar", "prod_b", "laser"])"), "unused.toml");
  EXPECT_EQ(scene.mission.capability("laser"), Capability(3));
  for (const auto& robot : scene.team)
    EXPECT_FALSE(robot.caps.has(Capability(3)));
  EXPECT_TRUE(run_kinematic(scene).completed);
}

// Every `capabilities = [...]` of the scene's robots and tasks emptied to `[]`. (Plain string
// search: std::regex trips GCC 12's -Wmaybe-uninitialized under the sanitizers.)
std::string without_capability_lists(std::string text) {
  const std::string key = "capabilities = [";
  for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) {
    const std::size_t open = at + key.size();
    const std::size_t close = text.find(']', open);
    if (close == std::string::npos) break;
    text.erase(open, close - open);
  }
  return text;
}

TEST(SceneCapabilities, AnEmptyDeclarationAllowsTasksThatNeedNothing) {
  const std::string text = declaring("[]", without_capability_lists(kValidScene));
  const Scene scene = parse_scene(text, "none.toml");
  EXPECT_TRUE(scene.mission.capability_names.empty());
  EXPECT_TRUE(scene.team[2].caps.covers(scene.mission.tasks[1].required_caps));
}

// Indices follow the declaration's order, but nothing in a run depends on an index: the
// kinematic backend finds the camera by the name "blob_finder" wherever it is declared.
TEST(SceneCapabilities, RunsDependOnNamesNotOnTheirOrderInTheDeclaration) {
  const Scene implied = parse_scene(kValidScene, "implied.toml");
  const Scene reordered = parse_scene(
      declaring(R"(["gripper", "prod_b", "prod_ac", "sonar", "blob_finder"])"), "reordered.toml");
  EXPECT_EQ(reordered.mission.capability("blob_finder"), Capability(4));
  EXPECT_TRUE(reordered.team[2].caps.has(Capability(4)));
  EXPECT_FALSE(reordered.team[2].caps.has(Capability::blob_finder));  // index 0 is the gripper
  for (const BackendKind backend : {BackendKind::kinematic, BackendKind::box2d}) {
    for (const std::uint64_t seed : {1u, 2u}) {
      RunConfig config = default_config(implied);
      config.backend = backend;
      config.seed = seed;
      config.loss = 0.2;
      const RunMetrics a = run_mission(implied, config);
      const RunMetrics b = run_mission(reordered, config);
      EXPECT_EQ(a.trace_hash, b.trace_hash) << backend_name(backend) << " seed " << seed;
      EXPECT_EQ(a.steps, b.steps);
    }
  }
}

TEST(SceneCapabilities, MoreThanSixtyFourCapabilitiesWork) {
  // 100 declared names; robots 0 and 1 carry cap64 and cap99 too, and the push needs both.
  std::string names = "[\"blob_finder\", \"sonar\", \"prod_b\"";
  for (int i = 3; i < 100; ++i) {
    names += ", \"cap";
    names += std::to_string(i);
    names += '"';
  }
  names += "]";
  std::string text = declaring(names);
  for (int robot = 0; robot < 2; ++robot) {
    text = with_robot_caps(text, robot, R"(["blob_finder", "sonar", "prod_b"])",
                           R"(["cap99", "blob_finder", "sonar", "prod_b", "cap64"])");
  }
  text = replaced(text, "capabilities = [\"blob_finder\", \"sonar\", \"prod_b\"]\nrobots = 2",
                  "capabilities = [\"cap64\", \"prod_b\", \"cap99\"]\nrobots = 2");
  const Scene scene = parse_scene(text, "many.toml");
  ASSERT_EQ(scene.mission.capability_names.size(), 100u);
  EXPECT_EQ(scene.mission.capability("cap99"), Capability(99));
  EXPECT_EQ(scene.mission.capability_list(scene.team[0].caps),
            "blob_finder,sonar,prod_b,cap64,cap99");
  EXPECT_EQ(scene.mission.capability_list(scene.mission.tasks[1].required_caps),
            "prod_b,cap64,cap99");
  EXPECT_FALSE(scene.team[2].caps.covers(scene.mission.tasks[1].required_caps));
  EXPECT_TRUE(run_kinematic(scene).completed);

  // Only robot 0 keeps cap99: too few robots for the push, reported with its names.
  const std::string fewer =
      with_robot_caps(text, 0, R"(["cap99", "blob_finder", "sonar", "prod_b", "cap64"])",
                      R"(["blob_finder", "sonar", "prod_b", "cap64"])");
  expect_scene_error(fewer, line_containing(fewer, "robots = 2"), "task[1].robots",
                     {"[prod_b,cap64,cap99]", "has only 1 (robot 1)"});
}

// Every scene shipped (scenes/, tests/sim/data/) that loads runs exactly as with the paper's four
// declared explicitly, and construction.toml (which declares them) as with them implied.
TEST(SceneCapabilities, ScenesWithoutADeclarationRunAsIfThePapersFourWereDeclared) {
  const std::string paper_four = R"(["blob_finder", "sonar", "prod_ac", "prod_b"])";
  int checked = 0;
  for (const std::string dir : {"scenes", "tests/sim/data"}) {
    for (const auto& entry : std::filesystem::directory_iterator(source_path(dir))) {
      if (entry.path().extension() != ".toml") continue;
      const std::string path = entry.path().string();
      const std::string text = read_text(path);
      Scene as_is;
      try {
        as_is = parse_scene(text, path);
      } catch (const SceneError&) {
        continue;  // the error files stay errors (scene_errors_test.cpp holds their messages)
      }
      SCOPED_TRACE(path);
      const std::string declaration = "capabilities = " + paper_four + "\n";
      std::string other;
      if (text.find(declaration) != std::string::npos) {
        other = replaced(text, declaration, "");
      } else {
        const auto name_end = text.find('\n', text.find("name = "));
        ASSERT_NE(name_end, std::string::npos);
        other = text.substr(0, name_end + 1) + declaration + text.substr(name_end + 1);
      }
      const Scene flipped = parse_scene(other, path);
      EXPECT_EQ(flipped.mission.capability_names, as_is.mission.capability_names);
      for (std::size_t r = 0; r < as_is.team.size(); ++r)
        EXPECT_EQ(flipped.team[r].caps, as_is.team[r].caps);
      for (const BackendKind backend : {BackendKind::kinematic, BackendKind::box2d}) {
        RunConfig config = default_config(as_is);
        config.backend = backend;
        config.loss = 0.3;
        config.failures = 1;
        config.seed = 3;
        config.max_steps = std::min(config.max_steps, 120);
        EXPECT_EQ(run_mission(as_is, config).trace_hash, run_mission(flipped, config).trace_hash)
            << backend_name(backend);
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 2);  // construction.toml and small.toml at least
}

}  // namespace
}  // namespace cobuild::sim
