#pragma once
// 8-bit BGR to yuv420p (BT.601, limited range: Y 16..235, U and V 16..240 around 128), each
// chroma sample from the average of its 2x2 pixels. Internal to render: the video encoders'
// input.
#include <cstdint>

#include <opencv2/core.hpp>

namespace cobuild::render::detail {

struct Yuv420Planes {
  std::uint8_t* y = nullptr;
  std::uint8_t* u = nullptr;
  std::uint8_t* v = nullptr;
  int y_stride = 0;  // bytes per row
  int u_stride = 0;
  int v_stride = 0;
};

// `bgr`: 8-bit, 3 channels, even width and height. The planes hold width x height (Y) and half
// that each way (U, V). Throws std::invalid_argument on any other Mat.
void bgr_to_yuv420p(const cv::Mat& bgr, const Yuv420Planes& out);

}  // namespace cobuild::render::detail
