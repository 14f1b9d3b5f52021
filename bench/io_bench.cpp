// io costs that matter for record / replay and for the pictures: encoding and decoding one
// depth frame (16-bit PNG, millimetres) at the default sensors' sizes, and rendering a plot.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "io/depth_image.hpp"
#include "io/plot.hpp"

namespace {

using namespace cellguard;
namespace fs = std::filesystem;

Image<float> smooth_depth(int w, int h) {
  // A tilted floor plus a box and noise: compresses like a real frame, not like white noise.
  std::mt19937 rng(1);
  std::normal_distribution<float> noise(0.0f, 0.004f);
  Image<float> d(w, h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      float z = 2.0f + 2.0f * float(v) / float(h);
      if (u > w / 3 && u < w / 2 && v > h / 3 && v < 2 * h / 3) z = 1.5f;
      d.at(u, v) = z + noise(rng);
    }
  return d;
}

fs::path bench_file() { return fs::temp_directory_path() / "cellguard_io_bench.png"; }

void BM_WriteDepthPngMm(benchmark::State& state) {
  const Image<float> d = smooth_depth(int(state.range(0)), int(state.range(1)));
  for (auto _ : state) io::write_depth_png_mm(bench_file(), d);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WriteDepthPngMm)->Args({176, 144})->Args({512, 320})->Args({640, 480})->Unit(benchmark::kMillisecond);

void BM_ReadDepthPng(benchmark::State& state) {
  io::write_depth_png_mm(bench_file(), smooth_depth(int(state.range(0)), int(state.range(1))));
  Image<float> out;
  for (auto _ : state) {
    io::read_depth_image(bench_file(), io::k_units_per_m_mm, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ReadDepthPng)->Args({176, 144})->Args({512, 320})->Args({640, 480})->Unit(benchmark::kMillisecond);

void BM_RenderTimelinePlot(benchmark::State& state) {
  io::Series s{"separation", {}, {}, {}, Rgb8{31, 119, 180}, io::Style::line, 2};
  for (int i = 0; i < 600; ++i) s.x.push_back(i * 0.05), s.y.push_back(2.0 + std::sin(i * 0.02));
  io::PlotSpec spec;
  spec.title = "separation";
  spec.x_label = "time [s]";
  spec.y_label = "m";
  const io::Series series[] = {s};
  for (auto _ : state) {
    auto img = io::render_line_plot(spec, series);
    benchmark::DoNotOptimize(img.data());
  }
}
BENCHMARK(BM_RenderTimelinePlot)->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();
