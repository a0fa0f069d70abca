#include "cobuild/render/video.hpp"

#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "frame_sink.hpp"

namespace cobuild::render {

namespace {

std::string size_text(cv::Size size) {
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}

// Converts and encodes one frame after the other, reusing one converted frame.
class ThisThreadSink final : public detail::FrameSink {
 public:
  explicit ThisThreadSink(std::unique_ptr<detail::Encoder> encoder)
      : encoder_(std::move(encoder)) {}
  void write(const cv::Mat& frame) override {
    converted_ = encoder_->convert(frame, std::move(converted_));
    encoder_->encode(*converted_);
  }
  void finish() override { encoder_->finish(); }

 private:
  std::unique_ptr<detail::Encoder> encoder_;
  std::unique_ptr<detail::Encoder::Converted> converted_;
};

// The caller converts each frame into a recycled buffer (the worker, the slower side, then only
// encodes) and queues it; one worker thread encodes the frames in order. The queue is bounded,
// so a slow encoder slows the caller down rather than piling up frames.
class BackgroundSink final : public detail::FrameSink {
 public:
  using Converted = detail::Encoder::Converted;

  BackgroundSink(std::unique_ptr<detail::Encoder> encoder, int queue_frames)
      : encoder_(std::move(encoder)),
        capacity_(static_cast<std::size_t>(queue_frames)),
        worker_([this] { run(); }) {}

  ~BackgroundSink() override { stop(); }

  void write(const cv::Mat& frame) override {
    std::unique_ptr<Converted> buffer;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [this] { return error_ || queued_.size() < capacity_; });
      if (error_) std::rethrow_exception(error_);
      if (!spare_.empty()) {
        buffer = std::move(spare_.back());
        spare_.pop_back();
      }
    }
    buffer = encoder_->convert(frame, std::move(buffer));  // outside the lock
    {
      const std::lock_guard lock(mutex_);
      queued_.push_back(std::move(buffer));
    }
    changed_.notify_all();
  }

  void finish() override {
    stop();
    if (error_) std::rethrow_exception(error_);
    encoder_->finish();
  }

 private:
  void run() {
    for (;;) {
      std::unique_ptr<Converted> frame;
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [this] { return closing_ || !queued_.empty(); });
        if (queued_.empty()) return;  // closing and nothing left
        frame = std::move(queued_.front());
        queued_.pop_front();
      }
      changed_.notify_all();  // a place in the queue is free
      try {
        encoder_->encode(*frame);
      } catch (...) {
        {
          const std::lock_guard lock(mutex_);
          error_ = std::current_exception();
          queued_.clear();
        }
        changed_.notify_all();
        return;
      }
      {
        const std::lock_guard lock(mutex_);
        spare_.push_back(std::move(frame));
      }
    }
  }

  // Lets the worker write what is queued, then joins it.
  void stop() {
    {
      const std::lock_guard lock(mutex_);
      closing_ = true;
    }
    changed_.notify_all();
    if (worker_.joinable()) worker_.join();
  }

  std::unique_ptr<detail::Encoder> encoder_;
  const std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::unique_ptr<Converted>> queued_;
  std::vector<std::unique_ptr<Converted>> spare_;
  bool closing_ = false;
  std::exception_ptr error_;
  std::thread worker_;  // last: starts once everything above exists
};

}  // namespace

namespace detail {

std::unique_ptr<FrameSink> on_this_thread(std::unique_ptr<Encoder> encoder) {
  return std::make_unique<ThisThreadSink>(std::move(encoder));
}

std::unique_ptr<FrameSink> in_background(std::unique_ptr<Encoder> encoder, int queue_frames) {
  return std::make_unique<BackgroundSink>(std::move(encoder), queue_frames);
}

}  // namespace detail

VideoFile::VideoFile(std::string path, cv::Size size, double fps,
                     const std::vector<std::string>& codecs, const VideoSettings& settings)
    : path_(std::move(path)), size_(size) {
  if (size.width <= 0 || size.height <= 0 || size.width % 2 != 0 || size.height % 2 != 0) {
    // H.264 and MPEG-4 in yuv420p need even dimensions.
    throw std::runtime_error("video " + path_ + ": frame size " + size_text(size) +
                             " must be positive and even");
  }
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw std::runtime_error("video " + path_ + ": frame rate must be positive");
  }
  if (settings.qp > 51 || settings.crf < 0 || settings.crf > 51 || settings.threads < 0 ||
      (settings.background && settings.queue_frames < 1)) {
    throw std::runtime_error("video " + path_ + ": settings out of range (qp <= 51, crf 0..51, " +
                             "threads >= 0, queue_frames >= 1)");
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
    if (codec != "avc1" && codec != "mp4v") {
      throw std::runtime_error("video " + path_ + ": codec '" + codec +
                               "' is not one cobuild writes (avc1 or mp4v)");
    }
    std::unique_ptr<detail::Encoder> encoder;
    try {
      encoder = detail::open_libav_mp4(
          path_, size_, fps, codec == "avc1" ? detail::Mp4Codec::h264 : detail::Mp4Codec::mpeg4,
          settings);
    } catch (const std::runtime_error& error) {
      tried += (tried.empty() ? "" : "; ") + codec + ": " + error.what();
      continue;
    }
    sink_ = settings.background ? detail::in_background(std::move(encoder), settings.queue_frames)
                                : detail::on_this_thread(std::move(encoder));
    codec_ = codec;
    return;
  }
  throw std::runtime_error("video " + path_ + ": cannot open it for " + size_text(size) +
                           (tried.empty() ? ": no codec given" : " (" + tried + ")"));
}

VideoFile::~VideoFile() {
  try {
    close();
  } catch (const std::exception&) {
    // A destructor cannot report it; close() did, for whoever called it.
  }
}

void VideoFile::fail(std::exception_ptr error) {
  error_ = error;
  sink_.reset();  // releases the encoder and the file without completing it
  std::rethrow_exception(error_);
}

void VideoFile::write(const cv::Mat& frame) {
  if (error_) std::rethrow_exception(error_);
  if (closed_) throw std::runtime_error("video " + path_ + ": already closed");
  if (frame.size() != size_ || frame.type() != CV_8UC3) {
    throw std::runtime_error("video " + path_ + ": frame is " + size_text(frame.size()) + " type " +
                             std::to_string(frame.type()) + ", expected " + size_text(size_) +
                             " 8-bit BGR");
  }
  try {
    sink_->write(frame);
  } catch (const std::exception&) {
    fail(std::current_exception());
  }
  ++frames_written_;
}

void VideoFile::close() {
  if (error_) std::rethrow_exception(error_);
  if (closed_) return;
  closed_ = true;
  try {
    sink_->finish();
  } catch (const std::exception&) {
    fail(std::current_exception());
  }
  sink_.reset();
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
  try {
    detail::write_png_file(path, image);
  } catch (const std::runtime_error& error) {
    throw std::runtime_error("png " + path + ": " + error.what());
  }
}

}  // namespace cobuild::render
