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

cv::Scalar block_colour(physics::BlockKind kind) {
  switch (kind) {
    case physics::BlockKind::A:
      return kBlockA;
    case physics::BlockKind::B:
      return kBlockB;
    case physics::BlockKind::C:
      return kBlockC;
  }
  return kBlockB;
}

cv::Scalar block_outline(physics::BlockKind kind) {
  // White and gray need a dark edge on the floor, black a light one.
  return kind == physics::BlockKind::C ? cv::Scalar{215, 215, 215} : cv::Scalar{35, 35, 35};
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
  static const std::array<cv::Scalar, 12> colours = {{
      {75, 25, 230},
      {75, 180, 60},
      {25, 225, 255},
      {200, 130, 0},
      {48, 130, 245},
      {180, 30, 145},
      {240, 240, 70},
      {230, 50, 240},
      {60, 245, 210},
      {212, 190, 250},
      {128, 128, 0},
      {40, 110, 170},
  }};
  if (task < 0) return kFloor;
  return colours[static_cast<std::size_t>(task) % colours.size()];
}

}  // namespace cobuild::render::palette
