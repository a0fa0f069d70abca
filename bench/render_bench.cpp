// Cost of one video frame of the construction scene: drawing, and drawing plus encoding (H.264
// by libx264 and MPEG-4 Part 2 by FFmpeg's mpeg4 encoder, both through FFmpeg's libraries; PNG
// by libpng).
// Target (issue 21): draw + encode one 1280x720 frame <= 2.5 ms (issue 4: <= 5 ms).
//   build-render/bench/render_bench --benchmark_repetitions=5
//     --benchmark_report_aggregates_only --benchmark_out=bench/results/render_bench.json
//     --benchmark_out_format=json
#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <unistd.h>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "../tests/render/synthetic_world.hpp"
#include "cobuild/render/frame.hpp"
#include "cobuild/render/video.hpp"
#include "cobuild/sim/scene.hpp"

namespace {

namespace fs = std::filesystem;
using namespace cobuild;

const sim::Scene& construction_scene() {
  static const sim::Scene scene = sim::load_scene(COBUILD_SOURCE_DIR "/scenes/construction.toml");
  return scene;
}

// Every robot with a full sonar ring and a detection, a coalition, a step's worth of messages.
render::FrameInput busy_construction_frame() {
  const sim::Scene& scene = construction_scene();
  render::FrameInput input = render_test::busy_frame(scene.world, scene.mission);
  for (std::size_t i = 0; i < input.snapshot.robots.size(); ++i) {
    input.snapshot.robots[i].pose = scene.world.robots[i].start;
  }
  return input;
}

// Robots drift so successive frames differ the way a run's do.
void advance(render::FrameInput& input, int frame) {
  for (std::size_t i = 0; i < input.snapshot.robots.size(); ++i) {
    auto& pose = input.snapshot.robots[i].pose;
    pose.x += 0.02 * ((frame + static_cast<int>(i)) % 3 - 1);
    pose.theta += 0.01;
  }
}

fs::path scratch_video(const char* name) {
  return fs::temp_directory_path() /
         (std::string("cobuild_render_bench_") + name + "_" + std::to_string(::getpid()) + ".mp4");
}

void BM_DrawFrame1280x720(benchmark::State& state) {
  render::FrameInput input = busy_construction_frame();
  render::FrameRenderer renderer(render::DrawOptions{});
  int frame = 0;
  for (auto _ : state) {
    advance(input, frame++);
    benchmark::DoNotOptimize(renderer.draw(input).data);
  }
}

// Mean PSNR (dB) of the decoded video against the frames drawn into it: over the BGR pixels
// and over luma (BT.601 Y) alone; {0, 0} when the frame counts differ.
struct Fidelity {
  double bgr_db = 0.0;
  double luma_db = 0.0;
};
Fidelity fidelity(const std::string& path, const std::vector<cv::Mat>& drawn) {
  cv::VideoCapture capture(path, cv::CAP_FFMPEG);
  std::vector<cv::Mat> decoded;
  for (cv::Mat frame; capture.read(frame);)
    decoded.push_back(frame.clone());
  if (decoded.size() != drawn.size() || drawn.empty()) return {};
  Fidelity sum;
  for (std::size_t i = 0; i < drawn.size(); ++i) {
    sum.bgr_db += cv::PSNR(decoded[i], drawn[i]);
    cv::Mat a;
    cv::Mat b;
    cv::cvtColor(decoded[i], a, cv::COLOR_BGR2GRAY);
    cv::cvtColor(drawn[i], b, cv::COLOR_BGR2GRAY);
    sum.luma_db += cv::PSNR(a, b);
  }
  const double n = static_cast<double>(drawn.size());
  return {sum.bgr_db / n, sum.luma_db / n};
}

// One iteration encodes a batch of frames from open to the encoder's final flush and the
// completed file, and reports the batch's wall time per frame. With a background encoder the
// drawing of one frame overlaps the encoding of the one before: wall time per frame over the
// batch is the throughput. After the timing, the last batch is drawn again and compared with
// its decoded video (counters psnr_bgr_db, psnr_luma_db).
void draw_and_encode(benchmark::State& state, const std::vector<std::string>& codecs,
                     const render::VideoSettings& settings) {
  constexpr int kBatch = 48;
  render::FrameInput input = busy_construction_frame();
  render::DrawOptions options;
  render::FrameRenderer renderer(options);
  const fs::path path = scratch_video("video");
  std::string codec;
  int frame = 0;
  render::FrameInput batch_input = input;
  int batch_frame = 0;
  for (auto _ : state) {
    batch_input = input;
    batch_frame = frame;
    const auto start = std::chrono::steady_clock::now();
    {
      render::VideoFile video(path.string(), options.size, 24.0, codecs, settings);
      codec = video.codec();
      for (int i = 0; i < kBatch; ++i) {
        advance(input, frame++);
        video.write(renderer.draw(input));
      }
      video.close();
    }
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    state.SetIterationTime(elapsed.count() / kBatch);
  }
  std::vector<cv::Mat> drawn;
  for (int i = 0; i < kBatch; ++i) {
    advance(batch_input, batch_frame++);
    drawn.push_back(renderer.draw(batch_input).clone());
  }
  const Fidelity quality = fidelity(path.string(), drawn);
  state.counters["psnr_bgr_db"] = quality.bgr_db;
  state.counters["psnr_luma_db"] = quality.luma_db;
  const std::string rate = settings.qp >= 0 ? "qp " + std::to_string(settings.qp)
                                            : "crf " + std::to_string(settings.crf);
  std::string label = codec == "avc1" ? "avc1 (H.264, libx264 " + settings.preset + " " + rate + ")"
                                      : codec + " (MPEG-4 Part 2, FFmpeg mpeg4 q3)";
  if (settings.threads != 1) {
    label += ", " + std::to_string(settings.threads) + (settings.sliced_threads ? " sliced" : "") +
             " x264 threads";
  }
  label += settings.background ? ", background encoder" : ", same thread";
  state.SetLabel(label);
  fs::remove(path);
}

// What `cobuild run --video` does: H.264 (libx264 ultrafast) on a background thread.
void BM_DrawAndEncodeFrame1280x720(benchmark::State& state) {
  draw_and_encode(state, {"avc1", "mp4v"}, render::VideoSettings{});
}
// The same encoder on the drawing thread: draw, convert and encode one after the other.
void BM_DrawAndEncodeH264SameThreadFrame1280x720(benchmark::State& state) {
  render::VideoSettings settings;
  settings.background = false;
  draw_and_encode(state, {"avc1"}, settings);
}
// Two x264 threads sharing each frame's slices, beside the drawing thread.
void BM_DrawAndEncodeH264SlicedFrame1280x720(benchmark::State& state) {
  render::VideoSettings settings;
  settings.threads = 2;
  settings.sliced_threads = true;
  draw_and_encode(state, {"avc1"}, settings);
}
// x264's constant rate factor instead of a constant quantizer (the default before issue 21).
void BM_DrawAndEncodeH264Crf23Frame1280x720(benchmark::State& state) {
  render::VideoSettings settings;
  settings.qp = -1;
  settings.crf = 23;
  draw_and_encode(state, {"avc1"}, settings);
}
// A slower x264 preset (smaller files) for comparison.
void BM_DrawAndEncodeH264VeryfastFrame1280x720(benchmark::State& state) {
  render::VideoSettings settings;
  settings.preset = "veryfast";
  settings.qp = -1;
  settings.crf = 23;
  draw_and_encode(state, {"avc1"}, settings);
}
// `cobuild run --video ... --codec mp4v`.
void BM_DrawAndEncodeMpeg4Frame1280x720(benchmark::State& state) {
  draw_and_encode(state, {"mp4v"}, render::VideoSettings{});
}

void BM_DrawFrameNoSensors1280x720(benchmark::State& state) {
  render::FrameInput input = busy_construction_frame();
  render::DrawOptions options;
  options.sonar = options.camera = false;
  render::FrameRenderer renderer(options);
  int frame = 0;
  for (auto _ : state) {
    advance(input, frame++);
    benchmark::DoNotOptimize(renderer.draw(input).data);
  }
}

void BM_DrawAndPngFrame1280x720(benchmark::State& state) {
  render::FrameInput input = busy_construction_frame();
  render::FrameRenderer renderer(render::DrawOptions{});
  const fs::path dir =
      fs::temp_directory_path() / ("cobuild_render_bench_png_" + std::to_string(::getpid()));
  render::prepare_frames_dir(dir.string());
  int frame = 0;
  for (auto _ : state) {
    advance(input, frame);
    render::write_png(render::frame_png_path(dir.string(), frame % 8), renderer.draw(input));
    ++frame;
  }
  fs::remove_all(dir);
}

BENCHMARK(BM_DrawFrame1280x720)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DrawFrameNoSensors1280x720)->Unit(benchmark::kMillisecond);
// Encode rows: manual time is per frame, so 0.1 s of it is ~20 batches (~1000 frames) a repetition.
BENCHMARK(BM_DrawAndEncodeFrame1280x720)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->MinTime(0.1);
BENCHMARK(BM_DrawAndEncodeH264SameThreadFrame1280x720)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->MinTime(0.1);
BENCHMARK(BM_DrawAndEncodeH264SlicedFrame1280x720)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->MinTime(0.1);
BENCHMARK(BM_DrawAndEncodeH264Crf23Frame1280x720)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->MinTime(0.1);
BENCHMARK(BM_DrawAndEncodeH264VeryfastFrame1280x720)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->MinTime(0.1);
BENCHMARK(BM_DrawAndEncodeMpeg4Frame1280x720)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->MinTime(0.1);
BENCHMARK(BM_DrawAndPngFrame1280x720)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
