#pragma once
// The encoders behind VideoFile. Each takes 8-bit BGR frames of its one size, in order, and
// some also yuv420p frames their caller converted.
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "cobuild/render/video.hpp"

namespace cobuild::render::detail {

class FrameSink {
 public:
  FrameSink() = default;
  FrameSink(const FrameSink&) = delete;
  FrameSink& operator=(const FrameSink&) = delete;
  virtual ~FrameSink() = default;  // releases everything; completes the file only after finish()

  // Throws std::runtime_error naming the file.
  virtual void write(const cv::Mat& frame) = 0;
  // Converts `frame` into `out` in the layout write() also takes, so a caller on another thread
  // can do it (yuv420p: one 8-bit single-channel Mat of 3/2 the height, the Y plane then U and V
  // at half size, OpenCV's I420 layout); false when the sink takes only BGR.
  virtual bool prepare(const cv::Mat& /*frame*/, cv::Mat& /*out*/) { return false; }
  // Encodes the frames the encoder holds back and completes the file; called at most once,
  // never after a write() threw. Throws std::runtime_error naming the file.
  virtual void finish() = 0;
};

// The open_* functions throw std::runtime_error saying why they cannot open (without the path:
// VideoFile names the file and the codecs it tried).

enum class Mp4Codec { h264, mpeg4 };

// H.264 by libx264 (VideoSettings' preset, tune, crf) or MPEG-4 part 2 by FFmpeg's mpeg4 encoder
// (a fixed quantizer) through libavcodec, muxed into an MP4 by libavformat.
std::unique_ptr<FrameSink> open_libav_mp4(const std::string& path, cv::Size size, double fps,
                                          Mp4Codec codec, const VideoSettings& settings);
// Writes `image` (8-bit BGR or gray) as a PNG file through libpng. Throws std::runtime_error
// saying why (without the path).
void write_png_file(const std::string& path, const cv::Mat& image);
// Runs `sink` on a worker thread behind a bounded queue of copied frames (converted to yuv420p
// on the caller's thread when the sink takes it, so the worker only encodes). A failure of the
// worker is thrown by the next write() or by finish().
std::unique_ptr<FrameSink> in_background(std::unique_ptr<FrameSink> sink, int queue_frames);

}  // namespace cobuild::render::detail
