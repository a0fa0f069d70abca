#pragma once
// Shared by the scene tests: a small valid scene to break, and an error matcher.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <initializer_list>
#include <string>
#include <string_view>

#include "cobuild/sim/scene.hpp"

namespace cobuild::sim::scene_test {

// Three robots, a find and a push of one B block needing two robots.
inline const std::string kValidScene = R"(name = "test"

[arena]
width = 8.0
height = 6.0

[[obstacle]]
center = [0.15, 3.0]
half_extent = [0.15, 1.0]

[site]
area = { center = [0.9, 3.0], half_extent = [0.6, 0.8] }

[[site.slot]]
position = [0.8, 3.0]

[[robot_kind]]
name = "pioneer"
max_wheel_force = 25.0

[block_kind.B]
mass = 15.0
robots_needed = 2

[[object]]
id = 0
kind = "B"
region = { center = [6.0, 3.0], half_extent = [0.5, 0.5] }
slot = 0

[[robot]]
id = 0
kind = "pioneer"
capabilities = ["blob_finder", "sonar", "prod_b"]
start = [3.0, 2.0, 0.0]

[[robot]]
id = 1
kind = "pioneer"
capabilities = ["blob_finder", "sonar", "prod_b"]
start = [3.0, 3.0, 0.0]

[[robot]]
id = 2
kind = "pioneer"
capabilities = ["blob_finder", "sonar"]
start = [3.0, 4.0, 0.0]

[[task]]
id = 0
name = "find-B"
kind = "find"
object = 0
capabilities = ["blob_finder", "sonar"]

[[task]]
id = 1
name = "push-B"
kind = "push"
object = 0
hard = [0]
capabilities = ["blob_finder", "sonar", "prod_b"]
robots = 2

[radio]
loss = 0.1

[faults]
failures = 1
fail_step = 25

[run]
max_steps = 50
)";

// `text` with the first occurrence of `from` replaced by `to` (which must exist).
inline std::string replaced(std::string text, std::string_view from, std::string_view to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the scene text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// 1-based line of the `occurrence`-th (0-based) line containing `needle`.
inline int line_containing(const std::string& text, std::string_view needle, int occurrence = 0) {
  int line = 1;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto end = std::min(text.find('\n', start), text.size());
    if (std::string_view(text).substr(start, end - start).find(needle) != std::string_view::npos) {
      if (occurrence-- == 0) return line;
    }
    start = end + 1;
    ++line;
  }
  ADD_FAILURE() << "'" << needle << "' not in the scene text";
  return -1;
}

// Parses `text` as `file` and expects one SceneError at `line` naming `field`, whose message
// holds every fragment.
inline void expect_scene_error(const std::string& text, int line, const std::string& field,
                               std::initializer_list<std::string_view> fragments,
                               const std::string& file = "bad.toml") {
  try {
    (void)parse_scene(text, file);
    ADD_FAILURE() << "the scene loaded; expected an error at line " << line << " in " << field;
  } catch (const SceneError& error) {
    const std::string what = error.what();
    EXPECT_EQ(error.file(), file) << what;
    EXPECT_EQ(error.line(), line) << what;
    EXPECT_EQ(error.field(), field) << what;
    EXPECT_THAT(what,
                ::testing::StartsWith(file + ":" + std::to_string(line) + ": " + field + ": "));
    for (const auto fragment : fragments) {
      EXPECT_THAT(what, ::testing::HasSubstr(std::string(fragment)));
    }
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
  }
}

// For each {"KEY = VALUE", fragment}: the scene `with(line)` gives (the line added to `table`)
// fails at that line, naming `table.KEY`, with the fragment in its message.
template <typename With>
void expect_bad_lines(With with, const std::string& table,
                      std::initializer_list<std::pair<std::string, std::string>> cases) {
  for (const auto& [line, fragment] : cases) {
    const std::string text = with(line);
    expect_scene_error(text, line_containing(text, line),
                       table + "." + line.substr(0, line.find(' ')), {fragment});
  }
}

}  // namespace cobuild::sim::scene_test
