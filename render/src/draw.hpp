#pragma once
// Small drawing helpers shared by frames and timelines (internal to render).
#include <string_view>

#include <opencv2/core.hpp>

namespace cobuild::render::draw {

// Sub-pixel positions: OpenCV's fixed-point drawing with 4 fractional bits, so slow motion moves
// smoothly instead of in whole-pixel jumps.
inline constexpr int kShift = 4;
cv::Point fixed(cv::Point2d p);

void line(cv::Mat& image, cv::Point2d a, cv::Point2d b, const cv::Scalar& colour, int thickness);
void dashed_line(cv::Mat& image, cv::Point2d a, cv::Point2d b, const cv::Scalar& colour,
                 int thickness, double dash, double gap);  // dash, gap in px
void circle(cv::Mat& image, cv::Point2d centre, double radius, const cv::Scalar& colour,
            int thickness);  // thickness < 0: filled
void polygon(cv::Mat& image, const cv::Point2d* points, int count, const cv::Scalar& colour);
void polyline(cv::Mat& image, const cv::Point2d* points, int count, bool closed,
              const cv::Scalar& colour, int thickness);
void arrow_head(cv::Mat& image, cv::Point2d from, cv::Point2d tip, const cv::Scalar& colour,
                double length, int thickness);

struct Font {
  double scale = 0.4;
  int thickness = 1;
};
cv::Size text_size(std::string_view text, const Font& font, int* baseline = nullptr);
// `origin` is the text's bottom-left corner.
void text(cv::Mat& image, std::string_view text, cv::Point origin, const Font& font,
          const cv::Scalar& colour);
// Text on a filled box so it reads on any background.
void label(cv::Mat& image, std::string_view text, cv::Point origin, const Font& font,
           const cv::Scalar& colour, const cv::Scalar& box);
// Text centred on `centre`.
void centred_text(cv::Mat& image, std::string_view text, cv::Point2d centre, const Font& font,
                  const cv::Scalar& colour);

}  // namespace cobuild::render::draw
