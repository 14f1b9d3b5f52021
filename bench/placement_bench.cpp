// The placement tool on the paper testbed scenario (`testbed`: 4 sensors, UR10e, 8 robot pose
// samples over its pick-and-place cycle) at 5 cm:
//   ./build/bin/placement_bench --benchmark_counters_tabular=true
// Setup = simulator scene + robot model + 8 posed occupancies and warning zones + static
// scene voxels + accessibility; Report = rendering every sensor at every sample, the
// projective observation kernel, the statistics and the single-fault view; Full = both
// plus the six pictures and the CSV (what `cellguard placement --out DIR` does).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "placement/tool.hpp"

namespace cellguard::placement {
namespace {

void BM_PlacementSetup(benchmark::State& state) {
  const sim::Scenario sc = load_placement_input("testbed", 0.01 * double(state.range(0)));
  for (auto _ : state) {
    PlacementWorld world(sc);
    benchmark::DoNotOptimize(world.samples().size());
  }
}
BENCHMARK(BM_PlacementSetup)->Arg(5)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PlacementReport(benchmark::State& state) {
  const PlacementWorld world(load_placement_input("testbed", 0.01 * double(state.range(0))));
  for (auto _ : state) {
    const PlacementReport r = report_for(world);
    benchmark::DoNotOptimize(r.stats.share_ge[1]);
  }
  state.counters["samples"] = double(world.samples().size());
}
BENCHMARK(BM_PlacementReport)->Arg(5)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PlacementFull(benchmark::State& state) {
  const sim::Scenario sc = load_placement_input("testbed", 0.05);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "cellguard_placement_bench";
  std::filesystem::create_directories(dir);
  for (auto _ : state) {
    const PlacementWorld world(sc);
    const PlacementReport r = report_for(world);
    write_stats_csv(dir / "placement_stats.csv", r);
    write_pictures(dir, r);
    benchmark::DoNotOptimize(summary_markdown(r).size());
  }
}
BENCHMARK(BM_PlacementFull)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PlacementSuggest(benchmark::State& state) {
  const PlacementWorld world(load_placement_input("testbed", 0.05));
  SuggestOptions o;
  o.sensors = 4;
  for (auto _ : state) {
    const SuggestResult r = suggest_for(world, o);
    benchmark::DoNotOptimize(r.score.warning_ge2);
    state.counters["candidates"] = r.candidates;
  }
}
BENCHMARK(BM_PlacementSuggest)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace cellguard::placement

BENCHMARK_MAIN();
