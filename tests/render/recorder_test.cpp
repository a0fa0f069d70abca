// The recording observer driven by hand with synthetic steps: video frame count and size,
// sub-step sampling vs interpolation, crashes, identical PNGs, the timeline. DISPLAY unset.
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "cobuild/render/frame.hpp"
#include "cobuild/render/palette.hpp"
#include "cobuild/render/timeline.hpp"
#include "cobuild/render/video.hpp"
#include "cobuild/sim/recording.hpp"
#include "render/scratch_dir.hpp"
#include "synthetic_world.hpp"

namespace cobuild::sim {
namespace {

using test::ScratchDir;

namespace fs = std::filesystem;
using render::palette::kCrash;

constexpr int kSteps = 4;
constexpr coord::TaskId kPushedTask = 1;

// Robot 0 stands at (3, 4) and leads task 1; robot 1 drives right at 0.5 m/s as its member;
// robot 2 auctions task 2 and crashes at step 2. With sub-steps, robot 1's mid-step samples lift
// it to y = 2.5, something interpolation alone would never show.
Scene recorder_scene() {
  Scene scene = render_test::small_scene(3, 3);
  scene.world.robots[0].start = {3.0, 4.0, 0.0};
  scene.world.robots[1].start = {1.0, 2.0, 0.0};
  scene.world.robots[2].start = {7.0, 1.5, 0.0};
  return scene;
}

physics::WorldSnapshot snapshot_at(const Scene& scene, double time, bool mid_step_bump) {
  physics::WorldSnapshot snapshot = render_test::initial_snapshot(scene.world);
  snapshot.time = time;
  snapshot.robots[1].pose.x = 1.0 + 0.5 * time;
  if (mid_step_bump) snapshot.robots[1].pose.y = 2.5;
  snapshot.robots[2].alive = time < 1.0 + 1e-9;  // crashes in step 2, which starts at t = 1
  return snapshot;
}

void drive(const RecordOptions& options, bool substeps) {
  const Scene scene = recorder_scene();
  RunConfig config;
  config.max_steps = kSteps;
  config.loss = 0.2;
  config.failures = 1;
  config.seed = 7;
  auto recorder = make_recorder(options);
  recorder->on_start(scene, config, snapshot_at(scene, 0.0, false));

  std::vector<coord::AgentState> agents(3);
  for (auto& agent : agents)
    agent.tasks.resize(scene.mission.tasks.size());
  agents[0].role = coord::Role::leader;
  agents[0].role_task = kPushedTask;
  agents[0].executing = kPushedTask;
  agents[0].leader = 0;
  agents[0].coalition = {0, 1};
  agents[1].role = coord::Role::member;
  agents[1].role_task = kPushedTask;
  agents[1].executing = kPushedTask;
  agents[1].leader = 0;
  agents[2].role = coord::Role::auctioneer;
  agents[2].role_task = 2;
  for (auto& agent : agents)
    agent.tasks[kPushedTask].status = coord::TaskStatus::under_execution;

  RunMetrics metrics;
  metrics.task_completed_step.assign(scene.mission.tasks.size(), -1);
  metrics.task_completed_step[0] = 2;
  coord::Message sync;
  sync.type = coord::MessageType::sync;
  sync.sender = 0;
  sync.task = kPushedTask;
  const std::vector<coord::Message> carried = {sync};
  for (int step = 1; step <= kSteps; ++step) {
    const double time = step;
    if (substeps) {
      physics::SubstepSink* sink = recorder->substep_sink();
      ASSERT_NE(sink, nullptr);
      ASSERT_DOUBLE_EQ(sink->sample_period(), 1.0 / options.frames_per_sim_second);
      for (double t = time - 1.0 + sink->sample_period(); t < time - 1e-9;
           t += sink->sample_period()) {
        sink->on_substep(snapshot_at(scene, t, true));
      }
    }
    const physics::WorldSnapshot end = snapshot_at(scene, time, false);
    bool alive[3] = {true, true, step < 2};
    std::array<bool, 6> done{};
    done[0] = step >= 2;
    // Robot 2 loses the leader's message while alive; dead robots receive nothing.
    std::vector<Reception> receptions = {{0, 1, true}};
    if (step < 2) receptions.push_back({0, 2, false});
    metrics.messages += 3;
    metrics.delivered += 1;
    metrics.lost += 1;
    StepView view;
    view.step = step;
    view.time = time;
    view.world = &end;
    view.agents = agents;
    view.alive = alive;
    view.receptions = receptions;
    view.delivered_messages = carried;
    view.truth_done = done;
    view.metrics = &metrics;
    recorder->on_step(view);
  }
  metrics.steps = kSteps;
  recorder->on_end(metrics);
}

cv::Point pixel(const render::FrameLayout& layout, double x, double y) {
  const cv::Point2d p = layout.to_pixel(x, y);
  return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
}

bool near(const cv::Vec3b& p, const cv::Scalar& colour, int tolerance) {
  for (int c = 0; c < 3; ++c) {
    if (std::abs(p[c] - static_cast<int>(colour[c])) > tolerance) return false;
  }
  return true;
}

std::string bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class RecorderTest : public ::testing::Test {
 protected:
  void SetUp() override { unsetenv("DISPLAY"); }
};

TEST_F(RecorderTest, VideoHasOneFramePerSampleTimeAtTheRequestedSize) {
  const ScratchDir dir("recorder_video");
  RecordOptions options;
  options.video_path = (dir / "run.mp4").string();
  options.width = 640;
  options.height = 360;
  options.frames_per_sim_second = 2.0;
  drive(options, true);

  cv::VideoCapture capture(options.video_path, cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  std::vector<cv::Mat> frames;
  for (cv::Mat frame; capture.read(frame);)
    frames.push_back(frame.clone());
  // t = 0, 0.5, ..., 4.0 s
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(kSteps * 2 + 1));
  for (const auto& frame : frames)
    EXPECT_EQ(frame.size(), cv::Size(640, 360));

  const Scene scene = recorder_scene();
  const render::FrameLayout layout = render::frame_layout(scene.world, cv::Size(640, 360));
  const cv::Mat& last = frames.back();
  // The standing leader keeps its role colour at its position, through the lossy codec.
  EXPECT_TRUE(near(last.at<cv::Vec3b>(pixel(layout, 3.0, 4.0)), render::palette::kRobotLeader, 40))
      << last.at<cv::Vec3b>(pixel(layout, 3.0, 4.0));
  // The crashed robot shows the crash red at its position.
  const cv::Point crashed = pixel(layout, 7.0, 1.5);
  int red = 0;
  for (int dy = -3; dy <= 3; ++dy) {
    for (int dx = -3; dx <= 3; ++dx) {
      const cv::Vec3b p = last.at<cv::Vec3b>(crashed + cv::Point(dx, dy));
      red += p[2] > 150 && p[2] > p[1] + 80 && p[2] > p[0] + 80 ? 1 : 0;
    }
  }
  EXPECT_GT(red, 4) << "red X at the crashed robot";
  // Before its crash the same robot is an orange auctioneer.
  EXPECT_TRUE(near(frames[1].at<cv::Vec3b>(crashed + cv::Point(-4, 4)),
                   render::palette::kRobotAuctioneer, 50));

  // The timeline is written beside the video.
  EXPECT_TRUE(fs::exists(dir / "run.timeline.png"));
}

TEST_F(RecorderTest, ForcedMpeg4CodecWritesTheSameFrameCount) {
  const ScratchDir dir("recorder_mp4v");
  RecordOptions options;
  options.video_path = (dir / "run.mp4").string();
  options.width = 320;
  options.height = 200;
  options.codec = "mp4v";
  drive(options, false);
  cv::VideoCapture capture(options.video_path, cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  const int fourcc = static_cast<int>(capture.get(cv::CAP_PROP_FOURCC));
  EXPECT_EQ(fourcc, cv::VideoWriter::fourcc('m', 'p', '4', 'v'));
  int frames = 0;
  for (cv::Mat frame; capture.read(frame);)
    ++frames;
  EXPECT_EQ(frames, kSteps * 2 + 1);
}

TEST_F(RecorderTest, MissingOutputFoldersAreCreated) {
  const ScratchDir dir("recorder_folders");
  RecordOptions options;
  options.video_path = (dir / "v" / "deeper" / "run.mp4").string();
  options.timeline_path = (dir / "t" / "timeline.png").string();
  options.frames_dir = (dir / "f" / "frames").string();
  options.width = 320;
  options.height = 200;
  drive(options, false);
  EXPECT_GT(fs::file_size(options.video_path), 0u);
  EXPECT_FALSE(cv::imread(options.timeline_path).empty());
  EXPECT_FALSE(cv::imread(render::frame_png_path(options.frames_dir, 0)).empty());
}

TEST_F(RecorderTest, FramesComeFromSubstepSamplesOrInterpolateBetweenSteps) {
  const Scene scene = recorder_scene();
  const render::FrameLayout layout = render::frame_layout(scene.world, cv::Size(640, 360));
  for (const bool substeps : {true, false}) {
    const ScratchDir dir(substeps ? "with_substeps" : "without_substeps");
    RecordOptions options;
    options.frames_dir = (dir / "frames").string();
    options.width = 640;
    options.height = 360;
    drive(options, substeps);
    // Frame 1 is t = 0.5 s: robot 1 at x = 1.25 m, lifted to y = 2.5 m only by the sub-step.
    const cv::Mat frame = cv::imread(render::frame_png_path(options.frames_dir, 1));
    ASSERT_FALSE(frame.empty());
    const cv::Vec3b lifted = frame.at<cv::Vec3b>(pixel(layout, 1.25, 2.5));
    const cv::Vec3b level = frame.at<cv::Vec3b>(pixel(layout, 1.25, 2.0));
    const cv::Scalar& m = render::palette::kRobotMember;
    const cv::Vec3b member(static_cast<uchar>(m[0]), static_cast<uchar>(m[1]),
                           static_cast<uchar>(m[2]));
    EXPECT_EQ(lifted == member, substeps) << "substeps " << substeps;
    EXPECT_EQ(level == member, !substeps) << "substeps " << substeps;
    EXPECT_TRUE(fs::exists(render::frame_png_path(options.frames_dir, kSteps * 2)));
    EXPECT_FALSE(fs::exists(render::frame_png_path(options.frames_dir, kSteps * 2 + 1)));
    EXPECT_TRUE(fs::exists(fs::path(options.frames_dir) / "timeline.png"));
  }
}

TEST_F(RecorderTest, SameRunGivesByteIdenticalPngFrames) {
  const ScratchDir first("recorder_identical_first");
  const ScratchDir second("recorder_identical_second");
  std::vector<fs::path> dirs;
  for (const ScratchDir* dir_ptr : {&first, &second}) {
    const ScratchDir& dir = *dir_ptr;
    RecordOptions options;
    options.frames_dir = (dir / "frames").string();
    options.width = 640;
    options.height = 360;
    drive(options, true);
    dirs.push_back(options.frames_dir);
  }
  for (int i = 0; i <= kSteps * 2; ++i) {
    const std::string a = bytes_of(render::frame_png_path(dirs[0].string(), i));
    const std::string b = bytes_of(render::frame_png_path(dirs[1].string(), i));
    ASSERT_FALSE(a.empty());
    EXPECT_EQ(a, b) << "frame " << i;
  }
  EXPECT_EQ(bytes_of(dirs[0] / "timeline.png"), bytes_of(dirs[1] / "timeline.png"));
}

TEST_F(RecorderTest, TimelineHasOneRowPerRobotWithTaskRoleAndCrashSpans) {
  const ScratchDir dir("recorder_timeline");
  RecordOptions options;
  options.timeline_path = (dir / "who_did_what.png").string();
  options.width = 960;
  options.height = 540;
  drive(options, false);
  const cv::Mat timeline = cv::imread(options.timeline_path);
  ASSERT_FALSE(timeline.empty());

  const Scene scene = recorder_scene();
  render::TimelineInput expected;
  expected.max_steps = kSteps;
  for (const auto& task : scene.mission.tasks)
    expected.task_names.push_back(task.name);
  for (const auto& robot : scene.world.robots)
    expected.robots.push_back(robot.caps);
  const render::TimelineLayout layout = render::timeline_layout(expected, options.width);
  EXPECT_EQ(timeline.size(), layout.size);
  EXPECT_EQ(layout.plot.height, 3 * layout.row_height);

  auto at = [&](const cv::Rect& band, int step) {
    const int x = (layout.step_x(step) + layout.step_x(step + 1)) / 2;
    return timeline.at<cv::Vec3b>(band.y + band.height / 2, x);
  };
  auto bgr = [](const cv::Scalar& s) {
    return cv::Vec3b(static_cast<uchar>(s[0]), static_cast<uchar>(s[1]), static_cast<uchar>(s[2]));
  };
  EXPECT_EQ(at(layout.task_band(0), 3), bgr(render::palette::task_colour(kPushedTask)));
  EXPECT_EQ(at(layout.role_band(0), 3), bgr(render::palette::kRobotLeader));
  EXPECT_EQ(at(layout.role_band(1), 3), bgr(render::palette::kRobotMember));
  EXPECT_EQ(at(layout.role_band(2), 1), bgr(render::palette::kRobotAuctioneer));
  EXPECT_EQ(at(layout.task_band(2), 1), bgr(render::palette::kTimelineRow));
  EXPECT_EQ(at(layout.role_band(2), 4), bgr(render::palette::kTimelineDead));
  // The crash is marked with the red X where the dead span starts.
  const cv::Rect row2 = layout.row(2);
  int red = 0;
  for (int y = row2.y; y < row2.y + row2.height; ++y) {
    for (int x = layout.step_x(2) - 8; x <= layout.step_x(2) + 8; ++x) {
      red += timeline.at<cv::Vec3b>(y, x) == bgr(kCrash) ? 1 : 0;
    }
  }
  EXPECT_GT(red, 10);
}

TEST_F(RecorderTest, BadOptionsFailWithAClearMessage) {
  RecordOptions options;
  const ScratchDir dir("recorder_bad");
  options.frames_dir = (dir / "frames").string();
  options.width = 101;
  EXPECT_THROW(make_recorder(options), std::runtime_error);
  options.width = 640;
  options.frames_per_sim_second = 0.0;
  EXPECT_THROW(make_recorder(options), std::runtime_error);
  options.frames_per_sim_second = 2.0;
  options.playback_speed = -1.0;
  EXPECT_THROW(make_recorder(options), std::runtime_error);
  options.playback_speed = 0.0;
  options.codec = "h264x";
  EXPECT_THROW(make_recorder(options), std::runtime_error);
  options.codec.clear();
  // A folder that cannot be made: a file stands where it would go.
  std::ofstream(dir / "file").put('x');
  options.video_path = (dir / "file" / "run.mp4").string();
  try {
    make_recorder(options);
    FAIL() << "accepted a video below a file";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(options.video_path), std::string::npos)
        << error.what();
  }
  EXPECT_FALSE(recording_requested(RecordOptions{}));
}

}  // namespace
}  // namespace cobuild::sim
