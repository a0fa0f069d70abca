// Frames drawn from synthetic plain data: what is at a robot's position, crashes, blocks, switches,
// determinism. Everything runs with DISPLAY unset.
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cobuild/render/frame.hpp"
#include "cobuild/render/palette.hpp"
#include "synthetic_world.hpp"

namespace cobuild::render {
namespace {

class FrameTest : public ::testing::Test {
 protected:
  void SetUp() override { unsetenv("DISPLAY"); }
};

cv::Vec3b bgr(const cv::Scalar& s) {
  return {static_cast<uchar>(s[0]), static_cast<uchar>(s[1]), static_cast<uchar>(s[2])};
}

cv::Point pixel(const FrameLayout& layout, double x, double y) {
  const cv::Point2d p = layout.to_pixel(x, y);
  return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
}

bool near(const cv::Vec3b& p, const cv::Scalar& colour, int tolerance) {
  for (int c = 0; c < 3; ++c) {
    if (std::abs(p[c] - static_cast<int>(colour[c])) > tolerance) return false;
  }
  return true;
}

// Pixels within `radius` of `at` (a square) within `tolerance` of `colour` in every channel.
int count_colour(const cv::Mat& image, cv::Point at, int radius, const cv::Scalar& colour,
                 int tolerance = 0) {
  int count = 0;
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      const cv::Point p = at + cv::Point(dx, dy);
      if (p.x < 0 || p.y < 0 || p.x >= image.cols || p.y >= image.rows) continue;
      if (near(image.at<cv::Vec3b>(p), colour, tolerance)) ++count;
    }
  }
  return count;
}

// Thin anti-aliased lines rarely hit a pixel centre: a pixel counts when it is nearer `colour`
// than `background`.
bool leans_to(const cv::Vec3b& p, const cv::Scalar& colour, const cv::Scalar& background) {
  double to_colour = 0.0, to_background = 0.0;
  for (int c = 0; c < 3; ++c) {
    to_colour += std::abs(p[c] - colour[c]);
    to_background += std::abs(p[c] - background[c]);
  }
  return to_colour < to_background;
}

int count_leaning(const cv::Mat& image, cv::Point at, int radius, const cv::Scalar& colour,
                  const cv::Scalar& background) {
  int count = 0;
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      const cv::Point p = at + cv::Point(dx, dy);
      if (p.x < 0 || p.y < 0 || p.x >= image.cols || p.y >= image.rows) continue;
      if (leans_to(image.at<cv::Vec3b>(p), colour, background)) ++count;
    }
  }
  return count;
}

struct Fixture {
  physics::WorldModel world = render_test::small_world(4, 3);
  coord::Mission mission = render_test::small_mission(world);
};

TEST_F(FrameTest, RobotIsDrawnInItsRoleColourAtItsPosition) {
  Fixture f;
  FrameInput input = render_test::busy_frame(f.world, f.mission);
  input.snapshot.robots[2].pose = {4.0, 3.0, 1.0};
  input.robots[2].role = coord::Role::leader;
  input.snapshot.robots[1].pose = {7.0, 2.0, -2.0};
  input.robots[1].role = coord::Role::auctioneer;
  DrawOptions options;
  const cv::Mat frame = draw_frame(input, options);
  ASSERT_EQ(frame.size(), options.size);
  ASSERT_EQ(frame.type(), CV_8UC3);
  const FrameLayout layout = frame_layout(f.world, options.size);
  // The body centre (a 5x5 patch) is filled with the role colour.
  EXPECT_EQ(count_colour(frame, pixel(layout, 4.0, 3.0), 2, palette::kRobotLeader), 25);
  EXPECT_EQ(count_colour(frame, pixel(layout, 7.0, 2.0), 2, palette::kRobotAuctioneer), 25);
  // And not elsewhere: the empty floor far from any robot keeps no leader colour.
  EXPECT_EQ(count_colour(frame, pixel(layout, 8.0, 7.5), 3, palette::kRobotLeader), 0);
}

TEST_F(FrameTest, CrashedRobotIsDrawnAsCrashedWithRedCrossOnDarkBody) {
  Fixture f;
  FrameInput input = render_test::busy_frame(f.world, f.mission);
  for (auto& view : input.robots)
    view.alive = true;
  for (auto& robot : input.snapshot.robots)
    robot.alive = true;
  input.snapshot.robots[1].pose = {6.0, 3.0, 0.0};
  input.robots[1].role = coord::Role::member;
  DrawOptions options;
  const FrameLayout layout = frame_layout(f.world, options.size);
  const cv::Point at = pixel(layout, 6.0, 3.0);
  const int radius_px = static_cast<int>(0.25 * layout.scale);

  const cv::Mat alive = draw_frame(input, options);
  EXPECT_EQ(count_colour(alive, at, radius_px, palette::kCrash), 0);

  input.robots[1].alive = false;
  input.snapshot.robots[1].alive = false;
  const cv::Mat crashed = draw_frame(input, options);
  EXPECT_EQ(crashed.at<cv::Vec3b>(at), bgr(palette::kCrash)) << "the X crosses the centre";
  EXPECT_GT(count_colour(crashed, at, radius_px, palette::kCrash), radius_px * 4);
  EXPECT_GT(count_colour(crashed, at, radius_px, palette::kRobotCrashedFill), radius_px * 4);
  EXPECT_EQ(count_colour(crashed, at, radius_px, palette::kRobotMember), 0);
}

TEST_F(FrameTest, BlocksShowTheirKindColourAndPlacedState) {
  Fixture f;
  FrameInput input = render_test::busy_frame(f.world, f.mission);
  input.snapshot.blocks[0].pose = {2.0, 6.0, 0.0};  // A, white
  input.snapshot.blocks[1].pose = {3.5, 6.0, 0.4};  // B, gray
  input.snapshot.blocks[2].pose = {5.0, 5.0, 0.0};  // C, black
  input.snapshot.blocks[0].placed = true;
  DrawOptions options;
  options.sonar = false;
  options.camera = false;
  options.messages = false;
  const cv::Mat frame = draw_frame(input, options);
  const FrameLayout layout = frame_layout(f.world, options.size);
  const double half = f.world.block_kinds[0].half_extent.x;
  // Off-centre inside the block so the label does not cover the probe.
  const double inset = half * 0.7;
  EXPECT_GT(count_colour(frame, pixel(layout, 2.0 - inset, 6.0 - inset), 1, palette::kBlockA), 0);
  EXPECT_GT(count_colour(frame, pixel(layout, 3.5, 6.0 - inset), 1, palette::kBlockB), 0);
  EXPECT_GT(count_colour(frame, pixel(layout, 5.0 - inset, 5.0 - inset), 1, palette::kBlockC), 0);
  // Placed: the green outline runs along the block's edge.
  EXPECT_GT(count_colour(frame, pixel(layout, 2.0 - half, 6.0), 2, palette::kPlaced), 0);
  EXPECT_EQ(count_colour(frame, pixel(layout, 5.0 - half, 5.0), 2, palette::kPlaced), 0);
}

TEST_F(FrameTest, ACustomBlockKindIsDrawnInItsColour) {
  Fixture f;
  physics::BlockKindSpec plank;
  plank.name = "plank";
  plank.half_extent = {0.2, 0.6};
  plank.color = {200, 40, 90};  // RGB
  plank.channel = 3;
  f.world.block_kinds.push_back(plank);
  f.world.objects[1].kind = 3;
  FrameInput input = render_test::busy_frame(f.world, f.mission);
  input.snapshot.blocks[1].pose = {3.5, 5.0, std::numbers::pi / 2};  // lying along x
  DrawOptions options;
  options.sonar = options.camera = options.messages = options.coalitions = false;
  const cv::Mat frame = draw_frame(input, options);
  const FrameLayout layout = frame_layout(f.world, options.size);
  const cv::Scalar colour{90, 40, 200};  // BGR
  // Turned a quarter: 1.2 m along x, 0.4 m along y; the label sits at the centre.
  EXPECT_GT(count_colour(frame, pixel(layout, 3.5 + 0.45, 5.0 + 0.1), 1, colour), 0);
  EXPECT_GT(count_colour(frame, pixel(layout, 3.5 - 0.45, 5.0 - 0.1), 1, colour), 0);
  EXPECT_EQ(count_colour(frame, pixel(layout, 3.5 + 0.1, 5.0 + 0.45), 1, colour), 0);
  // Its camera detections are marked in its colour too.
  EXPECT_EQ(palette::detection_colour(f.world, 3), colour);
  EXPECT_EQ(palette::detection_colour(f.world, physics::kRobotBlobChannel),
            palette::kDetectionRobot);
}

TEST_F(FrameTest, TurnedAndSecondSitesAreDrawn) {
  Fixture f;
  f.world.sites[0].angle = std::numbers::pi / 2;  // 5 m along x, 3 m along y
  physics::SiteSpec second;
  second.area = {{2.0, 2.5}, {0.8, 0.8}};
  f.world.sites.push_back(second);
  FrameInput input = render_test::busy_frame(f.world, f.mission);
  input.snapshot.blocks.clear();
  input.snapshot.robots.clear();
  input.robots.clear();
  DrawOptions options;
  options.sonar = options.camera = options.messages = options.coalitions = false;
  const cv::Mat frame = draw_frame(input, options);
  const FrameLayout layout = frame_layout(f.world, options.size);
  EXPECT_EQ(frame.at<cv::Vec3b>(pixel(layout, 7.8, 4.0)), bgr(palette::kSite)) << "turned";
  EXPECT_EQ(frame.at<cv::Vec3b>(pixel(layout, 10.0, 6.2)), bgr(palette::kFloor)) << "turned";
  EXPECT_EQ(frame.at<cv::Vec3b>(pixel(layout, 2.3, 2.2)), bgr(palette::kSite)) << "second";
}

TEST_F(FrameTest, SiteSlotsAndObstaclesAreDrawn) {
  Fixture f;
  FrameInput input = render_test::busy_frame(f.world, f.mission);
  input.snapshot.blocks.clear();
  DrawOptions options;
  options.sonar = options.camera = options.messages = options.coalitions = false;
  const cv::Mat frame = draw_frame(input, options);
  const FrameLayout layout = frame_layout(f.world, options.size);
  EXPECT_EQ(frame.at<cv::Vec3b>(pixel(layout, 6.0, 6.5)), bgr(palette::kObstacle));
  EXPECT_EQ(frame.at<cv::Vec3b>(pixel(layout, 10.0, 6.0)), bgr(palette::kSite));
  EXPECT_EQ(frame.at<cv::Vec3b>(pixel(layout, 0.5, 7.5)), bgr(palette::kFloor));
  // Each slot carries its order number in the slot colour.
  for (const auto& slot : f.world.sites[0].slots) {
    EXPECT_GT(count_leaning(frame, pixel(layout, slot.position.x, slot.position.y), 6,
                            palette::kSlot, palette::kSite),
              3);
  }
}

TEST_F(FrameTest, SonarAndCameraLayersAreSwitchable) {
  Fixture f;
  FrameInput input = render_test::busy_frame(f.world, f.mission);
  input.messages.clear();
  DrawOptions with;
  DrawOptions without = with;
  without.sonar = false;
  without.camera = false;
  const cv::Mat on = draw_frame(input, with);
  const cv::Mat off = draw_frame(input, without);
  const FrameLayout layout = frame_layout(f.world, with.size);
  // Robot 0's sonar cone below it tints the floor.
  const cv::Point below = pixel(layout, 1.0, 0.6);
  EXPECT_EQ(off.at<cv::Vec3b>(below), bgr(palette::kFloor));
  EXPECT_NE(on.at<cv::Vec3b>(below), bgr(palette::kFloor));
  // The camera wedges of the blob-finder robots appear only when switched on.
  int camera_on = 0, camera_off = 0;
  for (int y = 0; y < on.rows; ++y) {
    for (int x = 0; x < on.cols; ++x) {
      camera_on += near(on.at<cv::Vec3b>(y, x), palette::kCameraFovEdge, 30) ? 1 : 0;
      camera_off += near(off.at<cv::Vec3b>(y, x), palette::kCameraFovEdge, 30) ? 1 : 0;
    }
  }
  EXPECT_GT(camera_on, camera_off + 200);
}

// The camera is the capability named "blob_finder", wherever the mission declares it.
TEST_F(FrameTest, CameraWedgesAreDrawnForTheCapabilityNamedBlobFinder) {
  Fixture f;
  FrameInput input = render_test::busy_frame(f.world, f.mission);
  input.messages.clear();
  const auto wedge_pixels = [&](std::vector<std::string> names) {
    input.capability_names = std::move(names);
    const cv::Mat image = draw_frame(input, DrawOptions{});
    int count = 0;
    for (int y = 0; y < image.rows; ++y) {
      for (int x = 0; x < image.cols; ++x)
        count += near(image.at<cv::Vec3b>(y, x), palette::kCameraFovEdge, 30) ? 1 : 0;
    }
    return count;
  };
  // Robots 0 and 2 have capabilities 0, 1, 2; robots 1 and 3 have 1 and 3.
  const int paper = wedge_pixels({"blob_finder", "sonar", "prod_ac", "prod_b"});
  const int everyone = wedge_pixels({"gripper", "blob_finder", "prod_ac", "prod_b"});
  const int nobody = wedge_pixels({"gripper", "sonar", "prod_ac", "prod_b"});
  EXPECT_GT(paper, nobody + 200);
  EXPECT_GT(everyone, paper + 200);
}

TEST(CapabilityLetters, OneCharacterPerDeclaredNameThePapersFourWithTheirLetters) {
  const std::vector<std::string> paper = {"blob_finder", "sonar", "prod_ac", "prod_b"};
  using coord::Capability;
  EXPECT_EQ(capability_letters({Capability(0), Capability(1), Capability(2)}, paper), "BSa-");
  EXPECT_EQ(capability_letters({Capability(1), Capability(3)}, paper), "-S-b");
  const std::vector<std::string> named = {"gripper", "blob_finder", "laser"};
  EXPECT_EQ(capability_letters({Capability(0), Capability(1)}, named), "gB-");
  EXPECT_EQ(capability_letters({}, named), "---");
  std::vector<std::string> many;
  for (int i = 0; i < 100; ++i) {
    many.emplace_back("c");
    many.back() += std::to_string(i);
  }
  EXPECT_EQ(capability_letters({Capability(1), Capability(8), Capability(99)}, many), "-c------+2");
}

TEST_F(FrameTest, DeliveredAndLostMessagesAreToldApart) {
  Fixture f;
  FrameInput input = render_test::busy_frame(f.world, f.mission);
  input.messages = {{0, 1, coord::MessageType::bid, true}, {2, 3, coord::MessageType::bid, false}};
  input.snapshot.robots[0].pose = {1.0, 4.0, 0.0};
  input.snapshot.robots[1].pose = {5.0, 4.0, 0.0};
  input.snapshot.robots[2].pose = {1.0, 2.0, 0.0};
  input.snapshot.robots[3].pose = {5.0, 2.0, 0.0};
  for (auto& robot : input.snapshot.robots) {
    robot.sonar.clear();
    robot.blobs.clear();
  }
  input.robots[2].coalition.clear();
  DrawOptions options;
  const cv::Mat frame = draw_frame(input, options);
  const FrameLayout layout = frame_layout(f.world, options.size);
  int delivered = 0, lost = 0, lost_gaps = 0;
  for (double x = 2.2; x <= 4.0; x += 0.01) {
    const cv::Point top = pixel(layout, x, 4.0);
    const cv::Point bottom = pixel(layout, x, 2.0);
    // One pixel up or down: the line sits between pixel rows.
    delivered += count_leaning(frame, top, 1, palette::kDelivered, palette::kFloor) > 0 ? 1 : 0;
    const bool red = count_leaning(frame, bottom, 1, palette::kLost, palette::kFloor) > 0;
    lost += red ? 1 : 0;
    lost_gaps += !red && count_colour(frame, bottom, 1, palette::kFloor) == 9 ? 1 : 0;
  }
  EXPECT_GE(delivered, 175) << "a solid green line from sender to receiver";
  EXPECT_GT(lost, 50) << "a red line for the lost message";
  EXPECT_GT(lost_gaps, 15) << "which is dashed";
  options.messages = false;
  const cv::Mat quiet = draw_frame(input, options);
  EXPECT_EQ(count_colour(quiet, pixel(layout, 3.0, 4.0), 1, palette::kFloor), 9);
}

TEST_F(FrameTest, CoalitionLinksJoinLeaderToMembers) {
  Fixture f;
  FrameInput input = render_test::busy_frame(f.world, f.mission);
  input.messages.clear();
  for (auto& robot : input.snapshot.robots) {
    robot.sonar.clear();
    robot.blobs.clear();
  }
  input.snapshot.robots[2].pose = {2.0, 3.0, 0.0};
  input.snapshot.robots[3].pose = {6.0, 3.0, 0.0};
  input.robots[2].role = coord::Role::leader;
  input.robots[2].coalition = {2, 3};
  input.robots[3].alive = true;
  input.snapshot.robots[3].alive = true;
  DrawOptions options;
  const FrameLayout layout = frame_layout(f.world, options.size);
  const cv::Mat linked = draw_frame(input, options);
  EXPECT_GT(count_colour(linked, pixel(layout, 4.0, 3.0), 2, palette::kCoalition), 3);
  options.coalitions = false;
  const cv::Mat unlinked = draw_frame(input, options);
  EXPECT_EQ(count_colour(unlinked, pixel(layout, 4.0, 3.0), 2, palette::kFloor), 25);
}

TEST_F(FrameTest, SameInputGivesByteIdenticalPng) {
  Fixture f;
  const FrameInput input = render_test::busy_frame(f.world, f.mission);
  DrawOptions options;
  std::vector<uchar> first, second, cached;
  cv::imencode(".png", draw_frame(input, options), first);
  cv::imencode(".png", draw_frame(input, options), second);
  FrameRenderer renderer(options);
  renderer.draw(input);  // the cached static layer must not change the pixels
  cv::imencode(".png", renderer.draw(input), cached);
  EXPECT_EQ(first, second);
  EXPECT_EQ(first, cached);
}

// A renderer keeps the HUD and task panel of the last frame: each must be redrawn when what it
// shows changes, and only then, whatever came before.
TEST_F(FrameTest, ARendererRedrawsTheHudAndPanelExactlyWhenTheyChange) {
  Fixture f;
  const FrameInput first = render_test::busy_frame(f.world, f.mission);
  ASSERT_FALSE(first.tasks.empty());
  FrameInput hud_changed = first;
  hud_changed.hud.step += 1;
  FrameInput task_changed = first;
  task_changed.tasks[0].truth = coord::TaskStatus::completed;
  task_changed.tasks[0].believers[3] += 1;
  FrameInput moved = first;  // the world moves, the HUD and panel stay
  moved.snapshot.robots[0].pose.x += 0.5;
  const DrawOptions options;
  const FrameLayout layout = frame_layout(f.world, options.size);
  FrameRenderer renderer(options);
  const cv::Mat first_frame = renderer.draw(first).clone();
  for (const FrameInput* input :
       std::vector<const FrameInput*>{&hud_changed, &task_changed, &moved, &first, &task_changed}) {
    const cv::Mat expected = draw_frame(*input, options);
    EXPECT_EQ(cv::norm(renderer.draw(*input), expected, cv::NORM_INF), 0.0);
  }
  // The changes show where they should.
  EXPECT_GT(
      cv::norm(draw_frame(hud_changed, options)(layout.hud), first_frame(layout.hud), cv::NORM_INF),
      0.0);
  EXPECT_GT(cv::norm(draw_frame(task_changed, options)(layout.panel), first_frame(layout.panel),
                     cv::NORM_INF),
            0.0);
}

TEST_F(FrameTest, FrameHasTheRequestedSizeAtOtherResolutions) {
  Fixture f;
  const FrameInput input = render_test::busy_frame(f.world, f.mission);
  for (const cv::Size size : {cv::Size(640, 360), cv::Size(1920, 1080), cv::Size(800, 800)}) {
    DrawOptions options;
    options.size = size;
    const cv::Mat frame = draw_frame(input, options);
    EXPECT_EQ(frame.size(), size);
    const FrameLayout layout = frame_layout(f.world, size);
    EXPECT_TRUE((cv::Rect(0, 0, size.width, size.height) & layout.arena) == layout.arena);
    EXPECT_LE(layout.arena.br().x, layout.panel.x);
  }
}

TEST_F(FrameTest, BadInputIsRejectedClearly) {
  Fixture f;
  FrameInput input = render_test::busy_frame(f.world, f.mission);
  DrawOptions options;
  input.robots.pop_back();
  EXPECT_THROW(draw_frame(input, options), std::invalid_argument);
  input = render_test::busy_frame(f.world, f.mission);
  input.world = nullptr;
  EXPECT_THROW(draw_frame(input, options), std::invalid_argument);
  input.world = &f.world;
  options.size = cv::Size(100, 50);
  EXPECT_THROW(draw_frame(input, options), std::invalid_argument);
}

}  // namespace
}  // namespace cobuild::render
