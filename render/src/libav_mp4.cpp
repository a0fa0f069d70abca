// H.264 or MPEG-4 part 2 in MP4 through FFmpeg's libraries: BGR -> yuv420p by libswscale, the
// encoder (libx264 or FFmpeg's mpeg4) through libavcodec's send_frame/receive_packet API,
// libavformat's MP4 muxer.
#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <memory>
#include <mutex>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavformat/avio.h>
#include <libavutil/avutil.h>
#include <libavutil/dict.h>
#include <libavutil/error.h>
#include <libavutil/frame.h>
#include <libavutil/log.h>
#include <libavutil/pixfmt.h>
#include <libavutil/rational.h>
#include <libswscale/swscale.h>
}

#include "frame_sink.hpp"

namespace cobuild::render::detail {

namespace {

std::string av_error_text(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  if (av_strerror(code, text, sizeof text) < 0) return "error " + std::to_string(code);
  return text;
}

struct FormatDeleter {
  void operator()(AVFormatContext* format) const {
    if (format->pb != nullptr && (format->oformat->flags & AVFMT_NOFILE) == 0) {
      avio_closep(&format->pb);
    }
    avformat_free_context(format);
  }
};
struct CodecDeleter {
  void operator()(AVCodecContext* codec) const { avcodec_free_context(&codec); }
};
struct FrameDeleter {
  void operator()(AVFrame* frame) const { av_frame_free(&frame); }
};
struct PacketDeleter {
  void operator()(AVPacket* packet) const { av_packet_free(&packet); }
};
struct SwsDeleter {
  void operator()(SwsContext* sws) const { sws_freeContext(sws); }
};

// Options handed to libav: freed on every path; entries libav did not take are an error.
class Options {
 public:
  Options() = default;
  Options(const Options&) = delete;
  Options& operator=(const Options&) = delete;
  ~Options() { av_dict_free(&dict_); }
  void set(const char* key, const std::string& value) {
    if (av_dict_set(&dict_, key, value.c_str(), 0) < 0) throw std::bad_alloc();
  }
  AVDictionary** get() { return &dict_; }
  // The first option nobody recognised, or empty.
  std::string leftover() const {
    const AVDictionaryEntry* entry = av_dict_get(dict_, "", nullptr, AV_DICT_IGNORE_SUFFIX);
    return entry == nullptr ? std::string() : std::string(entry->key) + "=" + entry->value;
  }

 private:
  AVDictionary* dict_ = nullptr;
};

// libx264 and the muxer log through av_log at info level; only errors go to stderr.
void quiet_libav_log() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (av_log_get_level() > AV_LOG_ERROR) av_log_set_level(AV_LOG_ERROR);
  });
}

// MPEG-4 part 2 at a fixed quantizer (2 best .. 31 worst): crisp lines and text, the same bytes
// for the same frames.
constexpr int kMpeg4Quantizer = 3;

class LibavMp4 final : public FrameSink {
 public:
  LibavMp4(std::string path, cv::Size size, double fps, Mp4Codec codec,
           const VideoSettings& settings)
      : path_(std::move(path)),
        size_(size),
        encoder_name_(codec == Mp4Codec::h264 ? "libx264" : "mpeg4") {
    quiet_libav_log();
    const AVCodec* encoder = avcodec_find_encoder_by_name(encoder_name_.c_str());
    if (encoder == nullptr) {
      throw std::runtime_error("libavcodec has no " + encoder_name_ + " encoder");
    }

    AVFormatContext* format = nullptr;
    open_check(avformat_alloc_output_context2(&format, nullptr, "mp4", path_.c_str()),
               "cannot set up an MP4 muxer");
    format_.reset(format);
    stream_ = avformat_new_stream(format_.get(), nullptr);
    if (stream_ == nullptr) throw std::runtime_error("cannot add a video stream to the MP4");

    codec_.reset(avcodec_alloc_context3(encoder));
    if (!codec_) throw std::runtime_error("cannot allocate the " + encoder_name_ + " encoder");
    const AVRational frame_rate = av_d2q(fps, 1 << 20);
    if (frame_rate.num <= 0 || frame_rate.den <= 0) {
      throw std::runtime_error("frame rate " + std::to_string(fps) + " has no time base");
    }
    codec_->width = size_.width;
    codec_->height = size_.height;
    codec_->pix_fmt = AV_PIX_FMT_YUV420P;
    // libswscale's BGR -> YUV conversion: BT.601 matrix, limited range.
    codec_->colorspace = AVCOL_SPC_SMPTE170M;
    codec_->color_range = AVCOL_RANGE_MPEG;
    codec_->framerate = frame_rate;
    codec_->time_base = av_inv_q(frame_rate);  // one tick per frame
    // A keyframe every 10 s of video.
    codec_->gop_size = static_cast<int>(std::clamp(10.0 * fps, 1.0, 1000.0));
    codec_->thread_count = settings.threads;
    if ((format_->oformat->flags & AVFMT_GLOBALHEADER) != 0) {
      codec_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    }
    Options codec_options;
    std::string opened_with;
    if (codec == Mp4Codec::h264) {
      codec_options.set("preset", settings.preset);
      if (!settings.tune.empty()) codec_options.set("tune", settings.tune);
      codec_options.set("crf", std::to_string(settings.crf));
      opened_with = " with preset '" + settings.preset + "'" +
                    (settings.tune.empty() ? "" : " tune '" + settings.tune + "'") + " crf " +
                    std::to_string(settings.crf);
    } else {
      codec_->flags |= AV_CODEC_FLAG_QSCALE;
      codec_->global_quality = kMpeg4Quantizer * FF_QP2LAMBDA;
      opened_with = " at quantizer " + std::to_string(kMpeg4Quantizer);
    }
    open_check(avcodec_open2(codec_.get(), encoder, codec_options.get()),
               encoder_name_ + " does not open" + opened_with + " at " +
                   std::to_string(size_.width) + "x" + std::to_string(size_.height));
    if (const std::string left = codec_options.leftover(); !left.empty()) {
      throw std::runtime_error(encoder_name_ + " does not take the option " + left);
    }
    open_check(avcodec_parameters_from_context(stream_->codecpar, codec_.get()),
               "cannot copy the encoder's parameters to the stream");
    stream_->time_base = codec_->time_base;  // the muxer may pick a finer one in write_header
    stream_->avg_frame_rate = frame_rate;

    frame_.reset(av_frame_alloc());
    packet_.reset(av_packet_alloc());
    if (!frame_ || !packet_) throw std::bad_alloc();
    frame_->format = AV_PIX_FMT_YUV420P;
    frame_->width = size_.width;
    frame_->height = size_.height;
    open_check(av_frame_get_buffer(frame_.get(), 0), "cannot allocate a yuv420p frame");
    sws_.reset(sws_getContext(size_.width, size_.height, AV_PIX_FMT_BGR24, size_.width,
                              size_.height, AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr,
                              nullptr));
    if (!sws_) throw std::runtime_error("libswscale cannot convert BGR to yuv420p at this size");

    open_check(avio_open(&format_->pb, path_.c_str(), AVIO_FLAG_WRITE), "cannot create the file");
    Options muxer_options;
    // The index goes in front of the data at close, so players can start before the end.
    muxer_options.set("movflags", "+faststart");
    open_check(avformat_write_header(format_.get(), muxer_options.get()),
               "cannot write the MP4 header");
    if (const std::string left = muxer_options.leftover(); !left.empty()) {
      throw std::runtime_error("the MP4 muxer does not take the option " + left);
    }
  }

  // The conversion alone touches only sws_ and `out`: the background encoder's caller runs it
  // while the worker encodes the frame before.
  bool prepare(const cv::Mat& frame, cv::Mat& out) override {
    const int w = size_.width;
    const int h = size_.height;
    out.create(h * 3 / 2, w, CV_8UC1);
    std::uint8_t* const planes[] = {out.data, out.data + static_cast<std::ptrdiff_t>(w) * h,
                                    out.data + static_cast<std::ptrdiff_t>(w) * h * 5 / 4};
    const int strides[] = {w, w / 2, w / 2};
    convert(frame, planes, strides);
    return true;
  }

  void write(const cv::Mat& frame) override {
    check(av_frame_make_writable(frame_.get()), "cannot reuse the yuv420p frame");
    if (frame.type() == CV_8UC3) {
      convert(frame, frame_->data, frame_->linesize);  // straight into the encoder's frame
    } else {
      copy_planes(frame);
    }
    frame_->pts = next_pts_++;
    frame_->quality = codec_->global_quality;  // the fixed quantizer, where one is set
    check(avcodec_send_frame(codec_.get(), frame_.get()),
          encoder_name_ + " does not take the frame");
    drain();
  }

  void finish() override {
    check(avcodec_send_frame(codec_.get(), nullptr), encoder_name_ + " does not flush");
    drain();
    check(av_write_trailer(format_.get()), "cannot complete the MP4");
    avio_flush(format_->pb);
    check(format_->pb->error, "cannot write the file");
    check(avio_closep(&format_->pb), "cannot close the file");
  }

 private:
  [[noreturn]] void fail(const std::string& what, int code) const {
    throw std::runtime_error("video " + path_ + ": " + what + " (" + av_error_text(code) + ")");
  }
  void check(int code, const std::string& what) const {
    if (code < 0) fail(what, code);
  }
  static void open_check(int code, const std::string& what) {
    if (code < 0) throw std::runtime_error(what + " (" + av_error_text(code) + ")");
  }

  // BGR `frame` to yuv420p planes (Y, U, V) of the given strides.
  void convert(const cv::Mat& frame, std::uint8_t* const planes[], const int strides[]) {
    if (frame.type() != CV_8UC3 || frame.cols != size_.width || frame.rows != size_.height) {
      fail("a frame not 8-bit BGR of the video's size", AVERROR(EINVAL));
    }
    const std::uint8_t* const source[] = {frame.data};
    const int source_stride[] = {static_cast<int>(frame.step[0])};
    const int rows = sws_scale(sws_.get(), source, source_stride, 0, size_.height, planes, strides);
    if (rows != size_.height) fail("BGR -> yuv420p conversion", rows < 0 ? rows : AVERROR_BUG);
  }

  // The I420 Mat's planes (Y, then U and V at half size, each packed) into the frame's, whose
  // rows may be padded.
  void copy_planes(const cv::Mat& i420) {
    const int w = size_.width;
    const int h = size_.height;
    if (i420.type() != CV_8UC1 || i420.cols != w || i420.rows != h * 3 / 2 ||
        !i420.isContinuous()) {
      fail("a frame neither BGR nor I420 of the video's size", AVERROR(EINVAL));
    }
    const std::uint8_t* plane = i420.data;
    for (int p = 0; p < 3; ++p) {
      const int pw = p == 0 ? w : w / 2;
      const int ph = p == 0 ? h : h / 2;
      for (int r = 0; r < ph; ++r) {
        std::copy_n(plane + static_cast<std::ptrdiff_t>(r) * pw, pw,
                    frame_->data[p] + static_cast<std::ptrdiff_t>(r) * frame_->linesize[p]);
      }
      plane += static_cast<std::ptrdiff_t>(pw) * ph;
    }
  }

  // Hands every packet the encoder has ready to the muxer.
  void drain() {
    for (;;) {
      const int received = avcodec_receive_packet(codec_.get(), packet_.get());
      if (received == AVERROR(EAGAIN) || received == AVERROR_EOF) return;
      check(received, encoder_name_ + " fails to encode");
      av_packet_rescale_ts(packet_.get(), codec_->time_base, stream_->time_base);
      packet_->stream_index = stream_->index;
      // Takes the packet's data and leaves the packet blank.
      check(av_interleaved_write_frame(format_.get(), packet_.get()), "cannot write the file");
    }
  }

  std::string path_;
  cv::Size size_;
  std::string encoder_name_;
  std::unique_ptr<AVFormatContext, FormatDeleter> format_;
  std::unique_ptr<AVCodecContext, CodecDeleter> codec_;
  std::unique_ptr<AVFrame, FrameDeleter> frame_;
  std::unique_ptr<AVPacket, PacketDeleter> packet_;
  std::unique_ptr<SwsContext, SwsDeleter> sws_;
  AVStream* stream_ = nullptr;  // owned by format_
  std::int64_t next_pts_ = 0;
};

}  // namespace

std::unique_ptr<FrameSink> open_libav_mp4(const std::string& path, cv::Size size, double fps,
                                          Mp4Codec codec, const VideoSettings& settings) {
  return std::make_unique<LibavMp4>(path, size, fps, codec, settings);
}

}  // namespace cobuild::render::detail
