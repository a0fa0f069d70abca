#include "cobuild/render/palette.hpp"

#include <array>

namespace cobuild::render::palette {

cv::Scalar role_colour(coord::Role role) {
  switch (role) {
    case coord::Role::idle:
      return kRobotIdle;
    case coord::Role::auctioneer:
      return kRobotAuctioneer;
    case coord::Role::leader:
      return kRobotLeader;
    case coord::Role::member:
      return kRobotMember;
  }
  return kRobotIdle;
}

cv::Scalar block_colour(const physics::BlockKindSpec& kind) {
  return {static_cast<double>(kind.color.b), static_cast<double>(kind.color.g),
          static_cast<double>(kind.color.r)};
}

namespace {
double luminance(const physics::Rgb& c) {  // 0-255, Rec. 601 weights
  return 0.299 * c.r + 0.587 * c.g + 0.114 * c.b;
}
}  // namespace

cv::Scalar block_outline(const physics::BlockKindSpec& kind) {
  // White and gray need a dark edge on the floor, black a light one.
  return luminance(kind.color) < 64.0 ? cv::Scalar{215, 215, 215} : cv::Scalar{35, 35, 35};
}

cv::Scalar block_text(const physics::BlockKindSpec& kind) {
  return luminance(kind.color) > 160.0 ? kDarkText : kText;
}

cv::Scalar detection_colour(const physics::WorldModel& world, int channel) {
  const int kind = physics::block_kind_of_channel(world.block_kinds, channel);
  return kind < 0 ? kDetectionRobot
                  : block_colour(world.block_kinds[static_cast<std::size_t>(kind)]);
}

cv::Scalar status_colour(coord::TaskStatus status) {
  switch (status) {
    case coord::TaskStatus::free:
      return kStatusFree;
    case coord::TaskStatus::under_auction:
      return kStatusAuction;
    case coord::TaskStatus::under_execution:
      return kStatusExecution;
    case coord::TaskStatus::completed:
      return kStatusCompleted;
  }
  return kStatusFree;
}

cv::Scalar task_colour(coord::TaskId task) {
  // Kept apart from the role colours (steel blue, orange, purple, teal) drawn beneath them.
  static const std::array<cv::Scalar, 12> colours = {{
      {75, 25, 230},    // red
      {75, 180, 60},    // green
      {25, 225, 255},   // yellow
      {128, 0, 0},      // navy
      {60, 245, 210},   // lime
      {212, 190, 250},  // pink
      {240, 240, 70},   // cyan
      {40, 110, 170},   // brown
      {0, 128, 128},    // olive
      {0, 0, 128},      // maroon
      {170, 255, 195},  // mint
      {255, 190, 220},  // lavender
  }};
  if (task < 0) return kFloor;
  return colours[static_cast<std::size_t>(task) % colours.size()];
}

}  // namespace cobuild::render::palette
