#include "sensors/floor_band.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "sensors/noise_model.hpp"

namespace cellguard {

namespace {

// Band top above floor point p for sensor s, or a negative value when s does not see p.
double band_top_m(const SensorConfig& s, const Vec3d& p, double band_sigmas) {
  const Vec3d q = s.T_world_sensor.inverse() * p;  // sensor frame: z is the depth
  if (!(q.z() > 0)) return -1;
  const double u = s.intrinsics.fx * q.x() / q.z() + s.intrinsics.cx;
  const double v = s.intrinsics.fy * q.y() / q.z() + s.intrinsics.cy;
  if (u < -0.5 || v < -0.5 || u > s.width_px - 0.5 || v > s.height_px - 0.5) return -1;
  const double range = q.norm();
  if (range < s.min_range_m || range > s.max_range_m) return -1;
  const Vec3d ray_per_depth = s.T_world_sensor.linear() * (q / q.z());
  return (2.0 + band_sigmas) * depth_sigma_m(s, q.z()) * std::abs(ray_per_depth.z());
}

}  // namespace

FloorBand floor_hit_band(const WorkcellConfig& cfg, double band_sigmas) {
  const GridGeometry g = cfg.grid();
  FloorBand fb;
  fb.columns = g.nx() * g.ny();
  std::vector<double> tops;
  tops.reserve(size_t(fb.columns));
  for (int y = 0; y < g.ny(); ++y)
    for (int x = 0; x < g.nx(); ++x) {
      Vec3d p = g.center_of(Vec3i(x, y, 0));
      p.z() = cfg.bounds_min_m.z();  // the floor is the volume's bottom face
      double top = -1;
      const SensorConfig* worst = nullptr;
      for (const SensorConfig& s : cfg.sensors) {
        const double t = band_top_m(s, p, band_sigmas);
        if (t > top) top = t, worst = &s;
      }
      if (top < 0) continue;
      tops.push_back(top);
      if (top > fb.max_m) {
        fb.max_m = top;
        fb.worst_xy_m = p.head<2>();
        fb.worst_sensor = worst->id;
      }
    }
  fb.columns_seen = int(tops.size());
  if (!tops.empty()) {
    std::nth_element(tops.begin(), tops.begin() + tops.size() / 2, tops.end());
    fb.p50_m = tops[tops.size() / 2];
  }
  return fb;
}

}  // namespace cellguard
