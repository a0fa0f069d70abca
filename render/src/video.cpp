#include "cobuild/render/video.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

#include <opencv2/imgcodecs.hpp>

namespace cobuild::render {

namespace {

std::string size_text(cv::Size size) {
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}

}  // namespace

VideoFile::VideoFile(std::string path, cv::Size size, double fps,
                     const std::vector<std::string>& codecs)
    : path_(std::move(path)), size_(size) {
  if (size.width <= 0 || size.height <= 0 || size.width % 2 != 0 || size.height % 2 != 0) {
    // H.264 and MPEG-4 in yuv420p need even dimensions.
    throw std::runtime_error("video " + path_ + ": frame size " + size_text(size) +
                             " must be positive and even");
  }
  if (!(fps > 0.0)) {
    throw std::runtime_error("video " + path_ + ": frame rate must be positive");
  }
  const std::filesystem::path parent = std::filesystem::path(path_).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent)) {
    throw std::runtime_error("video " + path_ + ": directory " + parent.string() +
                             " does not exist");
  }
  std::string tried;
  for (const std::string& codec : codecs) {
    if (codec.size() != 4) {
      throw std::runtime_error("video " + path_ + ": codec '" + codec +
                               "' is not a four-character code");
    }
    tried += tried.empty() ? codec : " nor " + codec;
    const int fourcc = cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]);
    if (writer_.open(path_, cv::CAP_FFMPEG, fourcc, fps, size_, true) && writer_.isOpened()) {
      codec_ = codec;
      return;
    }
  }
  throw std::runtime_error("video " + path_ + ": OpenCV's FFmpeg backend opens " +
                           (codecs.size() > 1 ? "neither " : "") + tried + " for " +
                           size_text(size) + " (is the path writable?)");
}

VideoFile::~VideoFile() {
  close();
}

void VideoFile::write(const cv::Mat& frame) {
  if (!writer_.isOpened()) throw std::runtime_error("video " + path_ + ": already closed");
  if (frame.size() != size_ || frame.type() != CV_8UC3) {
    throw std::runtime_error("video " + path_ + ": frame is " + size_text(frame.size()) + " type " +
                             std::to_string(frame.type()) + ", expected " + size_text(size_) +
                             " 8-bit BGR");
  }
  writer_.write(frame);
  ++frames_written_;
}

void VideoFile::close() {
  if (writer_.isOpened()) writer_.release();
}

std::string frame_png_path(const std::string& dir, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06d.png", index);
  return (std::filesystem::path(dir) / name).string();
}

void prepare_frames_dir(const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error || !std::filesystem::is_directory(dir)) {
    throw std::runtime_error("frames directory " + dir + ": cannot create it (" + error.message() +
                             ")");
  }
}

void write_png(const std::string& path, const cv::Mat& image) {
  // Fixed compression settings: the same image always gives the same bytes.
  const std::vector<int> params = {cv::IMWRITE_PNG_COMPRESSION, 3};
  bool written = false;
  try {
    written = cv::imwrite(path, image, params);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("png " + path + ": " + e.what());
  }
  if (!written) throw std::runtime_error("png " + path + ": cannot write the file");
}

}  // namespace cobuild::render
