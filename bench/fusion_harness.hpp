#pragma once
// Head-to-head of cellguard's fusion with OctoMap on identical frames, shared by
// bench/fusion_bench.cpp (Google Benchmark) and `cellguard bench fusion`. Header-only so
// the CLI and the benchmark executable need no extra library.
#include <octomap/octomap.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <string>
#include <vector>

#include "core/bit_grid.hpp"
#include "fusion/fuse.hpp"
#include "sensors/point_cloud.hpp"
#include "../tests/fusion/synthetic_scene.hpp"

namespace cellguard::fusion_bench {

struct FrameSet {
  std::string source;                      // "synthetic" or "simulator"
  std::vector<DepthFrame> frames;          // one per sensor
  std::vector<const DepthFrame*> ptrs;
};

// Analytic frames of the default scene (floor + boxes) from every sensor of cfg.
inline FrameSet synthetic_frames(const WorkcellConfig& cfg) {
  FrameSet f;
  f.source = "synthetic";
  for (size_t i = 0; i < cfg.sensors.size(); ++i)
    f.frames.push_back(synthetic::render(cfg.sensors[i], int(i), synthetic::default_scene()).frame);
  for (auto& fr : f.frames) f.ptrs.push_back(&fr);
  return f;
}

// World-frame points of every sensor (valid pixels), as OctoMap receives them.
struct WorldClouds {
  std::vector<octomap::Pointcloud> clouds;
  std::vector<octomap::point3d> origins;
  int64_t points = 0;
};

inline WorldClouds world_clouds(const WorkcellConfig& cfg, const FrameSet& f) {
  WorldClouds w;
  for (size_t i = 0; i < cfg.sensors.size(); ++i) {
    const SensorConfig& s = cfg.sensors[i];
    const PixelRays rays(CameraModel::from_config(s));
    PointCloud pc;
    pc.reserve_for(int64_t(s.width_px) * s.height_px);
    depth_to_points(rays, f.frames[i].depth_m, DepthRange::of(s), s.T_world_sensor, pc);
    octomap::Pointcloud oc;
    oc.reserve(size_t(pc.size()));
    for (const Vec3f& p : pc.points_m) oc.push_back(p.x(), p.y(), p.z());
    const Vec3d o = s.T_world_sensor.translation();
    w.origins.emplace_back(float(o.x()), float(o.y()), float(o.z()));
    w.clouds.push_back(std::move(oc));
    w.points += pc.size();
  }
  return w;
}

inline double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// CPU time of the whole process (all threads): on a shared, loaded machine wall time
// measures the neighbours, CPU time measures the work.
inline double cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

// One OctoMap "cycle": a fresh tree, every sensor's cloud inserted with the default
// sensor model (insertPointCloud, no max range, lazy_eval off, discretize off).
inline void octomap_cycle(octomap::OcTree& tree, const WorldClouds& w) {
  tree.clear();
  for (size_t i = 0; i < w.clouds.size(); ++i) tree.insertPointCloud(w.clouds[i], w.origins[i]);
}

struct Agreement {
  int64_t both_observed = 0, same = 0;  // voxels both call occupied or free; of them equal
  int64_t cg_occupied = 0, om_occupied = 0, occupied_both = 0;
  int64_t cg_free = 0, om_free = 0, free_both = 0;
};

// Classifies every grid voxel centre in the OctoMap tree and compares with cellguard.
inline Agreement compare_with_octomap(const fusion::FusedGrid& g, const FusionConfig& fc, const octomap::OcTree& tree) {
  const GridGeometry& geo = g.geometry();
  BitGrid occ(geo), fr(geo), unk(geo);
  fusion::classify(g, fc, occ, fr, unk);
  Agreement a;
  for (int z = 0; z < geo.nz(); ++z)
    for (int y = 0; y < geo.ny(); ++y)
      for (int x = 0; x < geo.nx(); ++x) {
        const Vec3d c = geo.center_of({x, y, z});
        const octomap::OcTreeNode* n = tree.search(c.x(), c.y(), c.z());
        const int om = n ? (tree.isNodeOccupied(n) ? 2 : 1) : 0;
        const int cg = occ.test(x, y, z) ? 2 : fr.test(x, y, z) ? 1 : 0;
        a.cg_occupied += cg == 2, a.om_occupied += om == 2, a.occupied_both += cg == 2 && om == 2;
        a.cg_free += cg == 1, a.om_free += om == 1, a.free_both += cg == 1 && om == 1;
        if (cg && om) ++a.both_observed, a.same += cg == om;
      }
  return a;
}

struct Result {
  double voxel_size_m = 0;
  int64_t points_per_frame = 0;
  double octomap_ms = 0, cellguard_ms = 0, raycast_ms = 0, ratio = 0;  // wall clock; ratio of CPU times
  double octomap_cpu_ms = 0, cellguard_cpu_ms = 0, raycast_cpu_ms = 0, wall_ratio = 0;
  int64_t octomap_bytes = 0, cellguard_bytes = 0;
  Agreement agreement;
};

struct Options {
  int threads = 2;
  int cellguard_reps = 30;
  int octomap_reps = 2;
  bool with_raycast = true;
};

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

inline Result run_resolution(WorkcellConfig cfg, double voxel_m, const FrameSet& frames, const Options& opt) {
  set_voxel_size(cfg, voxel_m);
  Result r;
  r.voxel_size_m = voxel_m;
  const WorldClouds w = world_clouds(cfg, frames);
  r.points_per_frame = w.points;
  octomap::OcTree tree(voxel_m);
  {
    std::vector<double> t, c;
    for (int i = 0; i < opt.octomap_reps; ++i) {
      const double t0 = now_ms(), c0 = cpu_ms();
      octomap_cycle(tree, w);
      t.push_back(now_ms() - t0);
      c.push_back(cpu_ms() - c0);
    }
    r.octomap_ms = median(t);
    r.octomap_cpu_ms = median(c);
    r.octomap_bytes = int64_t(tree.memoryUsage());
  }
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, size_t(std::max(1, opt.threads)));
  const fusion::FusionModel model(cfg);
  fusion::FusionBuffers buffers(model);
  fusion::FusedGrid out(model);
  // Median wall time and mean CPU time (all threads) per cycle.
  auto time_integrator = [&](Integrator integ, int reps, double& cpu) {
    std::vector<double> t;
    fusion::fuse(model, frames.ptrs, buffers, out, integ);  // warm up
    const double c0 = cpu_ms();
    for (int i = 0; i < reps; ++i) {
      const double t0 = now_ms();
      fusion::fuse(model, frames.ptrs, buffers, out, integ);
      t.push_back(now_ms() - t0);
    }
    cpu = (cpu_ms() - c0) / reps;
    return median(t);
  };
  if (opt.with_raycast) r.raycast_ms = time_integrator(Integrator::raycast, 3, r.raycast_cpu_ms);
  r.cellguard_ms = time_integrator(Integrator::projective, opt.cellguard_reps, r.cellguard_cpu_ms);
  r.ratio = r.octomap_cpu_ms / r.cellguard_cpu_ms;
  r.wall_ratio = r.octomap_ms / r.cellguard_ms;
  r.cellguard_bytes = buffers.memory_bytes() + out.log_odds.size() * int64_t(sizeof(float) + 1);
  r.agreement = compare_with_octomap(out, cfg.fusion, tree);
  return r;
}

}  // namespace cellguard::fusion_bench
