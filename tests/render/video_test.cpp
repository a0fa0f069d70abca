// Video files and PNG dumps, decoded back with OpenCV, with DISPLAY unset.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "cobuild/render/frame.hpp"
#include "cobuild/render/palette.hpp"
#include "cobuild/render/video.hpp"
#include "render/scratch_dir.hpp"
#include "synthetic_world.hpp"

namespace cobuild::render {
namespace {

using test::ScratchDir;

namespace fs = std::filesystem;

class VideoTest : public ::testing::Test {
 protected:
  void SetUp() override { unsetenv("DISPLAY"); }
};

TEST_F(VideoTest, WrittenVideoDecodesToTheFramesAndSizeAsked) {
  const ScratchDir dir("render_video");
  const physics::WorldModel world = render_test::small_world(4, 3);
  const coord::Mission mission = render_test::small_mission(world);
  FrameInput input = render_test::busy_frame(world, mission);
  DrawOptions options;
  options.size = cv::Size(640, 360);
  FrameRenderer renderer(options);
  const std::string path = (dir / "clip.mp4").string();
  constexpr int kFrames = 7;
  {
    VideoFile video(path, options.size, 10.0);
    EXPECT_TRUE(video.codec() == "avc1" || video.codec() == "mp4v") << video.codec();
    for (int i = 0; i < kFrames; ++i) {
      input.snapshot.robots[0].pose = {1.0 + 0.3 * i, 3.0, 0.0};  // clear of the others
      video.write(renderer.draw(input));
    }
    EXPECT_EQ(video.frames_written(), kFrames);
  }
  cv::VideoCapture capture(path, cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  int frames = 0;
  cv::Mat frame;
  cv::Mat last;
  while (capture.read(frame)) {
    EXPECT_EQ(frame.size(), options.size);
    last = frame.clone();
    ++frames;
  }
  EXPECT_EQ(frames, kFrames);
  // Lossy, but a robot's body centre keeps its role colour.
  const FrameLayout layout = frame_layout(world, options.size);
  const cv::Point2d at = layout.to_pixel(1.0 + 0.3 * (kFrames - 1), 3.0);
  const cv::Vec3b decoded = last.at<cv::Vec3b>(
      cv::Point(static_cast<int>(std::lround(at.x)), static_cast<int>(std::lround(at.y))));
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(decoded[c], palette::role_colour(input.robots[0].role)[c], 40) << c;
  }
}

TEST_F(VideoTest, WrongFrameSizeAndUnwritablePathFailClearly) {
  const ScratchDir dir("render_video_errors");
  VideoFile video((dir / "ok.mp4").string(), cv::Size(320, 240), 5.0);
  EXPECT_THROW(video.write(cv::Mat(200, 320, CV_8UC3)), std::runtime_error);
  EXPECT_THROW(video.write(cv::Mat(240, 320, CV_8UC1)), std::runtime_error);
  video.write(cv::Mat(240, 320, CV_8UC3, cv::Scalar(10, 20, 30)));
  EXPECT_EQ(video.frames_written(), 1);

  const std::string missing = (dir / "no_such_dir" / "clip.mp4").string();
  try {
    VideoFile bad(missing, cv::Size(320, 240), 5.0);
    FAIL() << "opened a video in a missing directory";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(missing), std::string::npos) << error.what();
  }
  EXPECT_THROW(VideoFile((dir / "odd.mp4").string(), cv::Size(321, 240), 5.0), std::runtime_error);
}

TEST_F(VideoTest, PngDumpsUseZeroPaddedNamesAndRoundTrip) {
  const ScratchDir scratch("render_png");
  const fs::path dir = scratch / "frames";
  prepare_frames_dir(dir.string());
  EXPECT_EQ(fs::path(frame_png_path(dir.string(), 42)).filename(), "frame_000042.png");
  const cv::Mat image(50, 80, CV_8UC3, cv::Scalar(1, 2, 3));
  write_png(frame_png_path(dir.string(), 0), image);
  const cv::Mat back = cv::imread(frame_png_path(dir.string(), 0), cv::IMREAD_COLOR);
  ASSERT_EQ(back.size(), image.size());
  EXPECT_EQ(cv::countNonZero(cv::Mat(back != image).reshape(1)), 0);
  EXPECT_THROW(write_png((dir / "missing" / "x.png").string(), image), std::runtime_error);
}

}  // namespace
}  // namespace cobuild::render
