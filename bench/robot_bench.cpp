// Robot module benchmarks: posing and worst-case danger zone (every joint at full speed)
// for the UR10e and the Panda at 5 cm and 2 cm fused voxels, with zone voxel counts.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>
#include <random>

#include "robot/danger_zone.hpp"
#include "robot/occupancy.hpp"
#include "robot/zone_property.hpp"

namespace cellguard {
namespace {

const RobotModel& bench_model(const std::string& name, double voxel_m) {
  static std::map<std::pair<std::string, double>, RobotModel> cache;
  auto key = std::make_pair(name, voxel_m);
  auto it = cache.find(key);
  if (it == cache.end()) {
    RobotConfig c = robot_config_for(std::filesystem::path(CELLGUARD_SHARED_DIR) / "data/robots" / name / "robot.urdf",
                                     6.0, name);
    c.T_world_base = pose_from_xyz_rpy({0, 0, 0.6}, {0, 0, 0});
    // The paper's testbed: 4 m x 4 m x 2 m.
    it = cache.emplace(key, RobotModel::load(c, GridGeometry({-2, -2, 0}, {2, 2, 2}, voxel_m))).first;
  }
  return it->second;
}

// A typical working pose and every joint at +v_max.
void state(const RobotModel& m, std::vector<double>& q, std::vector<double>& qd) {
  q.assign(size_t(m.dof()), 0.0);
  qd.assign(size_t(m.dof()), 0.0);
  for (int d = 0; d < m.dof(); ++d) {
    const Joint& j = m.joints()[size_t(m.dof_joints()[size_t(d)])];
    q[size_t(d)] = j.bounded() ? 0.5 * (j.lower + j.upper) + 0.1 * (j.upper - j.lower) : 0.3;
    qd[size_t(d)] = j.max_velocity;
  }
  if (m.urdf_name().rfind("ur", 0) == 0) q = {0.3, -1.2, 1.3, -1.5, -1.57, 0.2};
}

// 32-bit FNV-1a of the zone's words (exact in a double counter): a changed bit shows.
uint32_t zone_hash(const BitGrid& g) {
  uint32_t h = 2166136261u;
  const int64_t n = int64_t(g.words_per_row()) * g.geometry().ny() * g.geometry().nz();
  for (int64_t i = 0; i < n; ++i)
    for (int b = 0; b < 64; b += 8) h = (h ^ uint32_t((g.words()[i] >> b) & 0xffu)) * 16777619u;
  return h;
}

void BM_Posing(benchmark::State& st, const std::string& name, double voxel_m) {
  const RobotModel& m = bench_model(name, voxel_m);
  RobotData d(m);
  BitGrid out(m.fused_grid());
  std::vector<double> q, qd;
  state(m, q, qd);
  for (auto _ : st) {
    posed_occupancy(m, q, d, out);
    benchmark::DoNotOptimize(out.words());
  }
  int64_t points = 0;
  for (const Link& l : m.links()) points += int64_t(l.voxels.points_m.size());
  st.counters["voxels"] = double(out.count());
  st.counters["points"] = double(points);
}

void BM_DangerZone(benchmark::State& st, const std::string& name, double voxel_m) {
  const RobotModel& m = bench_model(name, voxel_m);
  RobotData d(m);
  BitGrid out(m.fused_grid());
  std::vector<double> q, qd;
  state(m, q, qd);
  const TimingConfig timing;
  for (auto _ : st) {
    danger_zone(m, timing, q, qd, d, out);
    benchmark::DoNotOptimize(out.words());
  }
  st.counters["zone_voxels"] = double(out.count());
  st.counters["zone_hash"] = double(zone_hash(out));
  st.counters["horizon_s"] = timing.danger_horizon_s();
  st.counters["samples"] = double(d.sweep_samples);
  st.counters["boundary_cells"] = double(d.sweep_boundary_cells);
  st.counters["shortcut_share"] = d.sweep_boundary_cells ? double(d.sweep_shortcut_cells) / double(d.sweep_boundary_cells) : 0.0;
}

// The same zone by the reference twin (the previous sweep), for a same-run comparison.
void BM_DangerZoneReference(benchmark::State& st, const std::string& name, double voxel_m) {
  const RobotModel& m = bench_model(name, voxel_m);
  RobotData d(m);
  BitGrid out(m.fused_grid()), fast(m.fused_grid());
  std::vector<double> q, qd;
  state(m, q, qd);
  const TimingConfig timing;
  for (auto _ : st) {
    reference_swept_zone(m, q, qd, timing.danger_horizon_s(), d, out);
    benchmark::DoNotOptimize(out.words());
  }
  danger_zone(m, timing, q, qd, d, fast);
  st.counters["zone_voxels"] = double(out.count());
  st.counters["fast_zone_voxels"] = double(fast.count());
  st.counters["only_in_fast"] = double(fast.count() - fast.count_and(out));
  st.counters["only_in_reference"] = double(out.count() - fast.count_and(out));
}

void BM_WarningZone(benchmark::State& st, const std::string& name, double voxel_m) {
  const RobotModel& m = bench_model(name, voxel_m);
  RobotData d(m);
  BitGrid out(m.fused_grid());
  std::vector<double> q, qd;
  state(m, q, qd);
  const TimingConfig timing;
  for (auto _ : st) {
    warning_zone(m, timing, q, qd, d, out);
    benchmark::DoNotOptimize(out.words());
  }
  st.counters["zone_voxels"] = double(out.count());
  st.counters["zone_hash"] = double(zone_hash(out));
}

// Bit-identity check over many states: one FNV-1a over the danger and warning zones of
// 24 random states (random q within the limits, random qd within +-v_max, every third
// state at +-v_max per joint) per robot and resolution. Compare the counter before and
// after a kernel change (--benchmark_filter=ZoneHashes --benchmark_format=json).
void BM_ZoneHashes(benchmark::State& st, const std::string& name, double voxel_m) {
  const RobotModel& m = bench_model(name, voxel_m);
  RobotData d(m);
  BitGrid out(m.fused_grid());
  const TimingConfig timing;
  uint32_t h = 0;
  int64_t voxels = 0;
  for (auto _ : st) {
    std::mt19937 rng(7);
    h = 2166136261u;
    voxels = 0;
    for (int s = 0; s < 24; ++s) {
      std::vector<double> q(size_t(m.dof())), qd(size_t(m.dof()));
      for (int k = 0; k < m.dof(); ++k) {
        const Joint& j = m.joints()[size_t(m.dof_joints()[size_t(k)])];
        const double lo = j.bounded() ? j.lower : -M_PI, hi = j.bounded() ? j.upper : M_PI;
        q[size_t(k)] = std::uniform_real_distribution<double>(lo, hi)(rng);
        const double u = std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
        qd[size_t(k)] = j.max_velocity * (s % 3 == 0 ? (u < 0 ? -1.0 : 1.0) : u);
      }
      for (int w = 0; w < 2; ++w) {
        if (w == 0)
          danger_zone(m, timing, q, qd, d, out);
        else
          warning_zone(m, timing, q, qd, d, out);
        h = (h ^ zone_hash(out)) * 16777619u;
        voxels += out.count();
      }
    }
  }
  st.counters["zone_hash"] = double(h);
  st.counters["zone_voxels"] = double(voxels);
}
BENCHMARK_CAPTURE(BM_ZoneHashes, ur5_5cm, "ur5", 0.05)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ZoneHashes, ur10_5cm, "ur10", 0.05)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ZoneHashes, ur5e_5cm, "ur5e", 0.05)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ZoneHashes, ur10e_5cm, "ur10e", 0.05)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ZoneHashes, panda_5cm, "franka_panda", 0.05)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ZoneHashes, abb_irb2400_5cm, "abb_irb2400", 0.05)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ZoneHashes, ur5_2cm, "ur5", 0.02)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ZoneHashes, ur10_2cm, "ur10", 0.02)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ZoneHashes, ur5e_2cm, "ur5e", 0.02)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ZoneHashes, ur10e_2cm, "ur10e", 0.02)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ZoneHashes, panda_2cm, "franka_panda", 0.02)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ZoneHashes, abb_irb2400_2cm, "abb_irb2400", 0.02)->Iterations(1)->Unit(benchmark::kMillisecond);

// The danger-zone safety property on every robot: CELLGUARD_PROPERTY_CASES cases per
// robot (default 2,000; the docs record a 100,000-case run). Counters: escapes must be 0.
void BM_ZoneProperty(benchmark::State& st, const std::string& name) {
  const char* env = std::getenv("CELLGUARD_PROPERTY_CASES");
  const int64_t cases = env ? std::atoll(env) : 2000;
  const RobotModel& m = bench_model(name, 0.05);
  ZonePropertyOptions o;
  o.profiles_per_state = 20;
  o.states = int((cases + o.profiles_per_state - 1) / o.profiles_per_state);
  o.horizon_s = TimingConfig{}.danger_horizon_s();
  o.seed = 2024;
  ZonePropertyResult r;
  for (auto _ : st) r = check_zone_property(m, o);
  st.counters["cases"] = double(r.cases);
  st.counters["posed_checks"] = double(r.checks);
  st.counters["escaped_voxels"] = double(r.escaped_voxels);
  st.counters["escaping_cases"] = double(r.escaping_cases);
}
BENCHMARK_CAPTURE(BM_ZoneProperty, ur5, "ur5")->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_ZoneProperty, ur10, "ur10")->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_ZoneProperty, ur5e, "ur5e")->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_ZoneProperty, ur10e, "ur10e")->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_ZoneProperty, panda, "franka_panda")->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_ZoneProperty, abb_irb2400, "abb_irb2400")->Iterations(1)->Unit(benchmark::kSecond);

BENCHMARK_CAPTURE(BM_Posing, ur10e_5cm, "ur10e", 0.05)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Posing, panda_5cm, "franka_panda", 0.05)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Posing, ur10e_2cm, "ur10e", 0.02)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Posing, panda_2cm, "franka_panda", 0.02)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_DangerZone, ur10e_5cm, "ur10e", 0.05)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DangerZone, panda_5cm, "franka_panda", 0.05)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DangerZone, ur10e_2cm, "ur10e", 0.02)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DangerZone, panda_2cm, "franka_panda", 0.02)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DangerZoneReference, ur10e_5cm, "ur10e", 0.05)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DangerZoneReference, panda_5cm, "franka_panda", 0.05)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DangerZoneReference, ur10e_2cm, "ur10e", 0.02)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DangerZoneReference, panda_2cm, "franka_panda", 0.02)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WarningZone, ur10e_5cm, "ur10e", 0.05)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WarningZone, panda_5cm, "franka_panda", 0.05)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cellguard

BENCHMARK_MAIN();
