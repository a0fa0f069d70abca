#pragma once
// Runs a command through the shell and captures what it printed (stdout and stderr together) and
// its exit code: the tests that drive the cobuild executable (COBUILD_BIN) go through this.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace cobuild::test {

struct CommandResult {
  int code = -1;       // the exit code; -1 when it could not run or died by a signal
  std::string output;  // stdout and stderr
};

inline CommandResult shell(const std::string& command) {
  CommandResult result;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0)
    result.output.append(buffer, n);
  const int status = pclose(pipe);
  result.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

// The cobuild executable under test ($COBUILD_BIN), or "" when it is not set.
inline std::string cobuild_binary() {
  const char* bin = std::getenv("COBUILD_BIN");
  return bin != nullptr ? bin : "";
}

// `cobuild ARGS` (ARGS as a shell would split them); code -1 when COBUILD_BIN is not set.
inline CommandResult run_cobuild(const std::string& args) {
  const std::string bin = cobuild_binary();
  if (bin.empty()) return {};
  return shell(bin + " " + args);
}

inline int count_lines(const std::string& text) {
  int count = 0;
  for (char c : text)
    count += c == '\n' ? 1 : 0;
  return count;
}

}  // namespace cobuild::test
