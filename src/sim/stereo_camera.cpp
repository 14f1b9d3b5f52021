#include "sim/stereo_camera.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "sim/rng.hpp"

namespace cellguard::sim {

namespace {
// Diffuse ceiling lights: strong ambient, a key light mostly from above.
const Vec3d kLight = Vec3d(0.25, 0.15, 1.0).normalized();

std::atomic<uint64_t> next_camera_id{1};
}  // namespace

StereoCamera::StereoCamera(const SensorConfig& sensor, const Artifacts& artifacts, const MaterialLibrary& materials)
    : sensor_(sensor), artifacts_(artifacts), materials_(&materials), rays_(sensor), id_(next_camera_id.fetch_add(1)) {}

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

StereoCamera::Shaded StereoCamera::shade(const Hit& hit, const Vec3d& dir, const Vec3d& d_cam, int u, int v,
                                          const Mat3d& R, const Vec3d& org_right) const {
  const int w = sensor_.width_px, h = sensor_.height_px;
  const double fx = sensor_.intrinsics.fx;
  Shaded o;
  const Material& mat = (*materials_)[hit.material];
  const double cos_view = std::max(0.2, std::abs(hit.normal_world.dot(dir)));
  const double footprint = hit.distance_m / (fx * cos_view);
  const double albedo = material_albedo(mat, hit.p_local_m, footprint);
  const double shade = 0.6 + 0.4 * std::max(0.0, hit.normal_world.dot(kLight));
  o.gray = float(albedo * shade);
  if (sensor_.stereo.projector_range_m > 0) {
    // Dots of 2 x 2 pixels, half of them lit (the projector sits at the lens, so the
    // pattern is fixed in the image). A lit dot adds 2 * min_texture * (albedo / 0.5)
    // * (R / d)^2 * cos: the pattern's standard deviation is half of that.
    const bool lit = (mix64(uint64_t(u >> 1) * 0x9e3779b97f4a7c15ull ^ uint64_t(v >> 1)) & 1u) != 0;
    const double r = sensor_.stereo.projector_range_m / std::max(double(hit.distance_m), 0.05);
    if (lit) o.gray += float(2.0 * sensor_.stereo.min_texture * (albedo / 0.5) * r * r * cos_view);
  }
  o.z = float(hit.distance_m * d_cam.z());
  if (mat.pattern == Pattern::stripes) o.period = float(fx * mat.texture_scale_m / std::max(double(o.z), 0.05));
  // The second camera must see the same point.
  if (artifacts_.stereo_occlusion) {
    o.p_right = R.transpose() * (hit.p_world_m - org_right);
    Vec2d uv;
    o.in_view = project_point(sensor_.intrinsics, o.p_right, uv) && uv.x() >= -0.5 && uv.x() <= w - 0.5 &&
                uv.y() >= -0.5 && uv.y() <= h - 0.5;
    if (o.in_view) {
      const Vec3d to = hit.p_world_m - org_right;
      const double dist = to.norm();
      o.to_dir = to / dist;
      o.shadow_tfar = dist - std::max(0.02, 0.01 * dist);
    }
  }
  return o;
}

void StereoCamera::prepare_scratch(Scratch& s, DepthFrame& out) const {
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
}

void StereoCamera::render(const Scene& scene, const Pose3d& T, uint64_t stream, Scratch& s, DepthFrame& out) const {
  prepare_scratch(s, out);
  const int w = sensor_.width_px, h = sensor_.height_px;
  const size_t n = size_t(w) * size_t(h);
  const Artifacts& art = artifacts_;
  const Mat3d R = T.linear();
  const Vec3d org = T.translation();
  const Vec3d org_right = org + R * Vec3d(sensor_.stereo.baseline_m, 0, 0);
  const double tfar = 1.5 * sensor_.max_range_m;

  // The static scene once per pose: hit, shading and static visibility from the second camera.
  if (s.static_camera != id_ || s.static_scene != scene.static_id() || s.static_pose != T.matrix() ||
      s.static_pixels.size() != n) {
    s.static_pixels.assign(n, {});
    tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
      Hit hit;
      for (int v = rows.begin(); v < rows.end(); ++v)
        for (int u = 0; u < w; ++u) {
          const size_t px = size_t(v) * size_t(w) + size_t(u);
          const Vec3d d_cam = rays_.centre(int(px)).cast<double>();
          const Vec3d dir = R * d_cam;
          Scratch::StaticPixel& sp = s.static_pixels[px];
          if (!scene.intersect_static(org, dir, 0.02, tfar, hit, true)) continue;
          const Shaded o = shade(hit, dir, d_cam, u, v, R, org_right);
          sp.p_world = hit.p_world_m;
          sp.distance_m = hit.distance_m;
          sp.gray = o.gray;
          sp.z = o.z;
          sp.period = o.period;
          sp.hit = 1;
          sp.both = !art.stereo_occlusion ||
                    (o.in_view && !scene.occluded_static(org_right, o.to_dir, 0.02, o.shadow_tfar));
        }
    });
    s.static_camera = id_;
    s.static_scene = scene.static_id();
    s.static_pose = T.matrix();
  }

  ViewRects left, right;
  left.build(scene.dynamic_bounds(), T, &rays_);
  Pose3d T_right = T;
  T_right.translation() = T * Vec3d(sensor_.stereo.baseline_m, 0, 0);
  right.build(scene.dynamic_bounds(), T_right);
  // Is the second camera's ray to a point hidden by a dynamic body?
  const auto shadowed_dynamic = [&](const Vec3d& dir, double t1, float time, const Vec3d& p_right) {
    return right.any_candidate(p_right,
                               [&](int i) { return scene.may_meet_dynamic_box(i, org_right, dir, 0.02, t1); }) &&
           scene.occluded_dynamic(org_right, dir, 0.02, t1, time);
  };
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    Hit hit;
    for (int v = rows.begin(); v < rows.end(); ++v)
      for (int u = 0; u < w; ++u) {
        const size_t px = size_t(v) * size_t(w) + size_t(u);
        PixelRng rng(stream, px);
        const Vec3d d_cam = rays_.centre(int(px)).cast<double>();
        const float time = art.motion_blur ? float(rng.uniform()) : 0.5f;
        const Scratch::StaticPixel& sp = s.static_pixels[px];
        float gray = 0.0f, z = 0.0f, period = 0.0f;
        uint8_t both = 0;
        const double t_dynamic = sp.hit ? double(sp.distance_m) : tfar;
        bool on_dynamic = false;
        if (!left.tile_clear(u, v)) {
          const Vec3d dir = R * d_cam;
          if (left.any_candidate(u, v, d_cam,
                                 [&](int i) { return scene.may_meet_dynamic_box(i, org, dir, 0.02, t_dynamic); }) &&
              scene.intersect_dynamic(org, dir, 0.02, t_dynamic, time, hit, true)) {
            on_dynamic = true;
            const Shaded o = shade(hit, dir, d_cam, u, v, R, org_right);
            gray = o.gray;
            z = o.z;
            period = o.period;
            both = !art.stereo_occlusion ||
                   (o.in_view && !scene.occluded_static(org_right, o.to_dir, 0.02, o.shadow_tfar) &&
                    !shadowed_dynamic(o.to_dir, o.shadow_tfar, time, o.p_right));
          }
        }
        if (!on_dynamic && sp.hit) {
          gray = sp.gray;
          z = sp.z;
          period = sp.period;
          both = sp.both;
          if (both && art.stereo_occlusion) {
            const Vec3d to = sp.p_world - org_right;
            const double dist = to.norm();
            if (shadowed_dynamic(to / dist, dist - std::max(0.02, 0.01 * dist), time, R.transpose() * to)) both = 0;
          }
        }
        store_pixel(px, gray, z, period, both, rng, s);
      }
  });
  match(stream, s, out);
}

// Pass 1's result for one pixel, with the image noise (the pixel's next draw from rng).
void StereoCamera::store_pixel(size_t px, float gray, float z, float period, uint8_t both, PixelRng& rng,
                               Scratch& s) const {
  if (artifacts_.noise) gray += float(artifacts_.image_noise * rng.gaussian());
  s.gray[px] = gray;
  s.z_true[px] = z;
  s.period_px[px] = period;
  s.seen_by_both[px] = both;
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
  prepare_scratch(s, out);
  const int w = sensor_.width_px, h = sensor_.height_px;
  const Artifacts& art = artifacts_;
  const Mat3d R = T.linear();
  const Vec3d org = T.translation();
  const Vec3d org_right = org + R * Vec3d(sensor_.stereo.baseline_m, 0, 0);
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
          const Shaded o = shade(hit, dir, d_cam, u, v, R, org_right);
          gray = o.gray;
          z = o.z;
          period = o.period;
          both = !art.stereo_occlusion ||
                 (o.in_view && !shadowed(org_right, o.to_dir, 0.02, o.shadow_tfar, time, o.p_right));
        }
        store_pixel(px, gray, z, period, both, rng, s);
      }
  });
  match(stream, s, out);
}

void StereoCamera::match(uint64_t stream, Scratch& s, DepthFrame& out) const {
  const int w = sensor_.width_px, h = sensor_.height_px;
  const Artifacts& art = artifacts_;
  const double fx = sensor_.intrinsics.fx, b = sensor_.stereo.baseline_m;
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
          if (art.noise) d += sensor_.stereo.disparity_sigma_px * rng.gaussian();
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
