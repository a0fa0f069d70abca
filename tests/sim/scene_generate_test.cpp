// `cobuild generate` (issue 21): the scenes it writes load for teams of 10, 100 and 1000 and run
// on both backends; parameters that cannot make a scene name their flag.
#include <gtest/gtest.h>

#include <string>

#include "cobuild/sim/run.hpp"
#include "cobuild/sim/scene.hpp"
#include "cobuild/sim/scene_generate.hpp"

namespace cobuild::sim {
namespace {

GenerateParams team_of(int robots, std::array<int, 3> blocks, int sites, int obstacles) {
  GenerateParams p;
  p.robots = robots;
  p.blocks = blocks;
  p.sites = sites;
  p.obstacles = obstacles;
  p.seed = 7;
  return p;
}

void expect_error(const GenerateParams& p, const std::string& flag, const std::string& says) {
  try {
    (void)generate_scene(p);
    ADD_FAILURE() << "expected an error naming " << flag;
  } catch (const GenerateError& e) {
    EXPECT_EQ(e.flag, flag) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(flag + ": ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
  }
}

TEST(SceneGenerate, TeamsOfTenHundredAndThousandLoad) {
  struct Case {
    int robots;
    std::array<int, 3> blocks;
    int sites;
    int obstacles;
  };
  for (const Case& c : {Case{10, {1, 3, 1}, 1, 0}, Case{100, {10, 20, 10}, 5, 10},
                        Case{1000, {100, 200, 100}, 40, 50}}) {
    const GeneratedScene generated =
        generate_scene(team_of(c.robots, c.blocks, c.sites, c.obstacles));
    const Scene scene = parse_scene(generated.text, "generated.toml");
    const int blocks = c.blocks[0] + c.blocks[1] + c.blocks[2];
    EXPECT_EQ(static_cast<int>(scene.team.size()), c.robots);
    EXPECT_EQ(static_cast<int>(scene.world.objects.size()), blocks);
    EXPECT_EQ(static_cast<int>(scene.mission.tasks.size()), 2 * blocks);
    EXPECT_EQ(static_cast<int>(scene.world.sites.size()), c.sites);
    EXPECT_EQ(static_cast<int>(scene.world.obstacles.size()), c.obstacles);
    EXPECT_EQ(scene.world.width, generated.width);
    EXPECT_EQ(scene.world.height, generated.height);
    EXPECT_LE(scene.world.width, 4.0 / 3.0 * scene.world.height + 1.0);
  }
}

TEST(SceneGenerate, TheMixSharesTheTeamAndEveryPushHasItsCrew) {
  GenerateParams p = team_of(100, {5, 5, 5}, 1, 0);
  p.mix = {1.0, 2.0, 1.0};
  const GeneratedScene generated = generate_scene(p);
  EXPECT_EQ(generated.team, (std::array<int, 3>{25, 50, 25}));
  const Scene scene = parse_scene(generated.text, "generated.toml");
  // Any part of the team has the mix: the first 40 robots hold 10 B pushers.
  int with_prod_b = 0;
  for (int id = 0; id < 40; ++id) {
    const auto& caps = scene.team[static_cast<std::size_t>(id)].caps;
    with_prod_b += caps.has(coord::Capability::prod_b) ? 1 : 0;
  }
  EXPECT_EQ(with_prod_b, 10);
}

TEST(SceneGenerate, TheSameParametersGiveTheSameSceneAndTheSeedMovesBlocksAndPillars) {
  const GenerateParams p = team_of(30, {3, 6, 3}, 2, 4);
  EXPECT_EQ(generate_scene(p).text, generate_scene(p).text);
  GenerateParams other = p;
  other.seed = 8;
  const Scene a = parse_scene(generate_scene(p).text, "a.toml");
  const Scene b = parse_scene(generate_scene(other).text, "b.toml");
  bool moved = false;
  for (std::size_t o = 0; o < a.world.objects.size(); ++o) {
    moved = moved || a.world.objects[o].region.center.y != b.world.objects[o].region.center.y;
  }
  EXPECT_TRUE(moved);
  EXPECT_EQ(a.world.width, b.world.width);
}

TEST(SceneGenerate, TenRobotSceneRunsOnBothBackends) {
  const Scene scene = parse_scene(generate_scene(team_of(10, {1, 3, 1}, 1, 2)).text, "ten.toml");
  for (const BackendKind backend : {BackendKind::kinematic, BackendKind::box2d}) {
    RunConfig config = default_config(scene);
    config.backend = backend;
    config.max_steps = 12;
    config.check_invariants = true;
    const RunMetrics m = run_mission(scene, config);
    EXPECT_EQ(m.steps, 12) << backend_name(backend);
    EXPECT_GT(m.messages, 0) << backend_name(backend);
    EXPECT_GT(m.distance, 1.0) << backend_name(backend) << ": nobody moved";
    EXPECT_TRUE(m.violations.empty()) << backend_name(backend);
  }
}

TEST(SceneGenerate, ParametersThatMakeNoSceneNameTheirFlag) {
  GenerateParams crewless = team_of(10, {0, 0, 2}, 1, 0);
  crewless.mix = {8.0, 2.0, 0.0};
  expect_error(crewless, "--mix", "the C blocks need 3 robots with prod_ac, the mix gives 2 of 10");
  GenerateParams no_b = team_of(10, {1, 1, 0}, 1, 0);
  no_b.mix = {1.0, 1.0, 0.0};
  expect_error(no_b, "--mix", "the B blocks need 2 robots with prod_b");
  expect_error(team_of(10, {1, 1, 0}, 3, 0), "--sites", "at most one site per block (2)");
  expect_error(team_of(10, {0, 0, 0}, 1, 0), "--blocks", "expected 1..4096 blocks in all");
  GenerateParams cramped = team_of(100, {10, 10, 10}, 3, 0);
  cramped.arena = std::array<double, 2>{12.0, 40.0};
  expect_error(cramped, "--arena", "too narrow");
  GenerateParams low = team_of(10, {1, 30, 1}, 1, 0);
  low.arena = std::array<double, 2>{100.0, 10.0};
  expect_error(low, "--arena", "too low");
}

TEST(SceneGenerate, AGivenArenaAndRangeAreKeptExactly) {
  GenerateParams p = team_of(10, {1, 3, 1}, 1, 0);
  p.arena = std::array<double, 2>{40.123456789, 25.0};
  const Scene global = parse_scene(generate_scene(p).text, "given.toml");
  EXPECT_EQ(global.world.width, 40.123456789);
  EXPECT_EQ(global.world.height, 25.0);
  EXPECT_FALSE(global.radio.range_limited);
  p.range = 7.25;
  const Scene limited = parse_scene(generate_scene(p).text, "range.toml");
  EXPECT_TRUE(limited.radio.range_limited);
  EXPECT_EQ(limited.radio.range, 7.25);
}

}  // namespace
}  // namespace cobuild::sim
