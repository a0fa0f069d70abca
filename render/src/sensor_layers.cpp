// The sensor layers of a frame: sonar cones and the blob finder's wedges and detections.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "cobuild/render/palette.hpp"
#include "frame_parts.hpp"

namespace cobuild::render::frame_parts {

namespace {

// Sonar cones are laid at this opacity over what is beneath them.
constexpr double kSonarOpacity = 0.35;

// `colour` at `opacity` over the pixels of `target` where `mask` is set, as cv::addWeighted of a
// copy filled with `colour` would blend them, through one lookup table per channel.
void blend_where(cv::Mat& target, const cv::Mat& mask, const cv::Scalar& colour, double opacity) {
  std::array<std::array<std::uint8_t, 256>, 3> table;
  for (std::size_t c = 0; c < 3; ++c) {
    const float over = static_cast<float>(colour[static_cast<int>(c)] * opacity);
    const float keep = static_cast<float>(1.0 - opacity);
    for (std::size_t v = 0; v < 256; ++v)
      table[c][v] = cv::saturate_cast<std::uint8_t>(over + static_cast<float>(v) * keep);
  }
  for (int row = 0; row < target.rows; ++row) {
    const std::uint8_t* covered = mask.ptr<std::uint8_t>(row);
    std::uint8_t* pixel = target.ptr<std::uint8_t>(row);
    for (int x = 0; x < target.cols; ++x) {
      if (covered[x] == 0) continue;
      std::uint8_t* p = pixel + 3 * x;
      p[0] = table[0][p[0]];
      p[1] = table[1][p[1]];
      p[2] = table[2][p[2]];
    }
  }
}

}  // namespace

void draw_sonar(cv::Mat& image, const FrameInput& input, const FrameLayout& layout, cv::Mat& mask) {
  // Cones translucent over the floor: their union is filled into a mask over the region they
  // cover, and the colour blended in where it is set.
  struct Cone {
    cv::Point2d points[4];
  };
  std::vector<Cone> cones;
  std::vector<cv::Point2d> hits;
  cv::Rect2d bounds;
  for (std::size_t i = 0; i < input.snapshot.robots.size(); ++i) {
    const auto& robot = input.snapshot.robots[i];
    if (!robot.alive || robot.sonar.empty()) continue;
    const double half_cone = robot_kind(*input.world, i).sonar.cone / 2.0;
    const cv::Point2d centre = layout.to_pixel(robot.pose.x, robot.pose.y);
    for (const auto& reading : robot.sonar) {
      const double range_px = reading.range * layout.scale;
      const double angle = robot.pose.theta + reading.angle;
      Cone cone{{centre, heading_point(centre, angle - half_cone, range_px),
                 heading_point(centre, angle, range_px),
                 heading_point(centre, angle + half_cone, range_px)}};
      for (const auto& p : cone.points) {
        bounds = bounds.area() > 0 ? bounds | cv::Rect2d(p, cv::Size2d(1, 1))
                                   : cv::Rect2d(p, cv::Size2d(1, 1));
      }
      cones.push_back(cone);
      if (reading.hit) hits.push_back(heading_point(centre, angle, range_px));
    }
  }
  if (cones.empty()) return;
  const cv::Rect region =
      cv::Rect(static_cast<int>(std::floor(bounds.x)), static_cast<int>(std::floor(bounds.y)),
               static_cast<int>(std::ceil(bounds.width)) + 2,
               static_cast<int>(std::ceil(bounds.height)) + 2) &
      layout.arena;
  if (region.area() <= 0) return;
  mask.create(region.size(), CV_8UC1);
  mask.setTo(cv::Scalar(0));
  const cv::Point2d offset(region.x, region.y);
  cv::Point fixed_points[4];
  for (const Cone& cone : cones) {
    for (int k = 0; k < 4; ++k)
      fixed_points[k] = draw::fixed(cone.points[k] - offset);
    // Blended anyway: plain edges are enough and cheaper than anti-aliased ones.
    cv::fillConvexPoly(mask, fixed_points, 4, cv::Scalar(255), cv::LINE_8, draw::kShift);
  }
  cv::Mat target = image(region);
  blend_where(target, mask, palette::kSonarCone, kSonarOpacity);
  const double r = std::max(1.5, 2.0 * ui_scale(layout.size));
  for (const auto& hit : hits)
    draw::circle(image, hit, r, palette::kSonarHit, cv::FILLED);
}

void draw_camera(cv::Mat& image, const FrameInput& input, const FrameLayout& layout) {
  constexpr int kArcPoints = 9;
  const double marker = std::max(2.5, 4.0 * ui_scale(layout.size));
  const auto blob_finder =
      coord::find_capability(input.capability_names, physics::kBlobFinderCapability);
  if (!blob_finder) return;
  for (std::size_t i = 0; i < input.snapshot.robots.size(); ++i) {
    const auto& robot = input.snapshot.robots[i];
    if (!robot.alive || !input.robots[i].caps.has(*blob_finder)) continue;
    const auto& camera = robot_kind(*input.world, i).camera;
    const cv::Point2d centre = layout.to_pixel(robot.pose.x, robot.pose.y);
    const double range_px = camera.max_range * layout.scale;
    cv::Point2d wedge[kArcPoints + 1];
    wedge[0] = centre;
    for (int p = 0; p < kArcPoints; ++p) {
      const double angle = robot.pose.theta - camera.field_of_view / 2.0 +
                           camera.field_of_view * p / (kArcPoints - 1);
      wedge[p + 1] = heading_point(centre, angle, range_px);
    }
    draw::polyline(image, wedge, kArcPoints + 1, true, palette::kCameraFovEdge, 1);
    for (const auto& blob : robot.blobs) {
      const cv::Point2d at =
          heading_point(centre, robot.pose.theta + blob.bearing, blob.range * layout.scale);
      draw::line(image, centre, at, palette::kCameraFov, 1);
      draw::circle(image, at, marker, palette::detection_colour(*input.world, blob.channel),
                   cv::FILLED);
      draw::circle(image, at, marker, palette::kCameraFov, 1);
    }
  }
}

}  // namespace cobuild::render::frame_parts
