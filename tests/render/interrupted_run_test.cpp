// A recording `cobuild run` (COBUILD_BIN) interrupted by SIGINT or SIGTERM stops after the step in
// progress and finishes its outputs: the MP4 has its index and decodes to frames, the trace is
// whole (written by a rename), and the exit code is the shell's 130 or 143.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include "render/scratch_dir.hpp"
#include "support/command.hpp"

extern char** environ;

namespace cobuild {
namespace {

namespace fs = std::filesystem;
using test::ScratchDir;

// A box2d run that cannot complete (every message lost) and would go on for minutes.
pid_t start_long_recording(const ScratchDir& dir) {
  const std::string bin = test::cobuild_binary();
  const std::string scene = COBUILD_SOURCE_DIR "/scenes/construction.toml";
  const std::string video = (dir / "run.mp4").string();
  const std::string trace = (dir / "trace.txt").string();
  const std::string out = (dir / "out.txt").string();
  std::vector<std::string> args = {bin,       "run", scene,         "--backend", "box2d",
                                   "--loss",  "1",   "--max-steps", "100000",    "--quiet",
                                   "--video", video, "--trace",     trace};
  std::vector<char*> argv;
  for (std::string& a : args)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, bin.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return error == 0 ? pid : -1;
}

// Waits until the video has frames on disk (the run is well under way), at most a minute.
bool wait_for_frames(const fs::path& video) {
  for (int i = 0; i < 600; ++i) {
    std::error_code ec;
    if (fs::exists(video, ec) && fs::file_size(video, ec) > 64 * 1024) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

void expect_finished_outputs_after(int signal_number, int exit_code) {
  if (test::cobuild_binary().empty()) GTEST_SKIP() << "COBUILD_BIN not set";
  const ScratchDir dir("interrupted_" + std::to_string(signal_number));
  const pid_t pid = start_long_recording(dir);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(wait_for_frames(dir / "run.mp4"));
  ASSERT_EQ(kill(pid, signal_number), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  std::ifstream out(dir / "out.txt");
  const std::string printed((std::istreambuf_iterator<char>(out)),
                            std::istreambuf_iterator<char>());
  ASSERT_TRUE(WIFEXITED(status)) << printed;
  EXPECT_EQ(WEXITSTATUS(status), exit_code) << printed;
  EXPECT_NE(printed.find("INTERRUPTED after"), std::string::npos) << printed;

  cv::VideoCapture capture((dir / "run.mp4").string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  EXPECT_GT(capture.get(cv::CAP_PROP_FRAME_COUNT), 0.0);  // from the index (moov atom)
  int frames = 0;
  cv::Mat frame;
  while (capture.read(frame) && frames < 1000)
    ++frames;
  EXPECT_GT(frames, 0);
  EXPECT_FALSE(fs::exists(dir / "trace.txt.tmp"));
  std::ifstream trace(dir / "trace.txt");
  std::string line, last;
  while (std::getline(trace, line))
    last = line;
  EXPECT_FALSE(last.empty());
}

TEST(InterruptedRun, SigintFinishesTheVideoAndExits130) {
  expect_finished_outputs_after(SIGINT, 130);
}

TEST(InterruptedRun, SigtermFinishesTheVideoAndExits143) {
  expect_finished_outputs_after(SIGTERM, 143);
}

}  // namespace
}  // namespace cobuild
