// Simulator speed: one 4-sensor frame set of the paper testbed scenario (target <= 50 ms on 2 cores,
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
  static std::unique_ptr<Simulator> sim = std::make_unique<Simulator>(testbed_scenario(), SimulatorOptions{false, false});
  return *sim;
}
// The same with the cameras' simple reference kernels (the speed-up's baseline, same run).
Simulator& reference_sim() {
  static std::unique_ptr<Simulator> sim = std::make_unique<Simulator>(
      testbed_scenario(), SimulatorOptions{.ground_truth = false, .truth_images = false, .reference_kernels = true});
  return *sim;
}

// All four sensors at a moment when the worker is next to the robot.
void frame_set(benchmark::State& state, Simulator& sim) {
  std::vector<DepthFrame> frames(4);
  uint64_t seq = 0;
  for (auto _ : state) {
    for (int s = 0; s < 4; ++s) sim.render_frame(s, 14.0 + 0.001 * double(seq % 7), seq, frames[size_t(s)]);
    ++seq;
    benchmark::DoNotOptimize(frames[0].depth_m.data());
  }
}
void one_frame(benchmark::State& state, Simulator& sim, int sensor) {
  DepthFrame f;
  uint64_t seq = 0;
  for (auto _ : state) sim.render_frame(sensor, 14.0, seq++, f);
}

void BM_DefaultScenarioFrameSet(benchmark::State& state) { frame_set(state, default_sim()); }
void BM_RangeFrame(benchmark::State& state) { one_frame(state, default_sim(), 0); }
void BM_StereoFrame(benchmark::State& state) { one_frame(state, default_sim(), 2); }
void BM_ReferenceFrameSet(benchmark::State& state) { frame_set(state, reference_sim()); }
void BM_ReferenceRangeFrame(benchmark::State& state) { one_frame(state, reference_sim(), 0); }
void BM_ReferenceStereoFrame(benchmark::State& state) { one_frame(state, reference_sim(), 2); }
BENCHMARK(BM_DefaultScenarioFrameSet)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_RangeFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_StereoFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_ReferenceFrameSet)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_ReferenceRangeFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_ReferenceStereoFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

// One FrameSource cycle (renders only the frames that are new at the cycle time).
void BM_SimulatorCycle(benchmark::State& state) {
  Simulator sim(testbed_scenario(), SimulatorOptions{false, false});
  cellguard::CycleInput in;
  for (auto _ : state) {
    if (!sim.next(in)) state.SkipWithError("scenario ended");
  }
}
BENCHMARK(BM_SimulatorCycle)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime()->Iterations(20);

}  // namespace

BENCHMARK_MAIN();
