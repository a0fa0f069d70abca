#include "draw.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace cobuild::render::draw {

namespace {
constexpr double kOne = 1 << kShift;
constexpr int kFontFace = cv::FONT_HERSHEY_SIMPLEX;
}  // namespace

cv::Point fixed(cv::Point2d p) {
  return {static_cast<int>(std::lround(p.x * kOne)), static_cast<int>(std::lround(p.y * kOne))};
}

void line(cv::Mat& image, cv::Point2d a, cv::Point2d b, const cv::Scalar& colour, int thickness) {
  cv::line(image, fixed(a), fixed(b), colour, thickness, cv::LINE_AA, kShift);
}

void dashed_line(cv::Mat& image, cv::Point2d a, cv::Point2d b, const cv::Scalar& colour,
                 int thickness, double dash, double gap) {
  const cv::Point2d d = b - a;
  const double length = std::hypot(d.x, d.y);
  if (length <= 0.0) return;
  const cv::Point2d unit = d * (1.0 / length);
  for (double s = 0.0; s < length; s += dash + gap) {
    const double e = std::min(length, s + dash);
    line(image, a + unit * s, a + unit * e, colour, thickness);
  }
}

void circle(cv::Mat& image, cv::Point2d centre, double radius, const cv::Scalar& colour,
            int thickness) {
  cv::circle(image, fixed(centre), static_cast<int>(std::lround(radius * kOne)), colour, thickness,
             cv::LINE_AA, kShift);
}

void polygon(cv::Mat& image, const cv::Point2d* points, int count, const cv::Scalar& colour) {
  std::vector<cv::Point> fixed_points(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i)
    fixed_points[static_cast<std::size_t>(i)] = fixed(points[i]);
  cv::fillConvexPoly(image, fixed_points, colour, cv::LINE_AA, kShift);
}

void polyline(cv::Mat& image, const cv::Point2d* points, int count, bool closed,
              const cv::Scalar& colour, int thickness) {
  std::vector<cv::Point> fixed_points(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i)
    fixed_points[static_cast<std::size_t>(i)] = fixed(points[i]);
  cv::polylines(image, fixed_points, closed, colour, thickness, cv::LINE_AA, kShift);
}

void arrow_head(cv::Mat& image, cv::Point2d from, cv::Point2d tip, const cv::Scalar& colour,
                double length, int thickness) {
  const cv::Point2d d = tip - from;
  const double norm = std::hypot(d.x, d.y);
  if (norm <= 0.0) return;
  const double angle = std::atan2(d.y, d.x);
  constexpr double kSpread = 0.45;  // rad, half angle of the head
  for (const double side : {-kSpread, kSpread}) {
    const cv::Point2d back{tip.x - length * std::cos(angle + side),
                           tip.y - length * std::sin(angle + side)};
    line(image, tip, back, colour, thickness);
  }
}

cv::Size text_size(std::string_view text, const Font& font, int* baseline) {
  int base = 0;
  const cv::Size size =
      cv::getTextSize(std::string(text), kFontFace, font.scale, font.thickness, &base);
  if (baseline != nullptr) *baseline = base;
  return size;
}

void text(cv::Mat& image, std::string_view text, cv::Point origin, const Font& font,
          const cv::Scalar& colour) {
  cv::putText(image, std::string(text), origin, kFontFace, font.scale, colour, font.thickness,
              cv::LINE_AA);
}

void label(cv::Mat& image, std::string_view text_value, cv::Point origin, const Font& font,
           const cv::Scalar& colour, const cv::Scalar& box) {
  int baseline = 0;
  const cv::Size size = text_size(text_value, font, &baseline);
  const cv::Rect area(origin.x - 2, origin.y - size.height - 2, size.width + 4,
                      size.height + baseline + 3);
  cv::rectangle(image, area & cv::Rect(0, 0, image.cols, image.rows), box, cv::FILLED);
  text(image, text_value, origin, font, colour);
}

void centred_text(cv::Mat& image, std::string_view text_value, cv::Point2d centre, const Font& font,
                  const cv::Scalar& colour) {
  const cv::Size size = text_size(text_value, font);
  text(image, text_value,
       cv::Point(static_cast<int>(std::lround(centre.x - size.width / 2.0)),
                 static_cast<int>(std::lround(centre.y + size.height / 2.0))),
       font, colour);
}

}  // namespace cobuild::render::draw
