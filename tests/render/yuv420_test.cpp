// The video encoders' BGR -> yuv420p conversion: BT.601 limited range, chroma from 2x2 means.
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "yuv420.hpp"

namespace cobuild::render::detail {
namespace {

struct Yuv {
  cv::Mat y, u, v;
  explicit Yuv(cv::Size size)
      : y(size, CV_8UC1, cv::Scalar(0)),
        u(size / 2, CV_8UC1, cv::Scalar(0)),
        v(size / 2, CV_8UC1, cv::Scalar(0)) {}
  Yuv420Planes planes() {
    return {y.data,
            u.data,
            v.data,
            static_cast<int>(y.step[0]),
            static_cast<int>(u.step[0]),
            static_cast<int>(v.step[0])};
  }
};

Yuv convert(const cv::Mat& bgr) {
  Yuv out(bgr.size());
  bgr_to_yuv420p(bgr, out.planes());
  return out;
}

// The BT.601 limited-range matrix in floating point.
double exact_y(double b, double g, double r) {
  return 16.0 + (0.299 * r + 0.587 * g + 0.114 * b) * 219.0 / 255.0;
}
double exact_u(double b, double g, double r) {
  return 128.0 + (-0.168736 * r - 0.331264 * g + 0.5 * b) * 224.0 / 255.0;
}
double exact_v(double b, double g, double r) {
  return 128.0 + (0.5 * r - 0.418688 * g - 0.081312 * b) * 224.0 / 255.0;
}

TEST(Yuv420Test, PlainColoursGetTheirBt601LimitedRangeCodes) {
  struct Case {
    cv::Vec3b bgr;
    int y, u, v;
  };
  const Case cases[] = {{{0, 0, 0}, 16, 128, 128},
                        {{255, 255, 255}, 235, 128, 128},
                        {{0, 0, 255}, 82, 90, 240},    // red
                        {{0, 255, 0}, 145, 54, 34},    // green
                        {{255, 0, 0}, 41, 240, 110}};  // blue
  for (const Case& c : cases) {
    // 36 wide: two 16-pixel runs and a 4-pixel tail, so every path converts the colour.
    const Yuv out = convert(cv::Mat(4, 36, CV_8UC3, cv::Scalar(c.bgr[0], c.bgr[1], c.bgr[2])));
    for (int x = 0; x < 36; ++x) {
      EXPECT_NEAR(out.y.at<std::uint8_t>(3, x), c.y, 1) << "colour " << c.bgr << " x " << x;
    }
    for (int x = 0; x < 18; ++x) {
      EXPECT_NEAR(out.u.at<std::uint8_t>(1, x), c.u, 1) << "colour " << c.bgr << " x " << x;
      EXPECT_NEAR(out.v.at<std::uint8_t>(1, x), c.v, 1) << "colour " << c.bgr << " x " << x;
    }
  }
}

TEST(Yuv420Test, ChromaIsTheMeanOfEach2x2BlockAndLumaIsPerPixel) {
  // Each 2x2 block: one red pixel and three white ones.
  cv::Mat bgr(2, 40, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int x = 0; x < 40; x += 2)
    bgr.at<cv::Vec3b>(1, x + 1) = cv::Vec3b(0, 0, 255);
  const Yuv out = convert(bgr);
  const double mean_b = 255.0 * 3 / 4, mean_g = 255.0 * 3 / 4, mean_r = 255.0;
  for (int x = 0; x < 20; ++x) {
    EXPECT_NEAR(out.u.at<std::uint8_t>(0, x), exact_u(mean_b, mean_g, mean_r), 1.0) << x;
    EXPECT_NEAR(out.v.at<std::uint8_t>(0, x), exact_v(mean_b, mean_g, mean_r), 1.0) << x;
    EXPECT_NEAR(out.y.at<std::uint8_t>(1, 2 * x + 1), exact_y(0, 0, 255), 1.0) << x;
    EXPECT_NEAR(out.y.at<std::uint8_t>(1, 2 * x), 235, 1.0) << x;
  }
}

TEST(Yuv420Test, EveryPixelOfANoisyFrameIsWithinOneCodeOfTheExactMatrix) {
  // 1282 wide: the vector runs and a 2-pixel tail; rows padded, as a region of a larger image.
  cv::Mat whole(40, 1300, CV_8UC3);
  cv::randu(whole, cv::Scalar::all(0), cv::Scalar::all(256));
  const cv::Mat bgr = whole(cv::Rect(6, 0, 1282, 40));
  const Yuv out = convert(bgr);
  for (int row = 0; row < bgr.rows; ++row) {
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(row, x);
      ASSERT_NEAR(out.y.at<std::uint8_t>(row, x), exact_y(p[0], p[1], p[2]), 1.0)
          << "row " << row << " x " << x;
    }
  }
  for (int row = 0; row < bgr.rows / 2; ++row) {
    for (int x = 0; x < bgr.cols / 2; ++x) {
      cv::Scalar mean = cv::mean(bgr(cv::Rect(2 * x, 2 * row, 2, 2)));
      ASSERT_NEAR(out.u.at<std::uint8_t>(row, x), exact_u(mean[0], mean[1], mean[2]), 1.0)
          << "row " << row << " x " << x;
      ASSERT_NEAR(out.v.at<std::uint8_t>(row, x), exact_v(mean[0], mean[1], mean[2]), 1.0)
          << "row " << row << " x " << x;
    }
  }
}

TEST(Yuv420Test, OddSizesAndOtherTypesAreRefused) {
  Yuv out(cv::Size(8, 8));
  EXPECT_THROW(bgr_to_yuv420p(cv::Mat(8, 7, CV_8UC3), out.planes()), std::invalid_argument);
  EXPECT_THROW(bgr_to_yuv420p(cv::Mat(7, 8, CV_8UC3), out.planes()), std::invalid_argument);
  EXPECT_THROW(bgr_to_yuv420p(cv::Mat(8, 8, CV_8UC1), out.planes()), std::invalid_argument);
}

}  // namespace
}  // namespace cobuild::render::detail
