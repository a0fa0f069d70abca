#include "yuv420.hpp"

#include <stdexcept>

#include <opencv2/core/hal/intrin.hpp>

namespace cobuild::render::detail {

namespace {

// The 8-bit fixed-point BT.601 limited-range weights (x 256) of the usual integer conversion:
// within half a code value of the exact matrix, and every sum fits 16 bits.
constexpr int kYr = 66, kYg = 129, kYb = 25;
constexpr int kUr = 38, kUg = 74, kUb = 112;  // U = 112 B - 74 G - 38 R
constexpr int kVr = 112, kVg = 94, kVb = 18;  // V = 112 R - 94 G - 18 B
constexpr int kLumaBias = 16 << 8;            // Y's offset, before the rounding shift by 8
constexpr int kChromaBias = 128 << 8;         // U's and V's

std::uint8_t luma(int b, int g, int r) {
  return static_cast<std::uint8_t>((kYr * r + kYg * g + kYb * b + kLumaBias + 128) >> 8);
}
std::uint8_t chroma_u(int b, int g, int r) {
  return static_cast<std::uint8_t>((kUb * b - kUg * g - kUr * r + kChromaBias + 128) >> 8);
}
std::uint8_t chroma_v(int b, int g, int r) {
  return static_cast<std::uint8_t>((kVr * r - kVg * g - kVb * b + kChromaBias + 128) >> 8);
}

// One chroma sample and its four luma samples: pixels x, x+1 of rows s0 and s1.
void convert_block(const std::uint8_t* s0, const std::uint8_t* s1, int x, std::uint8_t* y0,
                   std::uint8_t* y1, std::uint8_t* u, std::uint8_t* v) {
  const std::uint8_t* p[4] = {s0 + 3 * x, s0 + 3 * x + 3, s1 + 3 * x, s1 + 3 * x + 3};
  y0[x] = luma(p[0][0], p[0][1], p[0][2]);
  y0[x + 1] = luma(p[1][0], p[1][1], p[1][2]);
  y1[x] = luma(p[2][0], p[2][1], p[2][2]);
  y1[x + 1] = luma(p[3][0], p[3][1], p[3][2]);
  int sum[3] = {0, 0, 0};
  for (const std::uint8_t* q : p) {
    for (int c = 0; c < 3; ++c)
      sum[c] += q[c];
  }
  const int b = (sum[0] + 2) >> 2;
  const int g = (sum[1] + 2) >> 2;
  const int r = (sum[2] + 2) >> 2;
  u[x / 2] = chroma_u(b, g, r);
  v[x / 2] = chroma_v(b, g, r);
}

#if CV_SIMD128
using cv::v_uint16x8;
using cv::v_uint32x4;
using cv::v_uint8x16;

// 16 luma samples of 16 pixels; the products and sums wrap nowhere (at most 60,324).
v_uint8x16 luma16(const v_uint8x16& b, const v_uint8x16& g, const v_uint8x16& r) {
  v_uint16x8 b_lo, b_hi, g_lo, g_hi, r_lo, r_hi;
  cv::v_expand(b, b_lo, b_hi);
  cv::v_expand(g, g_lo, g_hi);
  cv::v_expand(r, r_lo, r_hi);
  const v_uint16x8 wr = cv::v_setall_u16(kYr), wg = cv::v_setall_u16(kYg);
  const v_uint16x8 wb = cv::v_setall_u16(kYb), bias = cv::v_setall_u16(kLumaBias);
  using cv::v_mul_wrap;
  const v_uint16x8 lo = v_mul_wrap(r_lo, wr) + v_mul_wrap(g_lo, wg) + v_mul_wrap(b_lo, wb) + bias;
  const v_uint16x8 hi = v_mul_wrap(r_hi, wr) + v_mul_wrap(g_hi, wg) + v_mul_wrap(b_hi, wb) + bias;
  return cv::v_rshr_pack<8>(lo, hi);
}

// The rounded means of the 2x2 blocks of 16 pixels in two rows: 8 values.
v_uint16x8 block_means(const v_uint8x16& row0, const v_uint8x16& row1) {
  v_uint16x8 a_lo, a_hi, b_lo, b_hi;
  cv::v_expand(row0, a_lo, a_hi);
  cv::v_expand(row1, b_lo, b_hi);
  const v_uint32x4 lo = cv::v_reinterpret_as_u32(a_lo + b_lo);  // pixel pairs as 32-bit lanes
  const v_uint32x4 hi = cv::v_reinterpret_as_u32(a_hi + b_hi);
  const v_uint32x4 mask = cv::v_setall_u32(0xffff);
  const v_uint32x4 sums_lo = (lo & mask) + (lo >> 16);
  const v_uint32x4 sums_hi = (hi & mask) + (hi >> 16);
  return cv::v_rshr_pack<2>(sums_lo, sums_hi);
}

// 8 chroma samples: a * first + bias - (b * second + c * third), never below 0 or past 65,535.
v_uint8x16 chroma8(const v_uint16x8& first, int a, const v_uint16x8& second, int b,
                   const v_uint16x8& third, int c) {
  using cv::v_mul_wrap;
  using cv::v_setall_u16;
  const v_uint16x8 plus =
      v_mul_wrap(first, v_setall_u16(static_cast<std::uint16_t>(a))) + v_setall_u16(kChromaBias);
  const v_uint16x8 minus = v_mul_wrap(second, v_setall_u16(static_cast<std::uint16_t>(b))) +
                           v_mul_wrap(third, v_setall_u16(static_cast<std::uint16_t>(c)));
  const v_uint16x8 value = plus - minus;
  return cv::v_rshr_pack<8>(value, value);
}
#endif

}  // namespace

void bgr_to_yuv420p(const cv::Mat& bgr, const Yuv420Planes& out) {
  if (bgr.type() != CV_8UC3 || bgr.cols % 2 != 0 || bgr.rows % 2 != 0) {
    throw std::invalid_argument("bgr_to_yuv420p: not an 8-bit BGR image of even size");
  }
  const int width = bgr.cols;
  for (int row = 0; row < bgr.rows; row += 2) {
    const std::uint8_t* s0 = bgr.ptr<std::uint8_t>(row);
    const std::uint8_t* s1 = bgr.ptr<std::uint8_t>(row + 1);
    std::uint8_t* y0 = out.y + static_cast<std::ptrdiff_t>(row) * out.y_stride;
    std::uint8_t* y1 = y0 + out.y_stride;
    std::uint8_t* u = out.u + static_cast<std::ptrdiff_t>(row / 2) * out.u_stride;
    std::uint8_t* v = out.v + static_cast<std::ptrdiff_t>(row / 2) * out.v_stride;
    int x = 0;
#if CV_SIMD128
    for (; x + 16 <= width; x += 16) {
      v_uint8x16 b0, g0, r0, b1, g1, r1;
      cv::v_load_deinterleave(s0 + 3 * x, b0, g0, r0);
      cv::v_load_deinterleave(s1 + 3 * x, b1, g1, r1);
      cv::v_store(y0 + x, luma16(b0, g0, r0));
      cv::v_store(y1 + x, luma16(b1, g1, r1));
      const v_uint16x8 b = block_means(b0, b1);
      const v_uint16x8 g = block_means(g0, g1);
      const v_uint16x8 r = block_means(r0, r1);
      cv::v_store_low(u + x / 2, chroma8(b, kUb, g, kUg, r, kUr));
      cv::v_store_low(v + x / 2, chroma8(r, kVr, g, kVg, b, kVb));
    }
#endif
    for (; x < width; x += 2)
      convert_block(s0, s1, x, y0, y1, u, v);
  }
}

}  // namespace cobuild::render::detail
