// SPDX-License-Identifier: MIT
// Frames per second of the OSMesa renderer at 800 x 800 and 1600 x 1600, against PNG encoding
// alone of the same pixels (and render + encode, the cost of one frame file without worker threads).
// CPU time is the whole process, llvmpipe's own rasteriser threads included, because the shared
// build machine makes wall time noisy.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "bristle/render/render.h"

namespace {

using bristle::Status;
using namespace bristle::render;

/// A paper-sized swarm (20 robots, 0.25 diameter, 10 x 10 room) with trails and a target circle.
Scene PaperScene() {
  Scene scene;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(0.5, 9.5);
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159);
  scene.beacons.push_back({"P", 5.0, 5.0, 3.0, 0.4});
  for (int i = 0; i < 20; ++i) {
    const double x = pos(rng);
    const double y = pos(rng);
    const double h = angle(rng);
    scene.robots.push_back({x, y, h, static_cast<Status>(i % 6)});
    std::vector<Point> trail;
    for (int k = 20; k > 0; --k) trail.push_back({x - 0.05 * k * std::cos(h), y - 0.05 * k * std::sin(h)});
    scene.trails.push_back(trail);
  }
  scene.round = 1234;
  return scene;
}

FrameStyle StyleOf(int size) {
  FrameStyle style;
  style.width = size;
  style.height = size;
  return style;
}

/// Renders the paper scene at range(0) pixels a side with `method` at `antialias` samples (1 = off).
void RenderWith(benchmark::State& state, AntialiasMethod method, int antialias) {
  const Scene scene = PaperScene();
  FrameStyle style = StyleOf(static_cast<int>(state.range(0)));
  style.antialias_method = method;
  style.antialias = antialias;
  Renderer renderer;
  Image image;
  for (auto _ : state) {
    renderer.RenderInto(scene, style, image);
    benchmark::DoNotOptimize(image.pixels.data());
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(renderer.GlInfo() + ", samples drawn " + std::to_string(renderer.EffectiveSamples(style)));
}

/// The default: edge coverage at the frame's own size.
void BM_Render(benchmark::State& state) { RenderWith(state, FrameStyle{}.antialias_method, FrameStyle{}.antialias); }
BENCHMARK(BM_Render)->Arg(800)->Arg(1600)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

void BM_RenderSupersample(benchmark::State& state) { RenderWith(state, AntialiasMethod::Supersample, 4); }
BENCHMARK(BM_RenderSupersample)
    ->Arg(800)
    ->Arg(1600)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

void BM_RenderMultisample(benchmark::State& state) { RenderWith(state, AntialiasMethod::Multisample, 4); }
BENCHMARK(BM_RenderMultisample)->Arg(800)->Arg(1600)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

void BM_RenderNoAntialias(benchmark::State& state) { RenderWith(state, AntialiasMethod::Coverage, 1); }
BENCHMARK(BM_RenderNoAntialias)->Arg(800)->Arg(1600)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

/// A crowd: range(0) robots in a room sized for about 10% floor cover, at 1600 x 1600.
void BM_RenderCrowd(benchmark::State& state) {
  Scene scene;
  const auto count = static_cast<int>(state.range(0));
  scene.room_size = std::sqrt(count * 0.25 * 0.25 / 0.1);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> pos(0.2, scene.room_size - 0.2);
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159);
  for (int i = 0; i < count; ++i) scene.robots.push_back({pos(rng), pos(rng), angle(rng), static_cast<Status>(i % 3)});
  const FrameStyle style = StyleOf(1600);
  Renderer renderer;
  Image image;
  for (auto _ : state) {
    renderer.RenderInto(scene, style, image);
    benchmark::DoNotOptimize(image.pixels.data());
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderCrowd)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

/// PNG encoding alone of a rendered frame, at compression level range(1).
void BM_EncodePng(benchmark::State& state) {
  const FrameStyle style = StyleOf(static_cast<int>(state.range(0)));
  const Image image = Renderer().Render(PaperScene(), style);
  std::size_t bytes = 0;
  for (auto _ : state) {
    const auto png = EncodePng(image, static_cast<int>(state.range(1)));
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["png_kB"] = static_cast<double>(bytes) / 1024.0;
}
BENCHMARK(BM_EncodePng)->Args({800, 1})->Args({1600, 1})->Args({800, 6})->Args({1600, 6})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

/// Render then encode on one thread: a frame file's whole cost when nothing overlaps.
void BM_RenderAndEncode(benchmark::State& state) {
  const Scene scene = PaperScene();
  const FrameStyle style = StyleOf(static_cast<int>(state.range(0)));
  Renderer renderer;
  Image image;
  for (auto _ : state) {
    renderer.RenderInto(scene, style, image);
    const auto png = EncodePng(image, style.png_compression);
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderAndEncode)->Arg(800)->Arg(1600)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

/// The FrameWriter pipeline: frames submitted as fast as they are taken, rendered and written as
/// PNG files by range(1) worker threads; the rate a run's frames can reach with nothing else to do.
// Frames per writer: a writer starts its worker threads, and each thread makes its GL context
// and framebuffers on its first frame, as in a run; 16 frames let that start-up dominate.
constexpr int kFramesPerWriter = 96;

void BM_FrameWriter(benchmark::State& state) {
  const Scene scene = PaperScene();
  const auto folder = std::filesystem::temp_directory_path() / "bristle_bench_frames";
  std::int64_t frames = 0;
  for (auto _ : state) {
    FrameWriterOptions options;
    options.folder = folder;
    options.style = StyleOf(static_cast<int>(state.range(0)));
    options.threads = static_cast<int>(state.range(1));
    FrameWriter writer(options);
    for (int i = 0; i < kFramesPerWriter; ++i) writer.Submit(scene);
    writer.Finish();
    frames += kFramesPerWriter;
  }
  std::filesystem::remove_all(folder);
  state.counters["fps"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FrameWriter)->Args({800, 1})->Args({800, 2})->Args({1600, 2})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
