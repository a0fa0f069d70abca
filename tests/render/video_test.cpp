// Video files and PNG dumps, decoded back with OpenCV, with DISPLAY unset.
#include <sys/resource.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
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

std::vector<cv::Mat> decode(const std::string& path) {
  std::vector<cv::Mat> frames;
  cv::VideoCapture capture(path, cv::CAP_FFMPEG);
  if (!capture.isOpened()) return frames;
  for (cv::Mat frame; capture.read(frame);)
    frames.push_back(frame.clone());
  return frames;
}

int decoded_fourcc(const std::string& path) {
  cv::VideoCapture capture(path, cv::CAP_FFMPEG);
  return capture.isOpened() ? static_cast<int>(capture.get(cv::CAP_PROP_FOURCC)) : 0;
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Frame i: dark background, a white 40x40 square at x = 20 + 40 * i, and four blocks of the
// palette's robot colours, so order and colour can both be read back.
cv::Mat numbered_frame(cv::Size size, int i) {
  cv::Mat frame(size, CV_8UC3, cv::Scalar(40, 40, 40));
  cv::rectangle(frame, cv::Rect(20 + 40 * i, 20, 40, 40), cv::Scalar(255, 255, 255), cv::FILLED);
  const cv::Scalar colours[] = {palette::kRobotIdle, palette::kRobotAuctioneer,
                                palette::kRobotLeader, palette::kRobotMember};
  for (int c = 0; c < 4; ++c) {
    cv::rectangle(frame, cv::Rect(20 + 60 * c, 100, 40, 40), colours[c], cv::FILLED);
  }
  cv::putText(frame, "frame " + std::to_string(i), cv::Point(20, 200), cv::FONT_HERSHEY_SIMPLEX,
              0.8, cv::Scalar(230, 230, 230), 2, cv::LINE_AA);
  return frame;
}

// The index of the frame whose white square is lit, or -1.
int square_index(const cv::Mat& frame, int count) {
  for (int i = 0; i < count; ++i) {
    const cv::Vec3b p = frame.at<cv::Vec3b>(40, 40 + 40 * i);
    if (p[0] > 200 && p[1] > 200 && p[2] > 200) return i;
  }
  return -1;
}

bool message_names(const std::runtime_error& error, const std::string& path) {
  return std::string(error.what()).find(path) != std::string::npos;
}

TEST_F(VideoTest, H264FileDecodesToTheFramesSizeAndColoursAsked) {
  const ScratchDir dir("render_video_h264");
  const cv::Size size(480, 272);
  const std::string path = (dir / "clip.mp4").string();
  constexpr int kFrames = 9;
  VideoFile video(path, size, 12.0);
  ASSERT_EQ(video.codec(), "avc1");  // libx264 is there on Debian 12: the fallback is not taken
  for (int i = 0; i < kFrames; ++i)
    video.write(numbered_frame(size, i));
  video.close();
  EXPECT_EQ(video.frames_written(), kFrames);

  EXPECT_EQ(decoded_fourcc(path), cv::VideoWriter::fourcc('a', 'v', 'c', '1'));
  const std::vector<cv::Mat> frames = decode(path);
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(kFrames));
  const cv::Scalar colours[] = {palette::kRobotIdle, palette::kRobotAuctioneer,
                                palette::kRobotLeader, palette::kRobotMember};
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_EQ(frames[i].size(), size);
    EXPECT_EQ(square_index(frames[i], kFrames), i) << "frame " << i << " out of order or lost";
    // Close to the source frame, and each colour block keeps its colour.
    EXPECT_GT(cv::PSNR(frames[i], numbered_frame(size, i)), 30.0) << i;
    for (int c = 0; c < 4; ++c) {
      const cv::Vec3b p = frames[i].at<cv::Vec3b>(120, 40 + 60 * c);
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(p[k], colours[c][k], 12) << "frame " << i << " colour " << c;
    }
  }
}

TEST_F(VideoTest, CloseEncodesEveryQueuedFrameInOrder) {
  const ScratchDir dir("render_video_close");
  const cv::Size size(480, 272);
  for (const bool background : {true, false}) {
    VideoSettings settings;
    settings.background = background;
    settings.queue_frames = 2;  // the writer blocks behind the encoder
    const std::string path = (dir / (background ? "bg.mp4" : "fg.mp4")).string();
    constexpr int kFrames = 10;
    VideoFile video(path, size, 24.0, {"avc1"}, settings);
    for (int i = 0; i < kFrames; ++i)
      video.write(numbered_frame(size, i));
    video.close();  // the file is complete now, with the VideoFile still alive
    video.close();  // a second close does nothing
    EXPECT_THROW(video.write(numbered_frame(size, 0)), std::runtime_error);
    const std::vector<cv::Mat> frames = decode(path);
    ASSERT_EQ(frames.size(), static_cast<std::size_t>(kFrames)) << "background " << background;
    for (int i = 0; i < kFrames; ++i)
      EXPECT_EQ(square_index(frames[i], kFrames), i) << "background " << background;
  }
}

TEST_F(VideoTest, SameFramesGiveTheSameBytesInTheBackgroundOrNot) {
  const ScratchDir dir("render_video_bytes");
  const cv::Size size(320, 240);
  std::vector<std::string> files;
  for (const bool background : {true, true, false}) {
    VideoSettings settings;
    settings.background = background;
    const std::string path = (dir / ("clip" + std::to_string(files.size()) + ".mp4")).string();
    {
      VideoFile video(path, size, 10.0, {"avc1"}, settings);
      for (int i = 0; i < 6; ++i)
        video.write(numbered_frame(size, i));
    }
    files.push_back(file_bytes(path));
  }
  ASSERT_GT(files[0].size(), 1000u);
  EXPECT_TRUE(files[0] == files[1]) << "two background runs differ";
  EXPECT_TRUE(files[0] == files[2]) << "background and foreground differ";
}

TEST_F(VideoTest, SlicedX264ThreadsGiveTheSameBytesOnEveryRunAndTheFramesInOrder) {
  const ScratchDir dir("render_video_sliced");
  const cv::Size size(320, 240);
  constexpr int kFrames = 6;
  std::vector<std::string> files;
  for (int run = 0; run < 2; ++run) {
    VideoSettings settings;
    settings.threads = 2;
    settings.sliced_threads = true;
    const std::string path = (dir / ("clip" + std::to_string(run) + ".mp4")).string();
    {
      VideoFile video(path, size, 10.0, {"avc1"}, settings);
      for (int i = 0; i < kFrames; ++i)
        video.write(numbered_frame(size, i));
    }
    files.push_back(file_bytes(path));
    const std::vector<cv::Mat> frames = decode(path);
    ASSERT_EQ(frames.size(), static_cast<std::size_t>(kFrames));
    for (int i = 0; i < kFrames; ++i)
      EXPECT_EQ(square_index(frames[static_cast<std::size_t>(i)], kFrames), i);
  }
  ASSERT_GT(files[0].size(), 1000u);
  EXPECT_TRUE(files[0] == files[1]) << "two runs with sliced threads differ";
}

TEST_F(VideoTest, OpenFailuresNameTheFileAndFallBackToMpeg4) {
  const ScratchDir dir("render_video_open");
  // The path is a directory: no codec can create the file.
  const std::string taken = (dir / "taken.mp4").string();
  fs::create_directories(taken);
  for (const auto& codecs :
       {std::vector<std::string>{"avc1"}, std::vector<std::string>{"avc1", "mp4v"}}) {
    try {
      VideoFile bad(taken, cv::Size(320, 240), 5.0, codecs);
      FAIL() << "opened a directory as a video";
    } catch (const std::runtime_error& error) {
      EXPECT_TRUE(message_names(error, taken)) << error.what();
      EXPECT_NE(std::string(error.what()).find("avc1"), std::string::npos) << error.what();
    }
  }
  // An x264 preset that does not exist: avc1 fails and names why; with mp4v behind it, mp4v.
  VideoSettings settings;
  settings.preset = "warpspeed";
  const std::string path = (dir / "clip.mp4").string();
  try {
    VideoFile bad(path, cv::Size(320, 240), 5.0, {"avc1"}, settings);
    FAIL() << "opened libx264 with an unknown preset";
  } catch (const std::runtime_error& error) {
    EXPECT_TRUE(message_names(error, path)) << error.what();
    EXPECT_NE(std::string(error.what()).find("warpspeed"), std::string::npos) << error.what();
  }
  {
    VideoFile fallback(path, cv::Size(320, 240), 5.0, {"avc1", "mp4v"}, settings);
    EXPECT_EQ(fallback.codec(), "mp4v");
    fallback.write(numbered_frame(cv::Size(320, 240), 0));
  }
  EXPECT_EQ(decoded_fourcc(path), cv::VideoWriter::fourcc('m', 'p', '4', 'v'));
  EXPECT_EQ(decode(path).size(), 1u);
}

// Files may grow to `bytes` at most while it lives (a full disk or quota): writes past it fail
// with EFBIG instead of raising SIGXFSZ.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit = saved_;
    limit.rlim_cur = bytes;
    active_ = setrlimit(RLIMIT_FSIZE, &limit) == 0;
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, old_handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;
  bool active() const { return active_; }

 private:
  rlimit saved_{};
  void (*old_handler_)(int) = SIG_DFL;
  bool active_ = false;
};

// The file cannot grow past 256 KiB: writing fails in mid-video.
TEST_F(VideoTest, WriteFailureSurfacesOnWriteOrCloseNamingTheFile) {
  const ScratchDir dir("render_video_full");
  const cv::Size size(640, 360);
  cv::Mat noise(size, CV_8UC3);
  cv::randu(noise, 0, 256);  // hundreds of KiB per compressed frame
  for (const bool background : {true, false}) {
    VideoSettings settings;
    settings.background = background;
    settings.queue_frames = 2;
    const std::string path = (dir / (background ? "bg.mp4" : "fg.mp4")).string();
    std::string message;
    int accepted = 0;
    const FileSizeLimit limit(256 * 1024);
    ASSERT_TRUE(limit.active());
    {
      VideoFile video(path, size, 24.0, {"avc1"}, settings);
      try {
        for (int i = 0; i < 20; ++i) {
          video.write(noise);
          ++accepted;
        }
        video.close();
      } catch (const std::runtime_error& error) {
        message = error.what();
      }
      ASSERT_FALSE(message.empty())
          << "no error past the file size limit, background " << background;
      EXPECT_NE(message.find(path), std::string::npos) << message;
      // The failure stays: every later call reports it again.
      EXPECT_THROW(video.write(noise), std::runtime_error);
      EXPECT_THROW(video.close(), std::runtime_error);
      EXPECT_EQ(video.frames_written(), accepted);
    }  // and the destructor does not throw
    if (!background) {
      EXPECT_LT(accepted, 20) << "the foreground write itself fails";
    }
  }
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
