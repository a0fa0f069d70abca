// H.264 or MPEG-4 part 2 in MP4 through FFmpeg's libraries: BGR -> yuv420p (yuv420.hpp) into
// reference-counted frames the encoder takes without a copy, the encoder (libx264 or FFmpeg's
// mpeg4) through libavcodec's send_frame/receive_packet API, libavformat's MP4 muxer.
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
}

#include "frame_sink.hpp"
#include "yuv420.hpp"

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

// A yuv420p frame in libavcodec's reference-counted buffers.
struct YuvFrame final : Encoder::Converted {
  std::unique_ptr<AVFrame, FrameDeleter> frame;
};

class LibavMp4 final : public Encoder {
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
    // bgr_to_yuv420p's conversion: BT.601 matrix, limited range.
    codec_->colorspace = AVCOL_SPC_SMPTE170M;
    codec_->color_range = AVCOL_RANGE_MPEG;
    codec_->framerate = frame_rate;
    codec_->time_base = av_inv_q(frame_rate);  // one tick per frame
    // A keyframe every 10 s of video.
    codec_->gop_size = static_cast<int>(std::clamp(10.0 * fps, 1.0, 1000.0));
    codec_->thread_count = settings.threads;
    if (settings.sliced_threads) codec_->thread_type = FF_THREAD_SLICE;
    if ((format_->oformat->flags & AVFMT_GLOBALHEADER) != 0) {
      codec_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    }
    Options codec_options;
    std::string opened_with;
    if (codec == Mp4Codec::h264) {
      codec_options.set("preset", settings.preset);
      if (!settings.tune.empty()) codec_options.set("tune", settings.tune);
      const bool constant_qp = settings.qp >= 0;
      const std::string rate = constant_qp ? "qp" : "crf";
      const std::string value = std::to_string(constant_qp ? settings.qp : settings.crf);
      codec_options.set(rate.c_str(), value);
      opened_with = " with preset '" + settings.preset + "'" +
                    (settings.tune.empty() ? "" : " tune '" + settings.tune + "'") + " " + rate +
                    " " + value;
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

    packet_.reset(av_packet_alloc());
    if (!packet_) throw std::bad_alloc();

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

  // Touches only `recycled` (its buffers, when the encoder still holds them, are copied first).
  std::unique_ptr<Converted> convert(const cv::Mat& frame,
                                     std::unique_ptr<Converted> recycled) override {
    if (frame.type() != CV_8UC3 || frame.cols != size_.width || frame.rows != size_.height) {
      fail("a frame not 8-bit BGR of the video's size", AVERROR(EINVAL));
    }
    std::unique_ptr<YuvFrame> yuv(static_cast<YuvFrame*>(recycled.release()));
    if (!yuv) {
      yuv = std::make_unique<YuvFrame>();
      yuv->frame.reset(av_frame_alloc());
      if (!yuv->frame) throw std::bad_alloc();
      yuv->frame->format = AV_PIX_FMT_YUV420P;
      yuv->frame->width = size_.width;
      yuv->frame->height = size_.height;
      check(av_frame_get_buffer(yuv->frame.get(), 0), "cannot allocate a yuv420p frame");
    } else {
      check(av_frame_make_writable(yuv->frame.get()), "cannot reuse a yuv420p frame");
    }
    AVFrame& out = *yuv->frame;
    bgr_to_yuv420p(frame, {out.data[0], out.data[1], out.data[2], out.linesize[0], out.linesize[1],
                           out.linesize[2]});
    return yuv;
  }

  void encode(Converted& converted) override {
    AVFrame* const frame = static_cast<YuvFrame&>(converted).frame.get();
    frame->pts = next_pts_++;
    frame->quality = codec_->global_quality;  // the fixed quantizer, where one is set
    // libavcodec takes a new reference to the frame's buffers, not a copy.
    check(avcodec_send_frame(codec_.get(), frame), encoder_name_ + " does not take the frame");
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
  std::unique_ptr<AVPacket, PacketDeleter> packet_;
  AVStream* stream_ = nullptr;  // owned by format_
  std::int64_t next_pts_ = 0;
};

}  // namespace

std::unique_ptr<Encoder> open_libav_mp4(const std::string& path, cv::Size size, double fps,
                                        Mp4Codec codec, const VideoSettings& settings) {
  return std::make_unique<LibavMp4>(path, size, fps, codec, settings);
}

}  // namespace cobuild::render::detail
