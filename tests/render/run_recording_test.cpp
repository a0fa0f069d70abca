// Recording real runs: it never changes the run (same trace hash with and without the recorder),
// on both backends; frames come at the requested simulated rate and are byte-identical when the
// same run is recorded twice. DISPLAY unset.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "cobuild/render/video.hpp"
#include "cobuild/sim/recording.hpp"
#include "cobuild/sim/run.hpp"
#include "cobuild/sim/scene.hpp"
#include "render/scratch_dir.hpp"

namespace cobuild::sim {
namespace {

using test::ScratchDir;

namespace fs = std::filesystem;

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class RunRecordingTest : public ::testing::TestWithParam<BackendKind> {
 protected:
  void SetUp() override { unsetenv("DISPLAY"); }
};

TEST_P(RunRecordingTest, RecordingDoesNotChangeTheTraceHash) {
  const Scene scene = load_scene(COBUILD_SOURCE_DIR "/scenes/small.toml");
  RunConfig config = default_config(scene);
  config.backend = GetParam();
  config.loss = 0.3;
  config.failures = 1;
  config.fail_step = 10;
  config.seed = 11;
  config.max_steps = 30;

  const RunMetrics plain = run_mission(scene, config);

  const ScratchDir dir(std::string(backend_name(GetParam())));
  RecordOptions options;
  options.video_path = (dir / "run.mp4").string();
  options.frames_dir = (dir / "frames").string();
  options.width = 320;
  options.height = 200;
  options.frames_per_sim_second = 2.0;
  const auto recorder = make_recorder(options);
  const RunMetrics recorded = run_mission(scene, config, recorder.get());

  EXPECT_EQ(recorded.trace_hash, plain.trace_hash);
  EXPECT_EQ(recorded.steps, plain.steps);
  EXPECT_EQ(recorded.completed, plain.completed);
  EXPECT_EQ(recorded.messages, plain.messages);
  EXPECT_EQ(recorded.task_completed_step, plain.task_completed_step);

  // One frame per half simulated second, from t = 0 to the last step's end.
  const double end_time = recorded.steps * scene.world.params.step_duration;
  const int expected_frames = static_cast<int>(end_time * 2.0 + 1e-6) + 1;
  cv::VideoCapture capture(options.video_path, cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  int frames = 0;
  for (cv::Mat frame; capture.read(frame); ++frames)
    ASSERT_EQ(frame.size(), cv::Size(320, 200));
  EXPECT_EQ(frames, expected_frames);
  EXPECT_TRUE(fs::exists(render::frame_png_path(options.frames_dir, expected_frames - 1)));
  EXPECT_FALSE(fs::exists(render::frame_png_path(options.frames_dir, expected_frames)));
  EXPECT_TRUE(fs::exists(dir / "run.timeline.png"));

  // The same run recorded again gives the same PNG bytes, frame for frame.
  RecordOptions again = options;
  again.video_path.clear();
  again.frames_dir = (dir / "frames_again").string();
  const auto second = make_recorder(again);
  EXPECT_EQ(run_mission(scene, config, second.get()).trace_hash, plain.trace_hash);
  for (int i = 0; i < expected_frames; ++i) {
    ASSERT_EQ(bytes_of(render::frame_png_path(options.frames_dir, i)),
              bytes_of(render::frame_png_path(again.frames_dir, i)))
        << "frame " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, RunRecordingTest,
                         ::testing::Values(BackendKind::kinematic, BackendKind::box2d),
                         [](const auto& info) { return std::string(backend_name(info.param)); });

}  // namespace
}  // namespace cobuild::sim
