// PNG files through libpng's simplified API: light to load (libpng and zlib), the same bytes for
// the same image.
#include <cstdio>
#include <stdexcept>
#include <string>

#include <png.h>

#include "frame_sink.hpp"

namespace cobuild::render::detail {

void write_png_file(const std::string& path, const cv::Mat& image) {
  if (image.depth() != CV_8U || (image.channels() != 3 && image.channels() != 1) || image.empty()) {
    throw std::runtime_error("expected a non-empty 8-bit BGR or gray image, got type " +
                             std::to_string(image.type()));
  }
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.cols);
  png.height = static_cast<png_uint_32>(image.rows);
  png.format = image.channels() == 3 ? PNG_FORMAT_BGR : PNG_FORMAT_GRAY;
  // Faster filtering and compression: frame dumps are written every frame.
  png.flags = PNG_IMAGE_FLAG_FAST;
  const auto row_stride = static_cast<png_int_32>(image.step[0] / image.elemSize1());
  if (png_image_write_to_file(&png, path.c_str(), 0, image.data, row_stride, nullptr) == 0) {
    const std::string why = png.message;
    png_image_free(&png);
    std::remove(path.c_str());  // no half-written file is left behind
    throw std::runtime_error(why.empty() ? "libpng cannot write the file" : "libpng: " + why);
  }
}

}  // namespace cobuild::render::detail
