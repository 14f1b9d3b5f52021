// `cellguard bench cycle`: the whole safety cycle (check, fusion, robots, background, people,
// safety, decide) on pre-rendered simulator frames, so that rendering is not timed. Frames of
// the scenario are rendered first (the robot follows its program; nobody is commanded), then
// fed to one SafetyCycle; after background learning every cycle's stage times are collected
// and reported as p50 / p99 / max per stage, at each requested voxel size in one run.
#include <fmt/format.h>

#include <iostream>

#include "app/bench_cycle.hpp"
#include "app/commands.hpp"
#include "runtime/pipeline.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace cellguard::app {

namespace {

struct CycleBenchResult {
  double voxel_size_m = 0;
  int cycles = 0;
  runtime::LatencyStats stats;
};

CycleBenchResult bench_one(const sim::Scenario& base, double voxel_m, int cycles) {
  sim::Scenario sc = base;
  set_voxel_size(sc.workcell, voxel_m);
  sc.workcell.timing.cycle_deadline_s = 1e6;  // measure; an overrun fault would change the work
  const int learn = sc.workcell.background.learn_frames;
  sc.duration_s = (learn + cycles + 2) * sc.workcell.timing.sensor_period_s;
  runtime::Pipeline pipeline(sc.workcell);
  sim::Simulator sim(std::move(sc));
  std::vector<CycleInput> inputs;
  for (CycleInput in; int(inputs.size()) < learn + cycles + 1 && sim.next(in);) inputs.push_back(in);
  runtime::SafetyCycle cycle(pipeline, std::nullopt);
  runtime::CycleReport report;
  CycleBenchResult r;
  r.voxel_size_m = voxel_m;
  r.stats.reserve(inputs.size());
  for (const auto& in : inputs) {
    cycle.step(in, report);
    if (!report.learning) r.stats.add(report.latency_ms);
  }
  r.cycles = int(r.stats.cycles());
  return r;
}

}  // namespace

std::string cycle_bench(const CycleBenchArgs& a, bool print_text) {
  const sim::Scenario base = sim::scenario_by_name(a.scenario);
  std::string json = fmt::format(R"({{"stage": "cycle", "scenario": "{}", "resolutions": [)", base.name);
  for (size_t i = 0; i < a.voxel_sizes_m.size(); ++i) {
    const CycleBenchResult r = bench_one(base, a.voxel_sizes_m[i], a.cycles);
    if (print_text) std::cout << fmt::format("voxel {:.3f} m, {} armed cycles:\n", r.voxel_size_m, r.cycles);
    json += fmt::format(R"({}{{"voxel_size_m": {}, "cycles": {}, "stages": {{)", i ? ", " : "", r.voxel_size_m, r.cycles);
    for (int s = 0; s < runtime::kStageCount; ++s) {
      const auto stage = runtime::Stage(s);
      const runtime::Percentiles p = r.stats.of(stage);
      if (print_text)
        std::cout << fmt::format("  {:<11} p50 {:8.2f} ms   p99 {:8.2f} ms   max {:8.2f} ms\n", runtime::to_string(stage),
                                 p.p50_ms, p.p99_ms, p.max_ms);
      json += fmt::format(R"({}"{}": {{"p50_ms": {:.3f}, "p99_ms": {:.3f}, "max_ms": {:.3f}}})", s ? ", " : "",
                          runtime::to_string(stage), p.p50_ms, p.p99_ms, p.max_ms);
    }
    json += "}}";
  }
  return json + "]}";
}

int run_cycle_bench(const CycleBenchArgs& a) {
  const std::string json = cycle_bench(a, !a.json);
  if (a.json) std::cout << json << "\n";
  return exit_ok;
}

}  // namespace cellguard::app
