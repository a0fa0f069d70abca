#pragma once
// What the benchmarks read from the environment: the scenes to run and a cap on a mission's
// steps, so large teams stay affordable.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace cobuild::bench {

// The ':'-separated paths in `variable`; `defaults` when it is unset or empty.
inline std::vector<std::string> env_paths(const char* variable, std::vector<std::string> defaults) {
  std::vector<std::string> paths;
  const char* env = std::getenv(variable);
  std::stringstream list(env != nullptr ? env : "");
  for (std::string path; std::getline(list, path, ':');) {
    if (!path.empty()) paths.push_back(path);
  }
  return paths.empty() ? defaults : paths;
}

// `steps`, or at most the (positive) number in `variable` when it is set.
inline int env_step_cap(const char* variable, int steps) {
  if (const char* cap = std::getenv(variable)) return std::min(steps, std::max(1, std::atoi(cap)));
  return steps;
}

// The file name of `path`, without its folders.
inline std::string file_name(const std::string& path) {
  return path.substr(path.find_last_of('/') + 1);
}

// Runs the benchmarks registered so far with Google Benchmark's own flags. Benches that load
// scenes register them in main, once every translation unit's statics exist (the scene loader's
// field tables among them), not during static initialisation.
inline int run_registered_benchmarks(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace cobuild::bench
