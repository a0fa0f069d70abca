#pragma once
// Writing frames out: an MP4 video (H.264 or, as the fallback, MPEG-4 part 2, both through
// FFmpeg's libraries) and numbered PNG dumps (libpng).
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace cobuild::render {

namespace detail {
class FrameSink;
}

// How a VideoFile encodes. The defaults are what `cobuild run --video` uses; bench/render_bench
// measures them against the alternatives (bench/results/render_bench.txt).
struct VideoSettings {
  // H.264 ('avc1') only: x264's preset, tune (empty: none) and rate control: a constant
  // quantizer `qp` (0..51, lower is better), or with qp < 0 the constant rate factor `crf`
  // (0..51). A constant quantizer spares x264 the half-resolution copy and cost estimate of
  // every frame that crf needs (a quarter of ultrafast's time on these frames); qp 19 gives files
  // of the size crf 23 gave with ~1 dB more luma PSNR, and keeps the drawn lines and text crisp.
  std::string preset = "ultrafast";
  std::string tune;
  int qp = 19;
  int crf = 23;
  // x264 threads: 1 gives the same bytes for the same frames on every run; 0 lets x264 pick.
  int threads = 1;
  // With threads > 1: x264's threads share each frame's slices (one slice per thread, the same
  // bytes on every run) instead of encoding frames side by side.
  bool sliced_threads = false;
  // Encode on a worker thread, so drawing frame N+1 overlaps encoding frame N: write() copies
  // the frame into a queue of at most `queue_frames` and blocks while the queue is full. The
  // encoder sees the same frames in the same order either way: the file is the same.
  bool background = true;
  int queue_frames = 4;
};

// H.264 ('avc1', libx264 through libavcodec into an MP4 by libavformat) where libx264 opens,
// MPEG-4 part 2 ('mp4v', FFmpeg's mpeg4 encoder at a fixed quantizer) otherwise: the first of
// `codecs` (fourcc strings, each avc1 or mp4v) that opens. Every frame must be
// exactly `size` and 8-bit BGR. Throws std::runtime_error naming the file when it cannot open, a
// frame does not fit, or encoding or writing fails; a failure on the background thread is
// thrown by the next write() or by close(), and every later call throws it again.
class VideoFile {
 public:
  VideoFile(std::string path, cv::Size size, double fps,
            const std::vector<std::string>& codecs = {"avc1", "mp4v"},
            const VideoSettings& settings = {});
  VideoFile(const VideoFile&) = delete;
  VideoFile& operator=(const VideoFile&) = delete;
  ~VideoFile();  // closes; an error at that point is dropped (call close() to see it)

  void write(const cv::Mat& frame);
  // Encodes every frame written so far, completes the file and releases the encoder.
  void close();
  const std::string& path() const { return path_; }
  const std::string& codec() const { return codec_; }  // "avc1" or "mp4v"
  int frames_written() const { return frames_written_; }

 private:
  void fail(std::exception_ptr error);

  std::string path_;
  cv::Size size_;
  std::string codec_;
  std::unique_ptr<detail::FrameSink> sink_;
  std::exception_ptr error_;  // the first failure, thrown again by every later call
  bool closed_ = false;
  int frames_written_ = 0;
};

// DIR/frame_000042.png
std::string frame_png_path(const std::string& dir, int index);
// Creates `dir` when missing; throws std::runtime_error naming the path when it cannot.
void prepare_frames_dir(const std::string& dir);
// Throws std::runtime_error naming the file when it cannot write.
void write_png(const std::string& path, const cv::Mat& image);

}  // namespace cobuild::render
