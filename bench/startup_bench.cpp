// Start-up of the cobuild binary (issue 19, item 8): wall time from spawning it to its exit, for
// `cobuild --help` and a kinematic `cobuild run scenes/construction.toml` without recording.
// Target: <= 25 ms median each. One iteration is one spawn, so with --benchmark_repetitions=N
// the median aggregate is the median of N start-ups. Binaries: COBUILD_BIN (default: this build's)
// and, when set, COBUILD_BASELINE_BIN (e.g. a build from before the change), measured in the same
// run. Run via bench/startup.sh, which writes bench/results/startup.md.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace {

// Runs `argv` with stdout and stderr to /dev/null and waits for it; false when it fails.
bool spawn_and_wait(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& arg : argv)
    args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return false;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return false;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

void BM_Startup(benchmark::State& state, std::vector<std::string> argv) {
  for (auto _ : state) {
    if (!spawn_and_wait(argv)) {
      state.SkipWithError(("exits non-zero or cannot start: " + argv[0]).c_str());
      break;
    }
  }
}

void register_binary(const std::string& label, const std::string& binary) {
  const std::string scene = COBUILD_SOURCE_DIR "/scenes/construction.toml";
  const std::vector<std::vector<std::string>> commands = {
      {binary, "--help"}, {binary, "run", scene, "--backend", "kinematic"}};
  const char* names[] = {"help", "run_kinematic"};
  for (std::size_t i = 0; i < commands.size(); ++i) {
    benchmark::RegisterBenchmark(("startup/" + label + "/" + names[i]).c_str(), BM_Startup,
                                 commands[i])
        ->Iterations(1)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const char* binary = std::getenv("COBUILD_BIN");
  register_binary("current", binary != nullptr && *binary != '\0' ? binary : COBUILD_BIN_DEFAULT);
  if (const char* baseline = std::getenv("COBUILD_BASELINE_BIN");
      baseline != nullptr && *baseline != '\0') {
    register_binary("baseline", baseline);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
