// Background stage per cycle on the paper testbed scenario: robot removal mask + background
// subtraction + accessibility (+ the shadow tracker), at 5 cm and 2 cm.
//   ./build/bin/background_bench --benchmark_counters_tabular=true
// Frames come from the simulator and fusion (not timed): the first learn_frames cycles
// learn the background, the next kCycles are replayed round-robin by the timed loops.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <vector>

#include "background/foreground.hpp"
#include "background/robot_occupancy.hpp"
#include "background/shadow_tracker.hpp"
#include "background/support.hpp"
#include "fusion/fuse.hpp"
#include "robot/occupancy.hpp"
#include "sim/simulator.hpp"

namespace cellguard::background {
namespace {

constexpr int kCycles = 40;

struct Recorded {
  BitGrid occupied, free, unknown, robots_posed;
};

struct Scene {
  WorkcellConfig cfg;
  BackgroundModel model;
  std::vector<Recorded> cycles;
  double period_s = 0.05;
};

// Simulates the testbed scenario without its worker (the robot working alone, the worst
// case for self-occlusion) at the given voxel size.
std::unique_ptr<Scene> make_scene(double voxel_m) {
  sim::Scenario sc = sim::testbed_scenario();
  sc.people.clear();
  set_voxel_size(sc.workcell, voxel_m);
  auto scene = std::make_unique<Scene>();
  scene->cfg = sc.workcell;
  const WorkcellConfig& cfg = scene->cfg;
  const GridGeometry g = cfg.grid();
  sim::Simulator simulator(std::move(sc), sim::SimulatorOptions{false, false});
  fusion::FusionModel fm(cfg);
  fusion::FusionBuffers fb(fm);
  fusion::FusedGrid fused(fm);
  std::vector<RobotModel> robots;
  for (const RobotConfig& rc : cfg.robots) robots.push_back(RobotModel::load(rc, g));
  std::vector<RobotData> data;
  for (const RobotModel& m : robots) data.emplace_back(m);
  CycleInput in;
  std::vector<const DepthFrame*> frames(cfg.sensors.size(), nullptr);
  BackgroundLearner learner(cfg);
  BitGrid moving(g), fixed(g);
  for (int c = 0; c < cfg.background.learn_frames + kCycles && simulator.next(in); ++c) {
    for (size_t i = 0; i < frames.size(); ++i) frames[i] = in.sensors[i].present ? &in.sensors[i].frame : nullptr;
    fusion::fuse(fm, frames, fb, fused);
    Recorded r{BitGrid(g), BitGrid(g), BitGrid(g), BitGrid(g)};
    fusion::classify(fused, cfg.fusion, r.occupied, r.free, r.unknown);
    for (size_t k = 0; k < robots.size(); ++k) {
      if (!in.robots[k].present) continue;
      if (c < cfg.background.learn_frames)
        add_fixed_and_moving_occupancy(robots[k], in.robots[k].q, data[k], fixed, moving);
      forward_kinematics(robots[k], in.robots[k].q, data[k]);
      add_posed_occupancy(robots[k], data[k], r.robots_posed);
    }
    if (c < cfg.background.learn_frames) learner.add_frame(r.occupied, r.free);
    else scene->cycles.push_back(std::move(r));
    if (c + 1 == cfg.background.learn_frames) scene->model = learner.finish(moving, fixed);
  }
  scene->period_s = cfg.timing.sensor_period_s;
  return scene;
}

const Scene& scene_at(double voxel_m) {
  static std::map<double, std::unique_ptr<Scene>> cache;
  auto& s = cache[voxel_m];
  if (!s) s = make_scene(voxel_m);
  return *s;
}

double voxel_of(const benchmark::State& state) { return state.range(0) / 100.0; }

// The whole per-cycle background stage as the runtime calls it.
void BM_BackgroundStage(benchmark::State& state) {
  const Scene& s = scene_at(voxel_of(state));
  const GridGeometry g = s.cfg.grid();
  RobotRemovalMask removal(s.cfg);
  ShadowTracker tracker(s.cfg);
  Foreground fg(g);
  BitGrid mask(g);
  size_t i = 0;
  int64_t fg_voxels = 0;
  for (auto _ : state) {
    const Recorded& r = s.cycles[i++ % s.cycles.size()];
    removal.build(r.robots_posed, mask);
    tracker.update(s.model, r.occupied, r.free, r.unknown, mask, s.period_s, fg);
    fg_voxels = fg.all.count();
    benchmark::DoNotOptimize(fg.all.words());
  }
  state.counters["voxels"] = double(g.voxel_count());
  state.counters["fg_voxels"] = double(fg_voxels);
}

// The runtime's whole background stage per cycle (SafetyCycle::stage_background): mask,
// foreground + accessibility + tracker, then the grounded-person filter (support).
void BM_BackgroundStageWithSupport(benchmark::State& state) {
  const Scene& s = scene_at(voxel_of(state));
  const GridGeometry g = s.cfg.grid();
  RobotRemovalMask removal(s.cfg);
  ShadowTracker tracker(s.cfg);
  SupportFilter support(g, s.cfg.people, s.cfg.access_faces);
  Foreground fg(g);
  BitGrid mask(g);
  size_t i = 0;
  int64_t unobserved = 0;
  for (auto _ : state) {
    const Recorded& r = s.cycles[i++ % s.cycles.size()];
    removal.build(r.robots_posed, mask);
    tracker.update(s.model, r.occupied, r.free, r.unknown, mask, s.period_s, fg);
    support.apply(fg.all, fg.unobserved);
    fg.all.copy_from(fg.observed);
    fg.all |= fg.unobserved;
    unobserved = fg.unobserved.count();
    benchmark::DoNotOptimize(fg.all.words());
  }
  state.counters["unobserved"] = double(unobserved);
}

// The grounded-person filter alone, on the tracker's output of each recorded cycle.
void BM_SupportFilter(benchmark::State& state) {
  const Scene& s = scene_at(voxel_of(state));
  const GridGeometry g = s.cfg.grid();
  RobotRemovalMask removal(s.cfg);
  ShadowTracker tracker(s.cfg);
  BitGrid mask(g);
  std::vector<Foreground> inputs;
  for (const Recorded& r : s.cycles) {
    removal.build(r.robots_posed, mask);
    inputs.emplace_back(g);
    tracker.update(s.model, r.occupied, r.free, r.unknown, mask, s.period_s, inputs.back());
  }
  SupportFilter support(g, s.cfg.people, s.cfg.access_faces);
  BitGrid unobserved(g);
  size_t i = 0;
  for (auto _ : state) {
    const Foreground& in = inputs[i++ % inputs.size()];
    unobserved.copy_from(in.unobserved);
    support.apply(in.all, unobserved);
    benchmark::DoNotOptimize(unobserved.words());
  }
  state.counters["rounds"] = double(support.last_rounds());
}

// The paper's stage without the tracker: removal mask + subtraction + accessibility.
void BM_RemovalAndForeground(benchmark::State& state) {
  const Scene& s = scene_at(voxel_of(state));
  const GridGeometry g = s.cfg.grid();
  RobotRemovalMask removal(s.cfg);
  ForegroundBuffers buffers(g);
  Foreground fg(g);
  BitGrid mask(g);
  size_t i = 0;
  for (auto _ : state) {
    const Recorded& r = s.cycles[i++ % s.cycles.size()];
    removal.build(r.robots_posed, mask);
    compute_foreground(s.model, r.occupied, r.unknown, mask, buffers, fg);
    benchmark::DoNotOptimize(fg.all.words());
  }
  state.counters["sweeps"] = double(buffers.access.sweeps);
}

void BM_AccessibleSpace(benchmark::State& state) {
  const Scene& s = scene_at(voxel_of(state));
  const GridGeometry g = s.cfg.grid();
  BitGrid passable(s.cycles[0].occupied), out(g);
  passable |= s.model.background();
  passable.invert();
  AccessBuffers buffers(g);
  for (auto _ : state) {
    accessible_space(passable, s.model.access_faces(), buffers, out);
    benchmark::DoNotOptimize(out.words());
  }
  state.counters["sweeps"] = double(buffers.sweeps);
}

void BM_RobotRemovalMask(benchmark::State& state) {
  const Scene& s = scene_at(voxel_of(state));
  RobotRemovalMask removal(s.cfg);
  BitGrid mask(s.cfg.grid());
  size_t i = 0;
  for (auto _ : state) {
    removal.build(s.cycles[i++ % s.cycles.size()].robots_posed, mask);
    benchmark::DoNotOptimize(mask.words());
  }
}

BENCHMARK(BM_BackgroundStage)->Arg(5)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BackgroundStageWithSupport)->Arg(5)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SupportFilter)->Arg(5)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RemovalAndForeground)->Arg(5)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AccessibleSpace)->Arg(5)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RobotRemovalMask)->Arg(5)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cellguard::background

BENCHMARK_MAIN();
