#pragma once
// Writing frames out: an MP4 through OpenCV's FFmpeg backend and numbered PNG dumps.
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace cobuild::render {

// H.264 ('avc1') where the FFmpeg backend opens it, MPEG-4 part 2 ('mp4v') otherwise: the first
// of `codecs` (fourcc strings) that opens. Every frame must be exactly `size` and 8-bit BGR.
// Throws std::runtime_error naming the file when it cannot open or a frame does not fit.
class VideoFile {
 public:
  VideoFile(std::string path, cv::Size size, double fps,
            const std::vector<std::string>& codecs = {"avc1", "mp4v"});
  VideoFile(const VideoFile&) = delete;
  VideoFile& operator=(const VideoFile&) = delete;
  ~VideoFile();

  void write(const cv::Mat& frame);
  void close();  // flushes; also done by the destructor
  const std::string& path() const { return path_; }
  const std::string& codec() const { return codec_; }  // "avc1" or "mp4v"
  int frames_written() const { return frames_written_; }

 private:
  std::string path_;
  cv::Size size_;
  std::string codec_;
  cv::VideoWriter writer_;
  int frames_written_ = 0;
};

// DIR/frame_000042.png
std::string frame_png_path(const std::string& dir, int index);
// Creates `dir` when missing; throws std::runtime_error naming the path when it cannot.
void prepare_frames_dir(const std::string& dir);
// Throws std::runtime_error naming the file when it cannot write.
void write_png(const std::string& path, const cv::Mat& image);

}  // namespace cobuild::render
