#pragma once
// The encoders behind VideoFile. Each takes 8-bit BGR frames of its one size, in order.
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "cobuild/render/video.hpp"

namespace cobuild::render::detail {

// Encoding in two halves, so each can run on its own thread: convert() turns a BGR frame into
// what the encoder takes, encode() encodes it.
class Encoder {
 public:
  // A frame in the encoder's own form (yuv420p for both MP4 codecs), opaque to the caller.
  class Converted {
   public:
    virtual ~Converted() = default;
  };

  Encoder() = default;
  Encoder(const Encoder&) = delete;
  Encoder& operator=(const Encoder&) = delete;
  virtual ~Encoder() = default;  // releases everything; completes the file only after finish()

  // Converts `frame` (8-bit BGR of the video's size) into `recycled` (a frame this encoder
  // converted before and encode() is done with) or, when that is null, a new one. Touches
  // nothing encode() or finish() do: a caller may run it while another thread encodes.
  virtual std::unique_ptr<Converted> convert(const cv::Mat& frame,
                                             std::unique_ptr<Converted> recycled) = 0;
  // Encodes the frames in the order given. Throws std::runtime_error naming the file.
  virtual void encode(Converted& frame) = 0;
  // Encodes the frames the encoder holds back and completes the file; called at most once,
  // never after an encode() threw. Throws std::runtime_error naming the file.
  virtual void finish() = 0;
};

// What VideoFile writes to.
class FrameSink {
 public:
  FrameSink() = default;
  FrameSink(const FrameSink&) = delete;
  FrameSink& operator=(const FrameSink&) = delete;
  virtual ~FrameSink() = default;

  // Throws std::runtime_error naming the file.
  virtual void write(const cv::Mat& frame) = 0;
  virtual void finish() = 0;
};

// The open_* functions throw std::runtime_error saying why they cannot open (without the path:
// VideoFile names the file and the codecs it tried).

enum class Mp4Codec { h264, mpeg4 };

// H.264 by libx264 (VideoSettings' preset, tune, qp or crf) or MPEG-4 part 2 by FFmpeg's mpeg4
// encoder (a fixed quantizer) through libavcodec, muxed into an MP4 by libavformat.
std::unique_ptr<Encoder> open_libav_mp4(const std::string& path, cv::Size size, double fps,
                                        Mp4Codec codec, const VideoSettings& settings);
// Writes `image` (8-bit BGR or gray) as a PNG file through libpng. Throws std::runtime_error
// saying why (without the path).
void write_png_file(const std::string& path, const cv::Mat& image);
// Converts and encodes each frame on the caller's thread.
std::unique_ptr<FrameSink> on_this_thread(std::unique_ptr<Encoder> encoder);
// Converts each frame on the caller's thread and encodes it on a worker thread behind a bounded
// queue of `queue_frames` converted frames. A failure of the worker is thrown by the next
// write() or by finish().
std::unique_ptr<FrameSink> in_background(std::unique_ptr<Encoder> encoder, int queue_frames);

}  // namespace cobuild::render::detail
