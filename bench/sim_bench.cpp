// Simulator speed: one 4-sensor frame set of the default scenario (target <= 50 ms on 2 cores,
// CPU column = process CPU time over all threads, so on a loaded machine CPU / 2 bounds the
// wall time two idle cores would take),
// faster than the sensors' real time at 20 Hz), and each modality alone.
#include <benchmark/benchmark.h>

#include <memory>

#include "sim/simulator.hpp"

namespace {

using cellguard::DepthFrame;
using namespace cellguard::sim;

Simulator& default_sim() {
  static std::unique_ptr<Simulator> sim = std::make_unique<Simulator>(default_scenario(), SimulatorOptions{false, false});
  return *sim;
}

// All four sensors at a moment when the worker is next to the robot.
void BM_DefaultScenarioFrameSet(benchmark::State& state) {
  Simulator& sim = default_sim();
  std::vector<DepthFrame> frames(4);
  uint64_t seq = 0;
  for (auto _ : state) {
    for (int s = 0; s < 4; ++s) sim.render_frame(s, 14.0 + 0.001 * double(seq % 7), seq, frames[size_t(s)]);
    ++seq;
    benchmark::DoNotOptimize(frames[0].depth_m.data());
  }
}
BENCHMARK(BM_DefaultScenarioFrameSet)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

void BM_RangeFrame(benchmark::State& state) {
  Simulator& sim = default_sim();
  DepthFrame f;
  uint64_t seq = 0;
  for (auto _ : state) sim.render_frame(0, 14.0, seq++, f);
}
BENCHMARK(BM_RangeFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

void BM_StereoFrame(benchmark::State& state) {
  Simulator& sim = default_sim();
  DepthFrame f;
  uint64_t seq = 0;
  for (auto _ : state) sim.render_frame(2, 14.0, seq++, f);
}
BENCHMARK(BM_StereoFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

// One FrameSource cycle (renders only the frames that are new at the cycle time).
void BM_SimulatorCycle(benchmark::State& state) {
  Simulator sim(default_scenario(), SimulatorOptions{false, false});
  cellguard::CycleInput in;
  for (auto _ : state) {
    if (!sim.next(in)) state.SkipWithError("scenario ended");
  }
}
BENCHMARK(BM_SimulatorCycle)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime()->Iterations(20);

}  // namespace

BENCHMARK_MAIN();
