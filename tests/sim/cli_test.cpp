// The cobuild executable's command line (COBUILD_BIN): help on every command, and bad flags or
// values give one error line naming the flag with exit code 2.
#include <gtest/gtest.h>

#include "support/command.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

namespace {

using Result = cobuild::test::CommandResult;
using cobuild::test::count_lines;
using cobuild::test::run_cobuild;

void expect_usage_error(const std::string& args, const std::string& names) {
  const Result r = run_cobuild(args);
  EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
  EXPECT_EQ(count_lines(r.output), 1) << args << "\n" << r.output;
  EXPECT_NE(r.output.find(names), std::string::npos) << args << "\n" << r.output;
}

// A scratch path of this test process: worktrees' test runs share the temp folder.
std::string scratch(const std::string& name) {
  return ::testing::TempDir() + std::to_string(::getpid()) + "_" + name;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::getenv("COBUILD_BIN") == nullptr) GTEST_SKIP() << "COBUILD_BIN not set";
  }
};

TEST_F(Cli, HelpOnEveryCommand) {
  const char* const commands[] = {"--help", "run --help", "sweep --help"};
  const char* const mentions[] = {"cobuild sweep SCENE", "--check-invariants", "--videos-of"};
  for (int i = 0; i < 3; ++i) {
    const Result r = run_cobuild(commands[i]);
    EXPECT_EQ(r.code, 0) << commands[i];
    EXPECT_NE(r.output.find("usage: cobuild"), std::string::npos) << commands[i];
    EXPECT_NE(r.output.find(mentions[i]), std::string::npos) << commands[i];
  }
}

TEST_F(Cli, VersionIsOneLineWithTheProjectVersion) {
  const Result r = run_cobuild("--version");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(count_lines(r.output), 1) << r.output;
  // "cobuild 0.1.0", "cobuild 0.1.0+gc3c8773-dirty" or a tag's describe: no std::regex (GCC 12's
  // -Wmaybe-uninitialized under ASan).
  const std::string prefix = "cobuild ";
  ASSERT_EQ(r.output.rfind(prefix, 0), 0u) << r.output;
  const std::string version = r.output.substr(prefix.size(), r.output.size() - prefix.size() - 1);
  int dots = 0;
  std::size_t i = 0;
  for (; i < version.size() &&
         (std::isdigit(static_cast<unsigned char>(version[i])) || version[i] == '.');
       ++i)
    dots += version[i] == '.' ? 1 : 0;
  EXPECT_EQ(dots, 2) << version;
  EXPECT_EQ(version.find_first_of(" \t"), std::string::npos) << version;
  EXPECT_NE(run_cobuild("--help").output.find("--version"), std::string::npos);
}

TEST_F(Cli, HelpDocumentsTheInvariantChecksAndStrict) {
  const Result run = run_cobuild("run --help");
  EXPECT_NE(run.output.find("--strict"), std::string::npos) << run.output;
  const Result sweep = run_cobuild("sweep --help");
  EXPECT_NE(sweep.output.find("--strict"), std::string::npos) << sweep.output;
  EXPECT_NE(sweep.output.find("violations.csv"), std::string::npos) << sweep.output;
  EXPECT_NE(sweep.output.find("two_leaders"), std::string::npos) << sweep.output;
  EXPECT_NE(run_cobuild("--help").output.find("3 --strict"), std::string::npos);
}

TEST_F(Cli, NoCommandOrAnUnknownOneIsAUsageError) {
  EXPECT_EQ(run_cobuild("").code, 2);
  expect_usage_error("frobnicate", "unknown command 'frobnicate'");
}

TEST_F(Cli, RunRejectsBadFlagsAndValues) {
  expect_usage_error("run s.toml --loss 1.5", "--loss: expected a probability in [0, 1]");
  expect_usage_error("run s.toml --loss abc", "--loss");
  expect_usage_error("run s.toml --failures -1", "--failures: expected a whole number");
  expect_usage_error("run s.toml --seed x", "--seed");
  expect_usage_error("run s.toml --fail-step", "--fail-step: expected a value");
  expect_usage_error("run s.toml --backend ode", "--backend: expected kinematic or box2d");
  expect_usage_error("run s.toml --bogus", "unknown flag '--bogus'");
  expect_usage_error("run", "missing SCENE");
}

TEST_F(Cli, SweepRejectsBadRangesAndCounts) {
  expect_usage_error("sweep s.toml --out d --loss 0:1", "--loss: expected START:STOP:STEP");
  expect_usage_error("sweep s.toml --out d --loss 0:1:0", "--loss: expected a positive STEP");
  expect_usage_error("sweep s.toml --out d --failures 0,x", "--failures");
  expect_usage_error("sweep s.toml --out d --jobs 0", "--jobs");
  expect_usage_error("sweep s.toml --out d --videos-of some", "--videos-of");
  expect_usage_error("sweep s.toml", "--out");
}

TEST_F(Cli, OutOfRangeAndHugeCountsAreRejectedNotWrapped) {
  expect_usage_error("run s.toml --max-steps 0", "--max-steps: expected a whole number in [1,");
  expect_usage_error("run s.toml --max-steps 99999999999", "--max-steps");
  expect_usage_error("run s.toml --seed 18446744073709551616", "--seed");
  expect_usage_error("sweep s.toml --out d --runs -1", "--runs: expected a whole number in [1,");
  expect_usage_error("sweep s.toml --out d --runs 99999999999", "--runs");
  expect_usage_error("sweep s.toml --out d --jobs 100000", "--jobs");
  expect_usage_error("sweep s.toml --out d --loss 1:0:0.1", "--loss: expected START <= STOP");
  expect_usage_error("sweep s.toml --out d --loss 0:1:1e-12", "--loss: at most");
  expect_usage_error("sweep s.toml --out", "--out: expected a value");
  expect_usage_error("sweep --out d", "missing SCENE");
}

const std::string kScene = std::string(COBUILD_SOURCE_DIR) + "/scenes/construction.toml";

TEST_F(Cli, MoreFailuresThanRobotsIsRejected) {
  expect_usage_error("run " + kScene + " --failures 20", "--failures: expected at most 9");
  expect_usage_error("sweep " + kScene + " --out d --failures 0,20",
                     "--failures: expected at most");
}

// Bug found in review: the second value silently replaced the first.
TEST_F(Cli, AFlagGivenTwiceIsRejectedNotSilentlyOverridden) {
  expect_usage_error("run s.toml --loss 0.1 --loss 0.2", "--loss: expected once, given twice");
  expect_usage_error("sweep s.toml --out d --runs 1 --runs 2", "--runs: expected once");
}

// Bug found in review: a crash scheduled after the last step never happened, so the run was
// silently one without failures.
TEST_F(Cli, ACrashAfterTheLastStepIsRejected) {
  expect_usage_error("run " + kScene + " --failures 1 --fail-step 500",
                     "--fail-step: expected a step within the run's 200 steps");
  // The flag given is blamed, with the scene's crash step and where it is set.
  expect_usage_error(
      "run " + kScene + " --failures 1 --max-steps 10",
      "--max-steps: expected at least the crash step 25 (faults.fail_step, " + kScene + ":");
  expect_usage_error("sweep " + kScene + " --out d --failures 0,1 --fail-step 300", "--fail-step");
  // Without failures the fail step is irrelevant and a short run is fine.
  EXPECT_EQ(run_cobuild("run " + kScene + " --failures 0 --max-steps 10 --json").code, 0);
}

TEST_F(Cli, AMissingSceneFileIsOneErrorLineNotACrash) {
  const Result r = run_cobuild("run /nonexistent/scene.toml");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_EQ(count_lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/scene.toml"), std::string::npos) << r.output;
}

TEST_F(Cli, ABadCodecOrVideoPathIsOneErrorLine) {
  const std::string scene = std::string(COBUILD_SOURCE_DIR) + "/scenes/small.toml";
  // No video folder can be made where a file stands.
  const std::string file = scratch("cobuild_cli_not_a_dir");
  std::FILE* blocker = std::fopen(file.c_str(), "w");
  ASSERT_NE(blocker, nullptr);
  std::fclose(blocker);
  // A bad codec is a bad flag value (2), a folder that cannot be made a bad output (1).
  for (const auto& [flags, code] : std::vector<std::pair<std::string, int>>{
           {"--video /tmp/cobuild-cli-codec.mp4 --codec zz", 2},
           {"--video " + file + "/dir/run.mp4", 1}}) {
    const Result r = run_cobuild("run " + scene + " --max-steps 2 " + flags);
    EXPECT_EQ(r.code, code) << flags << "\n" << r.output;
    EXPECT_EQ(count_lines(r.output), 1) << flags << "\n" << r.output;
    EXPECT_EQ(r.output.find("recording: recording:"), std::string::npos) << r.output;
  }
}

TEST_F(Cli, RunPrintsOneJsonObjectAndWritesTheTrace) {
  const std::string scene = COBUILD_SOURCE_DIR "/scenes/small.toml";
  const std::string trace = scratch("cobuild_cli_trace.txt");
  const Result r = run_cobuild("run " + scene +
                               " --json --loss 0.2 --seed 3 --check-invariants --trace " + trace);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(count_lines(r.output), 1) << r.output;
  EXPECT_EQ(r.output.front(), '{');
  for (const char* key :
       {"\"completed\":", "\"steps\":", "\"active_time\":", "\"messages\":", "\"feasible\":",
        "\"failed_leader\":", "\"step_duration_s\":", "\"trace_hash\":", "\"violations\":[]"}) {
    EXPECT_NE(r.output.find(key), std::string::npos) << key;
  }
  FILE* file = std::fopen(trace.c_str(), "r");
  ASSERT_NE(file, nullptr);
  char line[512];
  int count = 0;
  while (std::fgets(line, sizeof line, file) != nullptr)
    ++count;
  std::fclose(file);
  EXPECT_GT(count, 0);
  std::remove(trace.c_str());
  // Same run, same hash: the readable summary names it too.
  const Result again = run_cobuild("run " + scene + " --loss 0.2 --seed 3");
  const std::size_t at = r.output.find("\"trace_hash\":\"") + 14;
  EXPECT_NE(again.output.find("trace hash   " + r.output.substr(at, 16)), std::string::npos)
      << again.output;
}

// A scene whose step budget is too short for its mission breaks bounded liveness at no loss.
std::string short_budget_scene() {
  const std::string path = scratch("cobuild_cli_short_budget.toml");
  std::FILE* in = std::fopen(COBUILD_SOURCE_DIR "/scenes/small.toml", "r");
  if (in == nullptr) return "";
  std::string text;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, in)) > 0)
    text.append(buffer, n);
  std::fclose(in);
  const std::size_t run = text.find("\n[run]");
  if (run == std::string::npos) return "";
  const std::size_t key = text.find("max_steps", run);
  const std::size_t end = text.find('\n', key);
  if (key == std::string::npos || end == std::string::npos) return "";
  text.replace(key, end - key, "max_steps = 3");
  std::FILE* out = std::fopen(path.c_str(), "w");
  if (out == nullptr) return "";
  std::fwrite(text.data(), 1, text.size(), out);
  std::fclose(out);
  return path;
}

TEST_F(Cli, StrictMakesAnInvariantViolationExitCode3) {
  const std::string scene = short_budget_scene();
  ASSERT_FALSE(scene.empty());
  Result r = run_cobuild("run " + scene + " --json --check-invariants");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("\"invariant\":\"liveness\""), std::string::npos) << r.output;
  r = run_cobuild("run " + scene + " --strict");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("liveness: no loss, no crash"), std::string::npos) << r.output;
  EXPECT_EQ(run_cobuild("run " + scene).code, 0);  // not checked without a flag

  const std::string dir = scratch("cobuild_cli_strict_sweep");
  r = run_cobuild("sweep " + scene + " --runs 2 --force --out " + dir);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("invariant violations 2 (liveness 2)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("seed 1, step 3 robots [] liveness"), std::string::npos) << r.output;
  std::FILE* csv = std::fopen((dir + "/violations.csv").c_str(), "r");
  ASSERT_NE(csv, nullptr);
  char line[1024];
  ASSERT_NE(std::fgets(line, sizeof line, csv), nullptr);
  EXPECT_STREQ(line, "backend,variant,loss,failures,seed,step,robots,invariant,detail\n");
  ASSERT_NE(std::fgets(line, sizeof line, csv), nullptr);
  EXPECT_EQ(std::string(line).rfind("kinematic,robust,0,0,1,3,,liveness,\"no loss", 0), 0u) << line;
  std::fclose(csv);
  EXPECT_EQ(run_cobuild("sweep " + scene + " --runs 2 --strict --force --out " + dir).code, 3);
  expect_usage_error("sweep " + scene + " --runs 2 --strict --no-invariants --out " + dir,
                     "--strict");
  std::remove(scene.c_str());
}

// Every output lands where it is asked, missing folders created, and the summary (and --json)
// names each file written.
TEST_F(Cli, RunCreatesOutputFoldersAndNamesEveryFileWritten) {
  const std::string scene = COBUILD_SOURCE_DIR "/scenes/small.toml";
  const std::filesystem::path dir = scratch("cobuild_cli_outputs");
  std::filesystem::remove_all(dir);
  const std::string video = (dir / "v" / "run.mp4").string();
  const std::string frames = (dir / "f" / "frames").string();
  const std::string trace = (dir / "t" / "run.trace").string();
  const std::string log = (dir / "l" / "run.csv").string();
  const std::string timeline = (dir / "v" / "run.timeline.png").string();
  const std::string outputs = " --max-steps 6 --width 320 --height 200 --video " + video +
                              " --frames " + frames + " --trace " + trace + " --log " + log;
  const Result r = run_cobuild("run " + scene + outputs);
  ASSERT_EQ(r.code, 0) << r.output;
  for (const std::string& path : {video, frames, trace, log, timeline}) {
    EXPECT_TRUE(std::filesystem::exists(path)) << path;
    EXPECT_NE(r.output.find(path), std::string::npos) << path << " not in\n" << r.output;
  }
  EXPECT_NE(r.output.find("  written      video    " + video), std::string::npos) << r.output;
  std::ifstream csv(log);
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("step,time_s,robot,alive,x_m,y_m,theta_rad,role,", 0), 0u) << header;

  const Result json = run_cobuild("run " + scene + " --json --max-steps 6 --log " + log);
  ASSERT_EQ(json.code, 0) << json.output;
  EXPECT_NE(json.output.find("\"files\":{\"log\":\"" + log + "\"}"), std::string::npos)
      << json.output;
  std::filesystem::remove_all(dir);
}

TEST_F(Cli, ALogOrTraceThatCannotBeWrittenIsOneErrorLine) {
  const std::string scene = COBUILD_SOURCE_DIR "/scenes/small.toml";
  const std::string file = scratch("cobuild_cli_log_blocker");
  std::FILE* blocker = std::fopen(file.c_str(), "w");
  ASSERT_NE(blocker, nullptr);
  std::fclose(blocker);
  for (const std::string flag : {"--log", "--trace"}) {
    const std::string path = file + "/sub/out.txt";
    const Result r = run_cobuild("run " + scene + " --max-steps 2 " + flag + " " + path);
    EXPECT_EQ(r.code, 1) << flag << "\n" << r.output;
    EXPECT_EQ(count_lines(r.output), 1) << flag << "\n" << r.output;
    EXPECT_NE(r.output.find(flag), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(file), std::string::npos) << r.output;
  }
}

}  // namespace

namespace {

class CliGenerate : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::getenv("COBUILD_BIN") == nullptr) GTEST_SKIP() << "COBUILD_BIN not set";
  }
};

TEST_F(CliGenerate, WritesASceneThatRunsOnBothBackends) {
  const Result help = run_cobuild("generate --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.output.find("--mix F,A,B"), std::string::npos) << help.output;
  EXPECT_NE(run_cobuild("--help").output.find("cobuild generate"), std::string::npos);
  const std::string path = scratch("generated.toml");
  const Result wrote =
      run_cobuild("generate --robots 12 --blocks 1,2,1 --obstacles 2 --seed 3 --out " + path);
  EXPECT_EQ(wrote.code, 0) << wrote.output;
  EXPECT_NE(wrote.output.find("wrote " + path + ": 12 robots"), std::string::npos) << wrote.output;
  for (const char* backend : {"kinematic", "box2d"}) {
    const Result run = run_cobuild("run " + path + " --backend " + backend + " --max-steps 4");
    EXPECT_EQ(run.code, 0) << run.output;
  }
  // Without --out the scene goes to the standard output, the same text.
  const Result printed = run_cobuild("generate --robots 12 --blocks 1,2,1 --obstacles 2 --seed 3");
  std::ifstream file(path);
  const std::string written((std::istreambuf_iterator<char>(file)), {});
  EXPECT_EQ(printed.output, written);
  std::filesystem::remove(path);
}

TEST_F(CliGenerate, BadFlagsNameTheFlag) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"generate --robots 0", "--robots: expected a whole number in [1, 1024]"},
      {"generate --robots 1025", "--robots"},
      {"generate --mix 1,2", "--mix: expected three non-negative shares F,A,B"},
      {"generate --mix 1,-2,3", "--mix"},
      {"generate --mix 0,0,0", "--mix: expected a share above 0"},
      {"generate --robots 10 --mix 10,0,0", "--mix: the C blocks need 3 robots with prod_ac"},
      {"generate --blocks 1,x,1", "--blocks: expected three whole numbers A,B,C"},
      {"generate --blocks 0,0,0", "--blocks: expected 1..4096 blocks in all"},
      {"generate --blocks 1,2,1,", "--blocks"},
      {"generate --sites 0", "--sites"},
      {"generate --blocks 1,1,0 --sites 3", "--sites: expected at most one site per block"},
      {"generate --arena 10", "--arena: expected WIDTHxHEIGHT"},
      {"generate --arena 2000x10", "--arena"},
      {"generate --arena 100x4", "--arena: a height of 4.000 m is too low"},
      {"generate --arena 12x8", "--arena: 12.000 m x 8.000 m is too narrow"},
      {"generate --obstacles -1", "--obstacles"},
      {"generate --range 0", "--range: expected a range in m in [0.01, 1000000]"},
      {"generate --range 1e7", "--range"},
      {"generate --seed -3", "--seed"},
      {"generate --name 'a b'", "--name: expected 1-64 letters"},
      {"generate --out scene.txt", "--out: expected a file name ending in .toml"},
      {"generate --robots 5 --robots 6", "--robots: expected once"},
      {"generate --frob", "unknown argument '--frob'"},
  };
  for (const auto& [args, names] : cases)
    expect_usage_error(args, names);
}

}  // namespace
