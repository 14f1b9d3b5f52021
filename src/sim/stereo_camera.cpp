#include "sim/stereo_camera.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "sim/rng.hpp"

namespace cellguard::sim {

namespace {
// Diffuse ceiling lights: strong ambient, a key light mostly from above.
const Vec3d kLight = Vec3d(0.25, 0.15, 1.0).normalized();
}

StereoCamera::StereoCamera(const SensorConfig& sensor, const Artifacts& artifacts, const MaterialLibrary& materials)
    : sensor_(sensor), artifacts_(artifacts), materials_(&materials), rays_(sensor) {}

double StereoCamera::local_contrast(const Scratch& s, int u, int v) const {
  const int w = sensor_.width_px, h = sensor_.height_px;
  const int r = std::max(0, artifacts_.stereo_window_px / 2);
  const int u0 = std::max(0, u - r), u1 = std::min(w - 1, u + r);
  const int v0 = std::max(0, v - r), v1 = std::min(h - 1, v + r);
  const size_t stride = size_t(w) + 1;
  const auto box = [&](const std::vector<double>& I) {
    return I[size_t(v1 + 1) * stride + size_t(u1 + 1)] - I[size_t(v0) * stride + size_t(u1 + 1)] -
           I[size_t(v1 + 1) * stride + size_t(u0)] + I[size_t(v0) * stride + size_t(u0)];
  };
  const double n = double(u1 - u0 + 1) * double(v1 - v0 + 1);
  const double mean = box(s.sum) / n;
  return std::sqrt(std::max(0.0, box(s.sum2) / n - mean * mean));
}

void StereoCamera::render(const Scene& scene, const Pose3d& T, uint64_t stream, Scratch& s, DepthFrame& out) const {
  ViewRects left, right;
  left.build(scene.dynamic_bounds(), T);
  Pose3d T_right = T;
  T_right.translation() = T * Vec3d(sensor_.stereo.baseline_m, 0, 0);
  right.build(scene.dynamic_bounds(), T_right);
  const auto trace = [&](const Vec3d& org, const Vec3d& dir, double tnear, double tfar, float time,
                         const Vec3d& d_sensor, Hit& hit) {
    const bool on_static = scene.intersect_static(org, dir, tnear, tfar, hit, true);
    const double t_dynamic = on_static ? double(hit.distance_m) : tfar;
    if (!left.may_hit(d_sensor) || !scene.may_meet_dynamic(org, dir, tnear, t_dynamic)) return on_static;
    return scene.intersect_dynamic(org, dir, tnear, t_dynamic, time, hit, true) || on_static;
  };
  const auto shadowed = [&](const Vec3d& org, const Vec3d& dir, double tnear, double tfar, float time,
                            const Vec3d& d_sensor) {
    return scene.occluded_static(org, dir, tnear, tfar) ||
           (right.may_hit(d_sensor) && scene.may_meet_dynamic(org, dir, tnear, tfar) &&
            scene.occluded_dynamic(org, dir, tnear, tfar, time));
  };
  render_with(trace, shadowed, T, stream, s, out);
}

void StereoCamera::render_reference(const Scene& scene, const Pose3d& T, uint64_t stream, Scratch& s,
                                    DepthFrame& out) const {
  const auto trace = [&](const Vec3d& org, const Vec3d& dir, double tnear, double tfar, float time, const Vec3d&,
                         Hit& hit) { return scene.intersect(org, dir, tnear, tfar, time, hit, true); };
  const auto shadowed = [&](const Vec3d& org, const Vec3d& dir, double tnear, double tfar, float time,
                            const Vec3d&) { return scene.occluded(org, dir, tnear, tfar, time); };
  render_with(trace, shadowed, T, stream, s, out);
}

template <class Trace, class Shadowed>
void StereoCamera::render_with(const Trace& trace, const Shadowed& shadowed, const Pose3d& T, uint64_t stream,
                               Scratch& s, DepthFrame& out) const {
  const int w = sensor_.width_px, h = sensor_.height_px;
  const size_t n = size_t(w) * size_t(h);
  if (out.depth_m.width() != w || out.depth_m.height() != h) {
    out.depth_m = Image<float>(w, h);
    out.intensity = Image<uint8_t>(w, h);
  }
  s.gray.resize(n);
  s.z_true.resize(n);
  s.period_px.resize(n);
  s.seen_by_both.resize(n);
  s.sum.resize((size_t(w) + 1) * (size_t(h) + 1));
  s.sum2.resize(s.sum.size());
  const Artifacts& art = artifacts_;
  const Mat3d R = T.linear();
  const Vec3d org = T.translation();
  const double fx = sensor_.intrinsics.fx, b = sensor_.stereo.baseline_m;
  const Vec3d org_right = org + R * Vec3d(b, 0, 0);
  const double tfar = 1.5 * sensor_.max_range_m;

  // Pass 1: the reference image, true depth and second-camera visibility.
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    Hit hit;
    for (int v = rows.begin(); v < rows.end(); ++v)
      for (int u = 0; u < w; ++u) {
        const size_t px = size_t(v) * size_t(w) + size_t(u);
        PixelRng rng(stream, px);
        const Vec3d d_cam = rays_.centre(int(px)).cast<double>();
        const Vec3d dir = R * d_cam;
        const float time = art.motion_blur ? float(rng.uniform()) : 0.5f;
        float gray = 0.0f, z = 0.0f, period = 0.0f;
        uint8_t both = 0;
        if (trace(org, dir, 0.02, tfar, time, d_cam, hit)) {
          const Material& mat = (*materials_)[hit.material];
          const double cos_view = std::max(0.2, std::abs(hit.normal_world.dot(dir)));
          const double footprint = hit.distance_m / (fx * cos_view);
          const double albedo = material_albedo(mat, hit.p_local_m, footprint);
          const double shade = 0.6 + 0.4 * std::max(0.0, hit.normal_world.dot(kLight));
          gray = float(albedo * shade);
          if (sensor_.stereo.projector_range_m > 0) {
            // Dots of 2 x 2 pixels, half of them lit (the projector sits at the lens, so the
            // pattern is fixed in the image). A lit dot adds 2 * min_texture * (albedo / 0.5)
            // * (R / d)^2 * cos: the pattern's standard deviation is half of that.
            const bool lit = (mix64(uint64_t(u >> 1) * 0x9e3779b97f4a7c15ull ^ uint64_t(v >> 1)) & 1u) != 0;
            const double r = sensor_.stereo.projector_range_m / std::max(double(hit.distance_m), 0.05);
            if (lit) gray += float(2.0 * sensor_.stereo.min_texture * (albedo / 0.5) * r * r * cos_view);
          }
          z = float(hit.distance_m * d_cam.z());
          if (mat.pattern == Pattern::stripes) period = float(fx * mat.texture_scale_m / std::max(double(z), 0.05));
          // The second camera must see the same point.
          both = 1;
          if (art.stereo_occlusion) {
            const Vec3d p_r = R.transpose() * (hit.p_world_m - org_right);
            Vec2d uv;
            if (!project_point(sensor_.intrinsics, p_r, uv) || uv.x() < -0.5 || uv.x() > w - 0.5 ||
                uv.y() < -0.5 || uv.y() > h - 0.5) {
              both = 0;
            } else {
              const Vec3d to = hit.p_world_m - org_right;
              const double dist = to.norm();
              if (shadowed(org_right, to / dist, 0.02, dist - std::max(0.02, 0.01 * dist), time, p_r)) both = 0;
            }
          }
        }
        if (art.noise) gray += float(art.image_noise * rng.normal());
        s.gray[px] = gray;
        s.z_true[px] = z;
        s.period_px[px] = period;
        s.seen_by_both[px] = both;
      }
  });
  // Integral images of intensity and its square (serial prefix sums; cheap).
  const size_t stride = size_t(w) + 1;
  std::fill(s.sum.begin(), s.sum.begin() + long(stride), 0.0);
  std::fill(s.sum2.begin(), s.sum2.begin() + long(stride), 0.0);
  for (int v = 0; v < h; ++v) {
    double row = 0, row2 = 0;
    s.sum[size_t(v + 1) * stride] = s.sum2[size_t(v + 1) * stride] = 0;
    for (int u = 0; u < w; ++u) {
      const double g = s.gray[size_t(v) * size_t(w) + size_t(u)];
      row += g;
      row2 += g * g;
      s.sum[size_t(v + 1) * stride + size_t(u + 1)] = s.sum[size_t(v) * stride + size_t(u + 1)] + row;
      s.sum2[size_t(v + 1) * stride + size_t(u + 1)] = s.sum2[size_t(v) * stride + size_t(u + 1)] + row2;
    }
  }
  // Pass 2: matching.
  const uint64_t stream2 = mix64(stream ^ 0x73746572656full);
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    for (int v = rows.begin(); v < rows.end(); ++v)
      for (int u = 0; u < w; ++u) {
        const size_t px = size_t(v) * size_t(w) + size_t(u);
        out.intensity[int64_t(px)] = uint8_t(std::clamp(255.0 * s.gray[px], 0.0, 255.0));
        float depth = 0.0f;
        const double z = s.z_true[px];
        const bool textured = !art.stereo_texture || local_contrast(s, u, v) >= sensor_.stereo.min_texture;
        if (z > 0 && s.seen_by_both[px] && textured) {
          PixelRng rng(stream2, px);
          double d = fx * b / z;
          if (art.noise) d += sensor_.stereo.disparity_sigma_px * rng.normal();
          if (art.wrong_matches && s.period_px[px] > 0 && rng.uniform() < art.wrong_match_rate)
            d += (rng.uniform() < 0.5 ? -1.0 : 1.0) * s.period_px[px];
          if (d > 0) {
            const double zm = fx * b / d;
            if (zm >= sensor_.min_range_m && zm <= sensor_.max_range_m) depth = float(zm);
          }
        }
        out.depth_m[int64_t(px)] = depth;
      }
  });
}

}  // namespace cellguard::sim
