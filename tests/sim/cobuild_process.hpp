#pragma once
// Runs the cobuild executable the tests were given (COBUILD_BIN) with a shell command line and
// collects its exit code and output (stdout and stderr together).
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace cobuild::test {

struct ProcessResult {
  int code = -1;
  std::string output;  // stdout and stderr
};

inline bool have_cobuild_bin() {
  return std::getenv("COBUILD_BIN") != nullptr;
}

inline ProcessResult run_cobuild(const std::string& args) {
  ProcessResult result;
  const std::string command = std::string(std::getenv("COBUILD_BIN")) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0)
    result.output.append(buffer, n);
  const int status = pclose(pipe);
  result.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

}  // namespace cobuild::test
