// Google Benchmark of evidence-grid fusion against OctoMap on identical frames of the
// default workcell (4 sensors). `cellguard bench fusion` prints the same comparison with
// ratios and agreement; this executable gives per-stage timings under the benchmark harness.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "fusion_harness.hpp"

namespace cellguard {
namespace {

struct Fixture {
  WorkcellConfig cfg;
  fusion_bench::FrameSet frames;
  explicit Fixture(double voxel_m) : cfg(testbed_workcell()) {
    set_voxel_size(cfg, voxel_m);
    frames = fusion_bench::synthetic_frames(cfg);
    frames.ptrs.clear();
    for (auto& f : frames.frames) frames.ptrs.push_back(&f);
  }
};

void BM_CellguardFuse(benchmark::State& state) {
  const double voxel = double(state.range(0)) / 100.0;
  const Integrator integ = state.range(1) ? Integrator::raycast : Integrator::projective;
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, size_t(state.range(2)));
  Fixture fx(voxel);
  const fusion::FusionModel model(fx.cfg);
  fusion::FusionBuffers buffers(model);
  fusion::FusedGrid out(model);
  for (auto _ : state) {
    fusion::fuse(model, fx.frames.ptrs, buffers, out, integ);
    benchmark::DoNotOptimize(out.log_odds.data());
  }
  state.SetLabel(integ == Integrator::raycast ? "raycast" : "projective");
}
BENCHMARK(BM_CellguardFuse)
    ->ArgsProduct({{5, 2}, {0}, {1, 2}})
    ->Args({5, 1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_OctomapInsert(benchmark::State& state) {
  const double voxel = double(state.range(0)) / 100.0;
  Fixture fx(voxel);
  const auto clouds = fusion_bench::world_clouds(fx.cfg, fx.frames);
  octomap::OcTree tree(voxel);
  for (auto _ : state) fusion_bench::octomap_cycle(tree, clouds);
  state.counters["points"] = double(clouds.points);
}
BENCHMARK(BM_OctomapInsert)->Arg(5)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
}  // namespace cellguard

BENCHMARK_MAIN();
