// Cost of one video frame of the construction scene: drawing, and drawing plus encoding.
// Target (issue 4): draw + encode one 1280x720 frame <= 5 ms.
//   build-render/bench/render_bench --benchmark_repetitions=5
//     --benchmark_report_aggregates_only --benchmark_out=bench/results/render_bench.json
//     --benchmark_out_format=json
#include <benchmark/benchmark.h>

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

// One iteration encodes a batch of frames from open to the encoder's final flush (H.264 holds
// frames back for look-ahead), and reports the batch's wall time per frame.
void draw_and_encode(benchmark::State& state, const std::vector<std::string>& codecs) {
  constexpr int kBatch = 48;
  render::FrameInput input = busy_construction_frame();
  render::DrawOptions options;
  render::FrameRenderer renderer(options);
  const fs::path path = scratch_video("video");
  std::string codec;
  int frame = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    {
      render::VideoFile video(path.string(), options.size, 24.0, codecs);
      codec = video.codec();
      for (int i = 0; i < kBatch; ++i) {
        advance(input, frame++);
        video.write(renderer.draw(input));
      }
    }
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    state.SetIterationTime(elapsed.count() / kBatch);
  }
  state.SetLabel(codec);
  fs::remove(path);
}

// What `cobuild run --video` does: H.264 where it opens.
void BM_DrawAndEncodeFrame1280x720(benchmark::State& state) {
  draw_and_encode(state, {"avc1", "mp4v"});
}
void BM_DrawAndEncodeMpeg4Frame1280x720(benchmark::State& state) {
  draw_and_encode(state, {"mp4v"});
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
BENCHMARK(BM_DrawAndEncodeFrame1280x720)->Unit(benchmark::kMillisecond)->UseManualTime();
BENCHMARK(BM_DrawAndEncodeMpeg4Frame1280x720)->Unit(benchmark::kMillisecond)->UseManualTime();
BENCHMARK(BM_DrawAndPngFrame1280x720)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
