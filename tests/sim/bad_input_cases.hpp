#pragma once
// The bad inputs of bad_input_catalogue_test.cpp: each a scene (small.toml edited, generated, or
// a file under tests/sim/data/bad/) and a command line, with the exit code and the text its one
// error line must hold.
#include <functional>
#include <string>
#include <vector>

namespace cobuild::test {

struct BadInput {
  std::string name;
  std::string old_text;  // replaced in small.toml by new_text; empty: new_text is appended
  std::string new_text;
  std::string args = "run {scene}";  // {scene}: the case's scene file, {dir}: a fresh folder
  int exit_code = 1;
  std::string message;    // what the one line must contain
  std::string located;    // the line must start FILE:LINE of this text in the scene; empty: no line
  std::string data_file;  // tests/sim/data/bad/NAME instead of an edit
  std::function<std::string()> generate;  // the whole scene text instead of an edit
  bool no_scene = false;                  // args name their own scene
};

inline std::string repeated(const std::string& text, int times) {
  std::string out;
  for (int i = 0; i < times; ++i)
    out += text;
  return out;
}

// A scene edit: `old_text` of small.toml becomes `new_text`; the error is located at `located`,
// else at `new_text`'s first line.
inline BadInput edit(std::string name, std::string old_text, std::string new_text,
                     std::string message, std::string located = "") {
  BadInput c;
  c.name = std::move(name);
  c.old_text = std::move(old_text);
  c.located = located.empty() ? new_text.substr(0, new_text.find('\n')) : located;
  c.new_text = std::move(new_text);
  c.message = std::move(message);
  return c;
}

// Text appended to small.toml; the error is located at `located`.
inline BadInput append(std::string name, std::string text, std::string located, std::string message,
                       std::string args = "run {scene}", int exit_code = 1) {
  BadInput c;
  c.name = std::move(name);
  c.new_text = std::move(text);
  c.located = std::move(located);
  c.message = std::move(message);
  c.args = std::move(args);
  c.exit_code = exit_code;
  return c;
}

// small.toml as it is, run with bad flags: exit code 2 unless said.
inline BadInput flags(std::string name, std::string args, std::string message, int exit_code = 2) {
  BadInput c;
  c.name = std::move(name);
  c.args = std::move(args);
  c.message = std::move(message);
  c.exit_code = exit_code;
  return c;
}

std::vector<BadInput> scene_text_inputs();
std::vector<BadInput> physical_range_inputs();
std::vector<BadInput> flag_inputs();

inline std::vector<BadInput> bad_inputs() {
  std::vector<BadInput> all;
  for (auto part : {scene_text_inputs(), physical_range_inputs(), flag_inputs()})
    all.insert(all.end(), part.begin(), part.end());
  return all;
}

}  // namespace cobuild::test
