// The cobuild binary (COBUILD_BIN) starts without OpenCV, FFmpeg or libpng: recording loads the
// recorder module on demand, and a missing module fails only a run that records, clearly.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "render/scratch_dir.hpp"
#include "support/command.hpp"

namespace cobuild {
namespace {

using test::ScratchDir;
using Result = test::CommandResult;
using test::shell;
const auto binary = test::cobuild_binary;

const std::string kScene = COBUILD_SOURCE_DIR "/scenes/small.toml";

TEST(RecorderModule, TheBinaryLinksNoRecordingLibrary) {
  if (binary().empty()) GTEST_SKIP() << "COBUILD_BIN not set";
  const Result ldd = shell("ldd " + binary());
  ASSERT_EQ(ldd.code, 0) << ldd.output;
  ASSERT_NE(ldd.output.find("libstdc++"), std::string::npos) << ldd.output;
  for (const char* heavy : {"libopencv", "libavcodec", "libavformat", "libswscale", "libpng",
                            "libgdal", "libgst", "libx264"}) {
    EXPECT_EQ(ldd.output.find(heavy), std::string::npos) << heavy << " in\n" << ldd.output;
  }
}

TEST(RecorderModule, WithoutTheModuleOnlyRecordingFailsAndNamesWhereItLooked) {
  if (binary().empty()) GTEST_SKIP() << "COBUILD_BIN not set";
  const ScratchDir dir("recorder_module_missing");
  const std::string missing = (dir / "nowhere" / "cobuild_recorder.so").string();
  const std::string env = "COBUILD_RECORDER_MODULE=" + missing + " ";
  const Result plain = shell(env + binary() + " run " + kScene + " --max-steps 5");
  EXPECT_EQ(plain.code, 0) << plain.output;
  const std::string video = (dir / "run.mp4").string();
  const Result recorded =
      shell(env + binary() + " run " + kScene + " --max-steps 5 --video " + video);
  EXPECT_EQ(recorded.code, 1) << recorded.output;
  EXPECT_NE(recorded.output.find("recorder module"), std::string::npos) << recorded.output;
  EXPECT_NE(recorded.output.find(missing), std::string::npos) << recorded.output;
  EXPECT_FALSE(std::filesystem::exists(video));
}

TEST(RecorderModule, TheBinaryRecordsThroughTheModuleIntoNewFolders) {
  if (binary().empty()) GTEST_SKIP() << "COBUILD_BIN not set";
  const ScratchDir dir("recorder_module_record");
  const std::string video = (dir / "v" / "run.mp4").string();
  const Result r = shell(binary() + " run " + kScene +
                         " --max-steps 5 --width 320 --height 200 --video " + video);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_GT(std::filesystem::file_size(video), 0u);
  EXPECT_TRUE(std::filesystem::exists(dir / "v" / "run.timeline.png"));
}

}  // namespace
}  // namespace cobuild
