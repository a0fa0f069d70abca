// The catalogue of bad inputs (issue 20, item 1), through the cobuild executable (COBUILD_BIN):
// every bad scene file, flag or output name gets exactly one line naming the file and line, the
// field or the flag, and what was expected, with exit code 1 (a bad scene or output) or 2 (a bad
// flag or value); never a crash, a hang or a silently different run. Inputs that must be accepted
// (a UTF-8 BOM, CRLF line ends, comments, reordered tables) give the plain scene's trace hash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "sim/bad_input_cases.hpp"
#include "support/command.hpp"

namespace cobuild::test {
namespace {

namespace fs = std::filesystem;

const std::string kSmall = COBUILD_SOURCE_DIR "/scenes/small.toml";
const std::string kData = COBUILD_SOURCE_DIR "/tests/sim/data";

std::string read_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream file(path, std::ios::binary);
  file << text;
}

// Line (from 1) where `needle` starts in `text`; 0 when absent.
int line_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  if (at == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

class BadInputCatalogue : public ::testing::Test {
 protected:
  void SetUp() override {
    if (cobuild_binary().empty()) GTEST_SKIP() << "COBUILD_BIN not set";
    // One folder per test: ctest runs them at once.
    dir_ = fs::path(COBUILD_BINARY_DIR) / "bad_input_catalogue" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    base_ = read_file(kSmall);
    ASSERT_FALSE(base_.empty());
  }

  // The case's scene file: the base scene edited, a generated text or a committed data file.
  std::string scene_of(const BadInput& c, std::string& text) const {
    if (!c.data_file.empty()) {
      const std::string path = kData + "/bad/" + c.data_file;
      text = read_file(path);
      return path;
    }
    if (c.generate) {
      text = c.generate();
    } else if (c.old_text.empty()) {
      text = base_ + c.new_text;
    } else {
      text = base_;
      const std::size_t at = text.find(c.old_text);
      EXPECT_NE(at, std::string::npos) << c.name << ": '" << c.old_text << "' not in small.toml";
      if (at != std::string::npos) text.replace(at, c.old_text.size(), c.new_text);
    }
    const fs::path path = dir_ / (c.name + ".toml");
    write_file(path, text);
    return path.string();
  }

  std::string hash_of_run(const std::string& scene, const std::string& flags = "") const {
    const CommandResult r = run_cobuild("run " + scene + " --quiet " + flags);
    EXPECT_EQ(r.code, 0) << scene << "\n" << r.output;
    const std::size_t at = r.output.find("trace hash");
    return at == std::string::npos ? "" : r.output.substr(at, r.output.find('\n', at) - at);
  }

  fs::path dir_;
  std::string base_;
};

TEST_F(BadInputCatalogue, HoldsAtLeastSixtyInputs) {
  EXPECT_GE(bad_inputs().size(), 60u);
}

TEST_F(BadInputCatalogue, EveryBadInputGetsOneClearLineAndItsExitCode) {
  for (const BadInput& c : bad_inputs()) {
    std::string text;
    const std::string scene = c.no_scene ? "" : scene_of(c, text);
    std::string args = replace_all(c.args, "{scene}", scene);
    args = replace_all(args, "{dir}", (dir_ / c.name).string());
    const CommandResult r = run_cobuild(args);
    const std::string where = c.name + ": cobuild " + args + "\n" + r.output;
    EXPECT_EQ(r.code, c.exit_code) << where;
    EXPECT_EQ(count_lines(r.output), 1) << where;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << where << "expected: " << c.message;
    if (!c.located.empty()) {
      // FILE:LINE: at the line of the text the case put in.
      const std::string prefix = scene + ":" + std::to_string(line_of(text, c.located)) + ": ";
      EXPECT_NE(r.output.find(prefix), std::string::npos) << where << "expected: " << prefix;
    }
  }
}

TEST_F(BadInputCatalogue, EquivalentSpellingsOfTheSceneGiveTheSameTrace) {
  const std::string plain = hash_of_run(kSmall);
  ASSERT_FALSE(plain.empty());
  std::vector<std::pair<std::string, std::string>> variants = {
      {"bom", "\xEF\xBB\xBF" + base_},
      {"crlf", replace_all(base_, "\n", "\r\n")},
      {"bom_crlf", "\xEF\xBB\xBF" + replace_all(base_, "\n", "\r\n")},
      {"comments", "# a comment first\n" + replace_all(base_, "\n[", "\n# before a table\n[")},
      {"utf8_comments", replace_all(base_, "# m\n", "# m (30 cm, 15\xC2\xB0, \xE2\x89\xA4 1 m)\n")},
      {"utf8_strings",
       replace_all(base_, "name = \"small\"", "name = \"klein \xC3\xBC 15\xC2\xB0\"")},
  };
  for (const auto& [name, text] : variants) {
    const fs::path path = dir_ / (name + ".toml");
    write_file(path, text);
    EXPECT_EQ(hash_of_run(path.string()), plain) << name;
  }
  // Tables, array elements and keys in another order (tests/sim/data/accept/reordered.toml).
  EXPECT_EQ(hash_of_run(kData + "/accept/reordered.toml"), plain);
  EXPECT_EQ(hash_of_run(kData + "/accept/reordered.toml", "--backend box2d"),
            hash_of_run(kSmall, "--backend box2d"));
}

TEST_F(BadInputCatalogue, AHugeHeadingIsItsRemainderAndRunsAtOnce) {
  // 1e9 rad used to spin the box2d sensors' angle wrapping 2 pi at a time.
  char remainder[64];
  std::snprintf(remainder, sizeof remainder, "%.17g", std::remainder(1e9, 2.0 * std::numbers::pi));
  const std::string from = "start = [3.0, 2.0, 0.0]";
  write_file(dir_ / "huge.toml", replace_all(base_, from, "start = [3.0, 2.0, 1e9]"));
  write_file(dir_ / "wrapped.toml",
             replace_all(base_, from, "start = [3.0, 2.0, " + std::string(remainder) + "]"));
  for (const char* backend : {"kinematic", "box2d"}) {
    const std::string flags = std::string("--backend ") + backend;
    EXPECT_EQ(hash_of_run((dir_ / "huge.toml").string(), flags),
              hash_of_run((dir_ / "wrapped.toml").string(), flags))
        << backend;
  }
}

}  // namespace
}  // namespace cobuild::test
