#pragma once
// A tiny analytic depth renderer for fusion tests and benchmarks (not part of src/fusion):
// a floor plane plus axis-aligned boxes, ray-cast exactly per pixel through the sensor's
// own camera model (distortion included). Optional supersampled mixed pixels imitate a
// time-of-flight camera at depth edges, with ground-truth labels of the phantoms.
#include <cmath>
#include <limits>
#include <vector>

#include "core/workcell_config.hpp"
#include "sensors/camera_model.hpp"
#include "sensors/depth_frame.hpp"

namespace cellguard::synthetic {

struct Box {
  Vec3d min_m, max_m;
};

struct Scene {
  bool floor = true;
  double floor_z_m = 0.0;
  std::vector<Box> boxes;
  // Boxes that return nothing (an all-black object for a stereo camera): rays that hit
  // them first give no return.
  std::vector<Box> black_boxes;
};

// Ray-box slab test: entry parameter t > 0 of p = o + t d, or +inf.
inline double hit_box(const Vec3d& o, const Vec3d& d, const Box& b) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < b.min_m[a] || o[a] > b.max_m[a]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double ta = (b.min_m[a] - o[a]) / d[a], tb = (b.max_m[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1 && t0 > 0.0 ? t0 : std::numeric_limits<double>::infinity();
}

// z-depth of the first surface along camera ray r (z = 1) from sensor s; 0 for no return.
inline double trace_depth(const SensorConfig& s, const Scene& scene, const Vec3d& r_sensor) {
  const Vec3d o = s.T_world_sensor.translation();
  const Vec3d d = s.T_world_sensor.rotation() * r_sensor;  // t is z-depth since r.z = 1
  double best = std::numeric_limits<double>::infinity();
  bool black = false;
  if (scene.floor && d.z() < 0.0) best = (scene.floor_z_m - o.z()) / d.z();
  for (const Box& b : scene.boxes) best = std::min(best, hit_box(o, d, b));
  for (const Box& b : scene.black_boxes) {
    const double t = hit_box(o, d, b);
    if (t < best) best = t, black = true;
  }
  if (black || !std::isfinite(best) || best > s.max_range_m || best < s.min_range_m) return 0.0;
  return best;
}

struct RenderOptions {
  int supersample = 1;          // n x n rays per pixel; > 1 averages them (mixed pixels)
  double phantom_tol_m = 0.05;  // a mixed depth farther than this from every sub-ray's surface is a phantom
};

struct Rendered {
  DepthFrame frame;
  Image<uint8_t> phantom;   // 1 where the pixel is a mixed pixel floating between surfaces
};

inline Rendered render(const SensorConfig& s, int index, const Scene& scene, const RenderOptions& opt = {}) {
  const CameraModel cam = CameraModel::from_config(s);
  Rendered out;
  out.frame.sensor = index;
  out.frame.depth_m = Image<float>(s.width_px, s.height_px, 0.0f);
  out.phantom = Image<uint8_t>(s.width_px, s.height_px, 0);
  const int n = std::max(1, opt.supersample);
  std::vector<double> sub(size_t(n * n));
  for (int v = 0; v < s.height_px; ++v)
    for (int u = 0; u < s.width_px; ++u) {
      if (n == 1) {
        out.frame.depth_m.at(u, v) = float(trace_depth(s, scene, cam.unproject(Vec2d(u, v))));
        continue;
      }
      double sum = 0.0;
      int valid = 0;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          const Vec2d uv(u - 0.5 + (a + 0.5) / n, v - 0.5 + (b + 0.5) / n);
          const double z = trace_depth(s, scene, cam.unproject(uv));
          sub[size_t(a * n + b)] = z;
          if (z > 0.0) sum += z, ++valid;
        }
      if (valid == 0) continue;
      const double mean = sum / valid;
      bool on_surface = false;
      for (double z : sub) on_surface = on_surface || (z > 0.0 && std::abs(z - mean) <= opt.phantom_tol_m);
      out.frame.depth_m.at(u, v) = float(mean);
      out.phantom.at(u, v) = on_surface ? 0 : 1;
    }
  return out;
}

// A few boxes on the floor of the default 4 m x 4 m workcell (robot pedestal, a table, a
// person-sized column and a thin bar).
inline Scene default_scene() {
  Scene s;
  s.boxes.push_back({{-0.3, -0.3, 0.0}, {0.3, 0.3, 0.6}});      // pedestal
  s.boxes.push_back({{0.8, -1.4, 0.0}, {1.6, -0.6, 0.8}});      // table
  s.boxes.push_back({{-1.2, 0.6, 0.0}, {-0.8, 1.0, 1.8}});      // person-sized column
  s.boxes.push_back({{0.9, 0.9, 0.0}, {0.97, 0.97, 1.5}});      // 7 cm bar
  return s;
}

}  // namespace cellguard::synthetic
