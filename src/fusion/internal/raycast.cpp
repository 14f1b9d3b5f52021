// Ray-cast integration, the paper's method (§III-C, [2]) and the reference the projective
// integrator is tested against: for every valid pixel, a 3D DDA from the centre of
// projection along the pixel's ray. With t the z-depth along the ray (the ray is scaled
// to z = 1), a voxel the ray leaves before d - b is FREE, a voxel whose stretch of the ray
// overlaps [d - b, d + b] is OCCUPIED, the ray stops at d + b. Per sensor, occupied wins
// over free: all free marks are written first, then all hits.
#include <tbb/parallel_for.h>

#include <atomic>

#include "fusion/internal/integrators.hpp"

namespace cellguard::fusion::internal {
namespace {

struct RayFrame {
  Vec3d eye_g;          // centre of projection, grid units
  Eigen::Matrix3d R_g;  // sensor ray -> grid units
};

RayFrame ray_frame(const FusionModel& m, const SensorFusionModel& s) {
  const GridGeometry& g = m.grid();
  const double inv = 1.0 / g.voxel_size_m();
  return {(s.config.T_world_sensor.translation() - g.origin_m()) * inv, s.config.T_world_sensor.rotation() * inv};
}

inline void store(int8_t& cell, int8_t value) {
  std::atomic_ref<int8_t>(cell).store(value, std::memory_order_relaxed);
}

// Pass 1 (free) or pass 2 (hits) for pixel row v.
void trace_row(const FusionModel& m, int sensor, int v, bool hits, SensorBuffers& buf) {
  const SensorFusionModel& s = m.sensor(sensor);
  const GridGeometry& g = m.grid();
  const RayFrame f = ray_frame(m, s);
  const float* depth = buf.depth_m.data() + int64_t(v) * s.width;
  int8_t* ev = buf.evidence.data();
  for (int u = 0; u < s.width; ++u) {
    const double d = depth[u];
    if (!(d > 0.0)) continue;
    const double b = s.band(float(d));
    const Vec3d ray(((u - double(s.config.intrinsics.cx)) / s.config.intrinsics.fx),
                    ((v - double(s.config.intrinsics.cy)) / s.config.intrinsics.fy), 1.0);
    const Vec3d dir = f.R_g * ray;
    if (hits) {
      traverse_voxels(g.dims(), f.eye_g, dir, d - b, d + b, [&](int x, int y, int z, double, double) {
        store(ev[g.index(x, y, z)], s.occupied_units);
      });
    } else {
      traverse_voxels(g.dims(), f.eye_g, dir, 0.0, d - b, [&](int x, int y, int z, double, double t_out) {
        if (t_out < d - b) store(ev[g.index(x, y, z)], s.free_units);
      });
    }
  }
}

}  // namespace

void integrate_raycast(const FusionModel& m, std::span<const int> active, FusionBuffers& buffers) {
  for (const int sensor : active) {
    SensorBuffers& buf = buffers.sensors[size_t(sensor)];
    buf.evidence.fill(0);
    for (int pass = 0; pass < 2; ++pass)
      tbb::parallel_for(0, m.sensor(sensor).height, [&](int v) { trace_row(m, sensor, v, pass == 1, buf); });
    // The projective integrator must rewrite every block after this.
    std::fill(buf.block_state.begin(), buf.block_state.end(), uint8_t(BlockState::mixed));
  }
}

}  // namespace cellguard::fusion::internal
