// Durable, resumable, sharded sweeps through the cobuild executable (COBUILD_BIN): a sweep killed
// with SIGKILL and resumed, and shards merged, give the runs.csv of an uninterrupted sweep byte
// for byte; merge refuses folders that do not make one sweep; --set and --grid add columns and
// name themselves in errors; a non-empty --out is refused.
#include <gtest/gtest.h>

#include "support/command.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Result = cobuild::test::CommandResult;
using cobuild::test::count_lines;
using cobuild::test::run_cobuild;

std::string read(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

const std::string kScene = std::string(COBUILD_SOURCE_DIR) + "/scenes/construction.toml";
const std::string kGrid = kScene + " --loss 0,0.3,0.6 --failures 0,1 --runs 4 --quiet";

class SweepCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::getenv("COBUILD_BIN") == nullptr) GTEST_SKIP() << "COBUILD_BIN not set";
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) /
           (std::string("cobuild_sweep_cli_") + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string at(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

TEST_F(SweepCli, ResumeAfterSigkillGivesTheUninterruptedRunsCsv) {
  const std::string grid = kScene + " --loss 0:1:0.1 --failures 0,1,2 --runs 10 --jobs 2 --quiet";
  ASSERT_EQ(run_cobuild("sweep " + grid + " --out " + at("whole")).code, 0);
  const std::string whole = read(at("whole/runs.csv"));
  ASSERT_EQ(count_lines(whole), 1 + 11 * 3 * 10);

  // Killed once some rows are written and long before the end.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string command =
        std::string(std::getenv("COBUILD_BIN")) + " sweep " + grid + " --out " + at("killed");
    execl("/bin/sh", "sh", "-c", ("exec " + command + " >/dev/null 2>&1").c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  long rows = 0;
  for (int i = 0; i < 20000 && rows < 40; ++i) {
    usleep(1000);
    rows = count_lines(read(at("killed/runs.csv")));
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep ended before the kill; make it longer";
  const long kept = count_lines(read(at("killed/runs.csv")));
  EXPECT_GE(kept, 40);
  EXPECT_LT(kept, count_lines(whole));

  const Result resumed = run_cobuild("sweep " + grid + " --out " + at("killed") + " --resume");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resumed"), std::string::npos) << resumed.output;
  EXPECT_EQ(read(at("killed/runs.csv")), whole);
  EXPECT_EQ(read(at("killed/violations.csv")), read(at("whole/violations.csv")));
  EXPECT_EQ(read(at("killed/table3.md")), read(at("whole/table3.md")));
}

TEST_F(SweepCli, AResumeWithOtherFlagsOrIntoAnotherFolderIsRefused) {
  ASSERT_EQ(run_cobuild("sweep " + kGrid + " --out " + at("a")).code, 0);
  Result r = run_cobuild("sweep " + kGrid + " --runs 5 --out " + at("a") + " --resume");
  EXPECT_EQ(r.code, 2) << r.output;
  r = run_cobuild("sweep " + kScene + " --loss 0,0.5 --failures 0,1 --runs 4 --out " + at("a") +
                  " --resume");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("holds another sweep"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"losses\": [0, 0.3, 0.6]"), std::string::npos) << r.output;
  fs::create_directories(at("other"));
  std::ofstream(at("other/notes.txt")) << "mine\n";
  r = run_cobuild("sweep " + kGrid + " --out " + at("other") + " --resume");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("no manifest.json"), std::string::npos) << r.output;
  // A finished sweep resumed runs nothing and changes nothing.
  const std::string before = read(at("a/runs.csv"));
  r = run_cobuild("sweep " + kGrid + " --out " + at("a") + " --resume");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("24 resumed"), std::string::npos) << r.output;
  EXPECT_EQ(read(at("a/runs.csv")), before);
}

TEST_F(SweepCli, ANonEmptyOutIsRefusedAndForceReplacesTheOldOutputsAndPlots) {
  ASSERT_EQ(run_cobuild("sweep " + kGrid + " --out " + at("a")).code, 0);
  const std::string before = read(at("a/runs.csv"));
  Result r = run_cobuild("sweep " + kScene + " --runs 1 --quiet --out " + at("a"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--out: '" + at("a") + "' is not empty"), std::string::npos) << r.output;
  EXPECT_EQ(read(at("a/runs.csv")), before);  // untouched
  fs::create_directories(at("a/plots"));
  std::ofstream(at("a/plots/completion.png")) << "old";
  std::ofstream(at("a/fig8_steps.png")) << "old";
  std::ofstream(at("a/notes.txt")) << "mine\n";
  r = run_cobuild("sweep " + kScene + " --runs 1 --quiet --force --out " + at("a"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(count_lines(read(at("a/runs.csv"))), 2);
  EXPECT_FALSE(fs::exists(at("a/plots")));
  EXPECT_FALSE(fs::exists(at("a/fig8_steps.png")));
  EXPECT_TRUE(fs::exists(at("a/notes.txt")));  // not cobuild's
}

TEST_F(SweepCli, ShardsMergedEqualTheWholeSweep) {
  ASSERT_EQ(run_cobuild("sweep " + kGrid + " --jobs 2 --out " + at("whole")).code, 0);
  std::string shards;
  for (int k = 1; k <= 3; ++k) {
    const std::string dir = at("shard" + std::to_string(k));
    ASSERT_EQ(
        run_cobuild("sweep " + kGrid + " --shard " + std::to_string(k) + "/3 --out " + dir).code,
        0);
    EXPECT_EQ(count_lines(read(dir + "/runs.csv")), 1 + 8);  // 24 runs in three
    shards += " " + dir;
  }
  const Result r = run_cobuild("merge" + shards + " --out " + at("merged"));
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* file : {"runs.csv", "violations.csv", "table3.md", "scene.toml"})
    EXPECT_EQ(read(at("merged/") + file), read(at("whole/") + file)) << file;
  const std::string manifest = read(at("merged/manifest.json"));
  EXPECT_NE(manifest.find("\"sources\": ["), std::string::npos) << manifest;
  EXPECT_NE(manifest.find("\"runs_total\": 24"), std::string::npos) << manifest;
}

TEST_F(SweepCli, MergeRefusesMismatchedDuplicateAndMissingShards) {
  for (int k = 1; k <= 2; ++k) {
    ASSERT_EQ(run_cobuild("sweep " + kGrid + " --shard " + std::to_string(k) + "/2 --out " +
                          at("s" + std::to_string(k)))
                  .code,
              0);
  }
  ASSERT_EQ(run_cobuild("sweep " + kGrid + " --seed-base 5 --shard 2/2 --out " + at("other")).code,
            0);
  ASSERT_EQ(run_cobuild("sweep " + kGrid + " --shard 2/3 --out " + at("thirds")).code, 0);
  Result r = run_cobuild("merge " + at("s1") + " " + at("other") + " --out " + at("m"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("another sweep's plan"), std::string::npos) << r.output;
  r = run_cobuild("merge " + at("s1") + " " + at("thirds") + " --out " + at("m"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("shard 2/3"), std::string::npos) << r.output;
  r = run_cobuild("merge " + at("s1") + " " + at("s1") + " " + at("s2") + " --out " + at("m"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("a run given twice"), std::string::npos) << r.output;
  r = run_cobuild("merge " + at("s1") + " --out " + at("m"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("12 of the plan's 24 runs are in none of the folders"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(at("m/runs.csv")));
  r = run_cobuild("merge " + at("s1") + " " + at("s2") + " --out " + at("s1"));
  EXPECT_EQ(r.code, 2);  // not into a non-empty folder
}

TEST_F(SweepCli, ReportRebuildsTheTableAndDrawsThePlotsForAGrid) {
  ASSERT_EQ(
      run_cobuild("sweep " + kScene +
                  " --grid agent.busy_cost=1,50 --loss 0,0.5 --runs 2 --quiet --out " + at("r"))
          .code,
      0);
  const std::string table = read(at("r/table3.md"));
  fs::remove(at("r/table3.md"));
  const Result r = run_cobuild("report " + at("r"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(read(at("r/table3.md")), table);
  for (const char* name : {"completion", "fig8_steps", "fig9_active_time", "fig10_messages"}) {
    for (const char* extension : {".png", ".svg"}) {
      const fs::path plot = fs::path(at("r/plots")) / (std::string(name) + extension);
      EXPECT_TRUE(fs::exists(plot) && fs::file_size(plot) > 1000) << plot;
    }
  }
  EXPECT_EQ(run_cobuild("report " + at("nothing")).code, 1);
}

TEST_F(SweepCli, GridAndListsAddColumnsAndTheManifestRecordsThePlan) {
  const Result r = run_cobuild("sweep " + kScene +
                               " --grid agent.auction_timeout=2,12 --variant paper,robust --set "
                               "block_kind.B.mass=20 --runs 2 --quiet --out " +
                               at("g"));
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string csv = read(at("g/runs.csv"));
  EXPECT_EQ(csv.rfind("scene,scene_hash,backend,variant,agent.auction_timeout,loss,failures,"
                      "fail_step,max_steps,seed,completed,",
                      0),
            0u)
      << csv;
  EXPECT_EQ(count_lines(csv), 1 + 2 * 2 * 2);
  EXPECT_NE(csv.find("\nconstruction,"), std::string::npos);
  EXPECT_NE(csv.find(",kinematic,paper,2,0,0,25,200,1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",kinematic,robust,12,0,0,25,200,2,"), std::string::npos) << csv;
  const std::string manifest = read(at("g/manifest.json"));
  for (const char* field :
       {"\"command_line\": [\"cobuild\", \"sweep\"",
        "\"version\": ", "\"host\": ", "\"started\": ", "\"set\": [\"block_kind.B.mass=20\"]",
        "\"key\": \"agent.auction_timeout\"", "\"values\": [\"2\", \"12\"]",
        "\"variants\": [\"paper\", \"robust\"]", "\"backends\": [\"kinematic\"]"})
    EXPECT_NE(manifest.find(field), std::string::npos) << field << "\n" << manifest;
  EXPECT_EQ(manifest.find("\"finished\": null"), std::string::npos);
  EXPECT_EQ(read(at("g/scene.toml")), read(kScene));
  const std::string table = read(at("g/table3.md"));
  EXPECT_NE(table.find("## kinematic, robust, agent.auction_timeout=12"), std::string::npos);
}

TEST_F(SweepCli, SetAndGridErrorsNameTheFlag) {
  auto expect_error = [&](const std::string& args, const std::string& text) {
    const Result r = run_cobuild(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_EQ(count_lines(r.output), 1) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(text), std::string::npos) << args << "\n" << r.output;
  };
  const std::string out = " --out " + at("e");
  expect_error("run " + kScene + " --set agent.auction_timeout=x",
               "--set agent.auction_timeout=x: agent.auction_timeout: expected an integer");
  expect_error("run " + kScene + " --set radio.loss=2",
               "--set radio.loss=2: radio.loss: expected a number in [0, 1]");
  expect_error("run " + kScene + " --set agent.tyop=1", "--set agent.tyop=1: agent.tyop: unknown");
  expect_error("run " + kScene + " --set robot.3.start=[1,2]", "--set robot.3.start=[1,2]: robot[");
  expect_error("run " + kScene + " --set robot.30.start=[1,2,0]",
               "--set robot.30.start=[1,2,0]: robot has no element with id 30");
  expect_error("run " + kScene + " --set name.x=1", "--set name.x=1: name is a value");
  expect_error("run " + kScene + " --set agent.auction_timeout", "expected KEY=VALUE");
  expect_error("sweep " + kScene + " --grid agent.auction_timeout=2,x" + out,
               "--grid agent.auction_timeout=2,x: agent.auction_timeout: expected an integer");
  expect_error("sweep " + kScene + " --grid agent.auction_timeout=2,,3" + out, "--grid");
  expect_error("sweep " + kScene + " --grid radio.loss=0.1,0.2" + out, "--loss");
  expect_error(
      "sweep " + kScene + " --grid agent.auction_timeout=2,3 --set agent.auction_timeout=4" + out,
      "given twice");
  expect_error("sweep " + kScene + " --shard 3/2" + out, "--shard: expected K/N");
  expect_error("sweep " + kScene + " --backend kinematic,bullet" + out, "--backend");
  EXPECT_FALSE(fs::exists(at("e")));
  // An override valid alone can break the scene elsewhere: the error names the flag and the file.
  const Result r = run_cobuild("run " + kScene + " --set block_kind.B.robots_needed=9");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output.rfind("cobuild run: error: --set block_kind.B.robots_needed=9: ", 0), 0u)
      << r.output;
}

TEST_F(SweepCli, SetChangesTheRunAsTheSameValueInTheFileWould) {
  std::string text = read(kScene);
  const std::string header = "[agent]\n";
  const std::size_t at_agent = text.find(header);
  ASSERT_NE(at_agent, std::string::npos);
  text.insert(at_agent + header.size(), "busy_cost = 50\n");
  std::ofstream(at("edited.toml")) << text;
  const Result edited = run_cobuild("run " + at("edited.toml") + " --loss 0.5 --json");
  const Result set = run_cobuild("run " + kScene + " --loss 0.5 --json --set agent.busy_cost=50");
  const Result plain = run_cobuild("run " + kScene + " --loss 0.5 --json");
  auto hash = [](const std::string& json) { return json.substr(json.find("\"trace_hash\"")); };
  ASSERT_EQ(edited.code, 0) << edited.output;
  ASSERT_EQ(set.code, 0) << set.output;
  EXPECT_EQ(hash(set.output), hash(edited.output));
  EXPECT_NE(hash(set.output), hash(plain.output));
}

}  // namespace
