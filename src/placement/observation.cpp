#include "placement/observation.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "placement/internal/dda.hpp"

namespace cellguard::placement {

SensorView sensor_view(const SensorConfig& sensor) {
  SensorView v;
  v.id = sensor.id;
  v.T_world_sensor = sensor.T_world_sensor;
  v.camera = CameraModel::from_config(sensor);
  v.min_range_m = sensor.min_range_m;
  v.max_range_m = sensor.max_range_m;
  return v;
}

namespace {

// Centre (in pixels) of sample i of a dimension of n pixels at stride k.
double sample_centre(int i, int k, int n) {
  const int first = i * k;
  const int last = std::min(first + k - 1, n - 1);
  return 0.5 * (first + last);
}

int sample_count(int n, int k) { return (n + k - 1) / k; }

}  // namespace

int stride_for_spacing(const SensorView& view, const GridGeometry& grid, double max_spacing_m) {
  const Aabb box = grid.bounds();
  const Vec3d o = view.T_world_sensor.translation();
  double far_m = 0.0;
  for (int c = 0; c < 8; ++c) {
    const Vec3d corner((c & 1) ? box.max_m.x() : box.min_m.x(), (c & 2) ? box.max_m.y() : box.min_m.y(),
                       (c & 4) ? box.max_m.z() : box.min_m.z());
    far_m = std::max(far_m, (corner - o).norm());
  }
  far_m = std::min(far_m, view.max_range_m);
  // Angular pitch of one pixel; the smallest focal length is the widest spacing.
  const Intrinsics& k = view.camera.intrinsics();
  const double pitch_rad = 1.0 / std::min(k.fx, k.fy);
  const int stride = int(std::floor(max_spacing_m / (pitch_rad * far_m)));
  return std::max(1, stride);
}

void render_depth(const RayScene& scene, const SensorView& view, int stride_px, SampledDepth& out) {
  const int w = view.camera.width_px(), h = view.camera.height_px();
  const int sw = sample_count(w, stride_px), sh = sample_count(h, stride_px);
  out.stride_px = stride_px;
  if (out.depth_m.width() != sw || out.depth_m.height() != sh) out.depth_m = Image<float>(sw, sh, 0.0f);
  const Mat3d R = view.T_world_sensor.linear();
  const Vec3f origin = view.T_world_sensor.translation().cast<float>();
  tbb::parallel_for(tbb::blocked_range<int>(0, sh, 4), [&](const tbb::blocked_range<int>& r) {
    std::vector<Ray> rays(static_cast<size_t>(sw));
    std::vector<float> hits(static_cast<size_t>(sw));
    std::vector<float> z_of_unit(static_cast<size_t>(sw));  // z-depth per unit distance along each ray
    for (int j = r.begin(); j != r.end(); ++j) {
      const double vc = sample_centre(j, stride_px, h);
      for (int i = 0; i < sw; ++i) {
        const Vec3d ray_s = view.camera.unproject(Vec2d(sample_centre(i, stride_px, w), vc));
        const double n = ray_s.norm();
        z_of_unit[size_t(i)] = float(1.0 / n);
        rays[size_t(i)] = {origin, (R * (ray_s / n)).cast<float>(), float(view.max_range_m)};
      }
      scene.first_hits(rays, hits);
      for (int i = 0; i < sw; ++i) {
        const float t = hits[size_t(i)];
        const bool valid = t != kNoHit && t >= float(view.min_range_m) && t <= float(view.max_range_m);
        out.depth_m.at(i, j) = valid ? t * z_of_unit[size_t(i)] : 0.0f;
      }
    }
  });
}

void observe_projective(const SensorView& view, const SampledDepth& depth, BitGrid& out) {
  out.clear();
  const GridGeometry& g = out.geometry();
  const Pose3d T_sensor_world = view.T_world_sensor.inverse();
  const Mat3d R = T_sensor_world.linear();
  const Vec3d step_x = R.col(0) * g.voxel_size_m();
  const Intrinsics& k = view.camera.intrinsics();
  const bool distorted = view.camera.has_distortion();
  const double tol_m = surface_tolerance_m(g.voxel_size_m());
  const double min_r2 = view.min_range_m * view.min_range_m;
  const double max_r = view.max_range_m + tol_m;
  const double max_r2 = max_r * max_r;
  const int w = view.camera.width_px(), h = view.camera.height_px();
  const int stride = depth.stride_px;
  tbb::parallel_for(tbb::blocked_range<int>(0, g.nz()), [&](const tbb::blocked_range<int>& zr) {
    for (int z = zr.begin(); z != zr.end(); ++z)
      for (int y = 0; y < g.ny(); ++y) {
        uint64_t* row = out.row(y, z);
        Vec3d p = T_sensor_world * g.center_of(Vec3i(0, y, z));
        for (int x = 0; x < g.nx(); ++x, p += step_x) {
          if (!(p.z() > 0.0)) continue;
          const double r2 = p.squaredNorm();
          if (r2 < min_r2 || r2 > max_r2) continue;
          double u, v;
          if (distorted) {
            Vec2d uv;
            view.camera.project(p, uv);
            u = uv.x();
            v = uv.y();
          } else {
            const double iz = 1.0 / p.z();
            u = k.fx * p.x() * iz + k.cx;
            v = k.fy * p.y() * iz + k.cy;
          }
          // Pixel (i, j) covers [i - 0.5, i + 0.5): inside the image when u in [-0.5, w - 0.5).
          const double fu = std::floor(u + 0.5), fv = std::floor(v + 0.5);
          if (fu < 0.0 || fv < 0.0 || fu >= w || fv >= h) continue;
          const float d = depth.depth_m.at(int(fu) / stride, int(fv) / stride);
          if (d > 0.0f && p.z() <= double(d) + tol_m) row[x >> 6] |= 1ull << (x & 63);
        }
      }
  });
}

void observe_raycast_reference(const RayScene& scene, const SensorView& view, BitGrid& out) {
  out.clear();
  const GridGeometry& g = out.geometry();
  const Mat3d R = view.T_world_sensor.linear();
  const Vec3d o = view.T_world_sensor.translation();
  const int w = view.camera.width_px(), h = view.camera.height_px();
  std::vector<Ray> ray(1);
  std::vector<float> hit(1);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Vec3d d = (R * view.camera.unproject(Vec2d(u, v))).normalized();
      ray[0] = {o.cast<float>(), d.cast<float>(), float(view.max_range_m)};
      scene.first_hits(ray, hit);
      const float t = hit[0];
      if (t == kNoHit || t < float(view.min_range_m) || t > float(view.max_range_m)) continue;
      internal::traverse(g, o, d, view.min_range_m, double(t), [&](const Vec3i& vox, double, double) {
        out.set(vox);
        return true;
      });
    }
}

}  // namespace cellguard::placement
