// The real executable on a bad scene file: one clear line naming file, line and field on stderr,
// and a non-zero exit, never a crash (DESIGN.md "Bad input").
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace {

using ::testing::HasSubstr;

std::string cobuild_binary() {
  if (const char* bin = std::getenv("COBUILD_BIN")) return bin;
  return std::string(COBUILD_BINARY_DIR) + "/src/cobuild";
}

struct Outcome {
  bool exited = false;  // false: killed by a signal (a crash)
  int code = 0;
  std::string err;
};

Outcome run_cobuild_on(const std::string& scene_path, const std::string& name) {
  const std::string err_path = testing::TempDir() + "cobuild_scene_cli_" + name + ".err";
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on a "literal" + std::string&& chain.
  std::string command(1, '\'');
  command += cobuild_binary();
  command += "' run '";
  command += scene_path;
  command += "' >/dev/null 2>'";
  command += err_path;
  command += '\'';
  const int status = std::system(command.c_str());
  Outcome outcome;
  outcome.exited = status != -1 && WIFEXITED(status);
  outcome.code = outcome.exited ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_path);
  std::ostringstream text;
  text << err.rdbuf();
  outcome.err = text.str();
  return outcome;
}

void expect_one_clear_line(const Outcome& outcome, const std::string& location,
                           const std::string& fragment) {
  EXPECT_TRUE(outcome.exited) << "cobuild crashed: " << outcome.err;
  EXPECT_NE(outcome.code, 0);
  EXPECT_NE(outcome.code, 127) << "shell could not run " << cobuild_binary();
  ASSERT_FALSE(outcome.err.empty());
  EXPECT_EQ(outcome.err.back(), '\n');
  EXPECT_EQ(outcome.err.find('\n'), outcome.err.size() - 1) << "one line: " << outcome.err;
  EXPECT_THAT(outcome.err, HasSubstr(location));
  EXPECT_THAT(outcome.err, HasSubstr(fragment));
}

TEST(SceneCli, DependencyCycleInAFileGivesOneLineAndNonZeroExit) {
  const std::string path = std::string(COBUILD_SOURCE_DIR) + "/tests/sim/data/cycle.toml";
  expect_one_clear_line(run_cobuild_on(path, "cycle"),
                        path + ":40: task[1].hard[0]: ", "dependency cycle task 0 -> 1 -> 0");
}

TEST(SceneCli, UnknownKeyInAFileGivesOneLineAndNonZeroExit) {
  const std::string path = std::string(COBUILD_SOURCE_DIR) + "/tests/sim/data/unknown_key.toml";
  expect_one_clear_line(run_cobuild_on(path, "unknown_key"),
                        path + ":34: task[0].robts: ", "unknown key 'robts'");
}

TEST(SceneCli, MalformedFileGivesOneLineAndNonZeroExit) {
  const std::string path = testing::TempDir() + "cobuild_scene_cli_malformed.toml";
  {
    std::ofstream file(path);
    file << "name = \"malformed\"\n\n[arena\nwidth = 8.0\n";
  }
  expect_one_clear_line(run_cobuild_on(path, "malformed"), path + ":3: toml: ", "malformed TOML");
}

TEST(SceneCli, MissingFileGivesOneLineAndNonZeroExit) {
  const std::string path = testing::TempDir() + "cobuild_scene_cli_no_such_scene.toml";
  expect_one_clear_line(run_cobuild_on(path, "missing"), path + ": ", "cannot open the scene file");
}

}  // namespace
