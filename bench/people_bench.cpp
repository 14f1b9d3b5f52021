// Google Benchmark of one cycle of people → safety zones → per-robot checks → decisions
// on the paper testbed grid (4 × 4 × 2 m) at 5 cm and 2 cm: two person-sized blobs
// (one half hidden behind a screen, i.e. unobserved), a few noise specks below N_p, and
// a robot-sized danger zone (ball r = 0.9 m on a pedestal) inside a warning zone
// (r = 1.2 m). Single-threaded code. docs/people-and-safety.md records the numbers.
#include <benchmark/benchmark.h>

#include <cmath>

#include "people/components.hpp"
#include "people/tracker.hpp"
#include "safety/collision_check.hpp"
#include "safety/decision.hpp"
#include "safety/safety_zone.hpp"

namespace cellguard {
namespace {

void add_box(BitGrid& grid, const Vec3d& lo_m, const Vec3d& hi_m) {
  const GridGeometry& g = grid.geometry();
  const Vec3i lo = g.voxel_of(lo_m).cwiseMax(Vec3i::Zero());
  const Vec3i hi = g.voxel_of(hi_m).cwiseMin(g.dims() - Vec3i::Ones());
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) grid.set(x, y, z);
}

void add_ball(BitGrid& grid, const Vec3d& c_m, double r_m) {
  const GridGeometry& g = grid.geometry();
  for (int64_t i = 0; i < g.voxel_count(); ++i) {
    const Vec3i v = g.coords(i);
    if ((g.center_of(v) - c_m).norm() <= r_m) grid.set(v);
  }
}

// A standing person: torso, head, two legs, two arms; feet at (x, y).
void add_person(BitGrid& grid, double x, double y) {
  add_box(grid, {x - 0.2, y - 0.12, 0.85}, {x + 0.2, y + 0.12, 1.5});    // torso
  add_box(grid, {x - 0.1, y - 0.1, 1.5}, {x + 0.1, y + 0.1, 1.78});      // head
  add_box(grid, {x - 0.18, y - 0.1, 0.0}, {x - 0.03, y + 0.1, 0.85});    // legs
  add_box(grid, {x + 0.03, y - 0.1, 0.0}, {x + 0.18, y + 0.1, 0.85});
  add_box(grid, {x - 0.3, y - 0.06, 0.8}, {x - 0.2, y + 0.06, 1.45});    // arms
  add_box(grid, {x + 0.2, y - 0.06, 0.8}, {x + 0.3, y + 0.06, 1.45});
}

struct Scene {
  WorkcellConfig cfg;
  GridGeometry g;
  BitGrid foreground, observed, danger, warning;
  explicit Scene(double voxel_m, double person_distance_m) : cfg(testbed_workcell()) {
    set_voxel_size(cfg, voxel_m);
    g = cfg.grid();
    foreground = observed = danger = warning = BitGrid(g);
    // Robot on its pedestal at the origin.
    add_ball(danger, {0, 0, 1.0}, 0.9);
    add_box(danger, {-0.2, -0.2, 0.0}, {0.2, 0.2, 0.6});
    add_ball(warning, {0, 0, 1.0}, 1.2);
    warning |= danger;
    // Person A, seen; person B at the same distance, its outer half hidden behind a
    // screen (unobserved accessible space).
    add_person(foreground, person_distance_m, 0.0);
    observed |= foreground;
    BitGrid b(g);
    const double diag = person_distance_m / std::sqrt(2.0);
    add_person(b, -diag, -diag);
    BitGrid hidden(g);
    add_box(hidden, {-2.0, -2.0, 0.0}, {-diag, 2.0, 2.0});
    foreground |= b;
    b.and_not(hidden);
    observed |= b;
    // Noise specks below N_p.
    for (int i = 0; i < 20; ++i) foreground.set(g.voxel_of(Vec3d(-1.8 + 0.17 * i, 1.7, 0.3 + 0.05 * i)));
    foreground.and_not(danger);
    observed &= foreground;
  }
};

struct Pipeline {
  explicit Pipeline(const Scene& s)
      : checker(s.cfg), tracker(s.cfg.people.track_gate_m),
        decisions(std::vector<std::string>{"ur10e"}, s.cfg.safety) {}
  safety::CollisionChecker checker;
  people::Tracker tracker;
  safety::DecisionMaker decisions;
  people::ComponentBuffers component_buffers;
  std::vector<people::Component> components;
  safety::CollisionBuffers buffers;
  std::vector<safety::RobotCheck> checks;

  void cycle(const Scene& s, double t) {
    const safety::RobotZones zones{&s.danger, &s.warning, {}};
    people::find_components(s.foreground, s.observed, s.cfg.people.connectivity, s.cfg.people.min_blob_voxels,
                            component_buffers, components);
    tracker.update(t, components);
    checker.check(s.foreground, s.observed, components, component_buffers,
                  std::span<const safety::RobotZones>(&zones, 1), buffers, checks);
    decisions.update(t, checks, {});
  }
};

// Args: voxel size in cm, distance of person A's feet from the robot axis in cm.
void BM_PeopleZonesChecks(benchmark::State& state) {
  const Scene s(double(state.range(0)) / 100.0, double(state.range(1)) / 100.0);
  Pipeline p(s);
  double t = 0;
  p.cycle(s, t);  // grow the buffers
  for (auto _ : state) {
    t += 0.05;
    p.cycle(s, t);
    benchmark::DoNotOptimize(p.checks.data());
  }
  state.counters["components"] = double(p.components.size());
  state.counters["person_voxels"] = double(p.components.empty() ? 0 : p.components[0].voxel_count);
  state.counters["sep_cm"] = p.checks[0].min_danger_separation_m * 100.0;
  state.SetLabel(std::string(safety::to_string(p.checks[0].level)));
}
BENCHMARK(BM_PeopleZonesChecks)
    ->ArgsProduct({{5, 2}, {110, 160, 185}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_FindComponents(benchmark::State& state) {
  const Scene s(double(state.range(0)) / 100.0, 1.6);
  people::ComponentBuffers b;
  std::vector<people::Component> out;
  for (auto _ : state) {
    people::find_components(s.foreground, s.observed, 26, 10, b, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["runs"] = double(b.runs.size());
}
BENCHMARK(BM_FindComponents)->Arg(5)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CollisionCheck(benchmark::State& state) {
  const Scene s(double(state.range(0)) / 100.0, double(state.range(1)) / 100.0);
  Pipeline p(s);
  p.cycle(s, 0.0);
  const safety::RobotZones zones{&s.danger, &s.warning, {}};
  for (auto _ : state) {
    p.checker.check(s.foreground, s.observed, p.components, p.component_buffers,
                    std::span<const safety::RobotZones>(&zones, 1), p.buffers, p.checks);
    benchmark::DoNotOptimize(p.checks.data());
  }
  state.counters["danger_boundary_voxels"] = double(p.buffers.danger.voxel_count());
}
BENCHMARK(BM_CollisionCheck)
    ->ArgsProduct({{5, 2}, {110, 185}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The zone as a volume, for outputs (not on the decision path).
void BM_MaterializeSafetyZones(benchmark::State& state) {
  const Scene s(double(state.range(0)) / 100.0, 1.6);
  Pipeline p(s);
  p.cycle(s, 0.0);
  const safety::ZoneStencil stencil(p.checker.radius());
  BitGrid zone(s.g);
  for (auto _ : state) {
    zone.clear();
    safety::materialize_safety_zone(p.component_buffers, -1, stencil, zone);
    benchmark::DoNotOptimize(zone.words());
  }
  state.counters["zone_voxels"] = double(zone.count());
}
BENCHMARK(BM_MaterializeSafetyZones)->Arg(5)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace cellguard

BENCHMARK_MAIN();
