#pragma once
// What the parts of a frame share (internal to render): scaling, small formatting helpers and
// the sensor layers, drawn by sensor_layers.cpp.
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>

#include <opencv2/core.hpp>

#include "cobuild/render/frame.hpp"
#include "draw.hpp"

namespace cobuild::render::frame_parts {

// Everything scales with the frame so 640x360 and 1920x1080 look alike.
inline double ui_scale(cv::Size size) {
  return std::min(size.width / 1280.0, size.height / 720.0);
}

inline draw::Font font(cv::Size size, double base) {
  return {std::max(0.3, base * ui_scale(size)), 1};
}

inline int px(double v) {
  return static_cast<int>(std::lround(v));
}

__attribute__((format(printf, 1, 2))) inline std::string format(const char* pattern, ...) {
  char buffer[320];
  va_list arguments;
  va_start(arguments, pattern);
  std::vsnprintf(buffer, sizeof buffer, pattern, arguments);
  va_end(arguments);
  return buffer;
}

inline cv::Point2d heading_point(cv::Point2d centre, double theta, double length_px) {
  // Pixels have y down, the world y up.
  return {centre.x + length_px * std::cos(theta), centre.y - length_px * std::sin(theta)};
}

inline const physics::RobotKind& robot_kind(const physics::WorldModel& world, std::size_t robot) {
  static const physics::RobotKind fallback{};
  if (robot >= world.robots.size()) return fallback;
  const int kind = world.robots[robot].kind;
  if (kind < 0 || static_cast<std::size_t>(kind) >= world.robot_kinds.size()) return fallback;
  return world.robot_kinds[static_cast<std::size_t>(kind)];
}

// Sonar cones, translucent over the floor, with their echo dots. `mask` is scratch space
// reused from frame to frame.
void draw_sonar(cv::Mat& image, const FrameInput& input, const FrameLayout& layout, cv::Mat& mask);
// The blob finder's field-of-view wedges and lines to its detections.
void draw_camera(cv::Mat& image, const FrameInput& input, const FrameLayout& layout);

}  // namespace cobuild::render::frame_parts
