#include "sim/range_camera.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "sensors/noise_model.hpp"
#include "sim/rng.hpp"

namespace cellguard::sim {

namespace {
constexpr double kTwoPi = 6.283185307179586;

// Offsets of footprint sample j of n (n a square) in the pixel, jittered inside its stratum.
// The capture time of tap k (of four) in [0, 1] of the exposure: jittered inside its quarter
// under motion blur (one draw from rng), the exposure's middle without.
float tap_time(int k, PixelRng& rng, bool motion_blur) {
  return motion_blur ? float((k + rng.uniform()) / 4.0) : 0.5f;
}

Vec2d footprint_offset(int j, int side, PixelRng& rng, bool jitter) {
  if (side <= 1) return jitter ? Vec2d(rng.uniform() - 0.5, rng.uniform() - 0.5) : Vec2d::Zero();
  const int cx = j % side, cy = j / side;
  const double ox = jitter ? rng.uniform() : 0.5, oy = jitter ? rng.uniform() : 0.5;
  return {(cx + ox) / side - 0.5, (cy + oy) / side - 0.5};
}

// Stray light of another range camera reaching the surface point p (world): its amplitude
// relative to its own illumination and the extra path length, or false if it cannot light p.
bool stray_at(const Scene& scene, const StrayLight& s, const Vec3d& p, const Vec3d& n, float time,
              double& cos_incidence, double& distance_m) {
  const Vec3d p_s = s.T_world_sensor.inverse() * p;
  Vec2d uv;
  if (!project_point(s.intrinsics, p_s, uv)) return false;
  if (uv.x() < -0.5 || uv.y() < -0.5 || uv.x() > s.width_px - 0.5 || uv.y() > s.height_px - 0.5) return false;
  const Vec3d o = s.T_world_sensor.translation();
  const Vec3d d = p - o;
  distance_m = d.norm();
  const Vec3d dir = d / distance_m;
  if (scene.occluded(o, dir, 0.02, distance_m - std::max(0.01, 0.005 * distance_m), time)) return false;
  cos_incidence = std::abs(n.dot(dir));
  return true;
}

std::atomic<uint64_t> next_camera_id{1};

}  // namespace

RangeCamera::RangeCamera(const SensorConfig& sensor, const Artifacts& artifacts, const MaterialLibrary& materials)
    : sensor_(sensor), artifacts_(artifacts), materials_(&materials), rays_(sensor), id_(next_camera_id.fetch_add(1)) {}

double RangeCamera::return_amplitude(const Material& m, double cos_inc, double range_m) const {
  const double falloff = std::pow(reference_range_m() / std::max(range_m, 0.05), 2);
  // Specular lobe: a mirror-like highlight only within a few degrees of normal incidence,
  // where it saturates the pixel; elsewhere the weak diffuse part is all that returns.
  // (A matte material skips the costly pow: its lobe is exactly zero either way.)
  const double spec = m.specular != 0 ? m.specular * 40.0 * std::pow(std::max(cos_inc, 0.0), 2000.0) : 0.0;
  return (m.ir_reflectivity * cos_inc + spec) * falloff;
}

int RangeCamera::footprint_side() const {
  return artifacts_.mixed_pixels ? std::max(1, int(std::lround(std::sqrt(double(artifacts_.range_footprint_samples)))))
                                 : 1;
}

RangeCamera::Return RangeCamera::make_return(const Hit& hit, const Vec3d& dir) const {
  return make_return(probe_of(hit), dir);
}

RangeCamera::Return RangeCamera::make_return(const Probe& probe, const Vec3d& dir) const {
  const Material& mat = (*materials_)[probe.material];
  Return ret;
  ret.r = probe.distance_m;
  ret.a = return_amplitude(mat, std::abs(probe.n.dot(dir)), ret.r);
  ret.phi = kTwoPi * ret.r / sensor_.max_range_m;
  ret.refl = mat.ir_reflectivity;
  ret.p = probe.p;
  ret.n = probe.n;
  return ret;
}

RangeCamera::PixelSum RangeCamera::centre_sum(const Probe* taps, const Vec3d& dir) const {
  PixelSum sum;
  for (int k = 0; k < 4; ++k)
    if (taps[k].material >= 0) accumulate(make_return(taps[k], dir), k, sum);
  return sum;
}

RangeCamera::Probe RangeCamera::probe_of(const Hit& hit) {
  return {hit.p_world_m, hit.normal_world, hit.distance_m, hit.label, hit.material};
}

bool RangeCamera::same_surface(const Probe& c, const Probe& o) {
  if (c.material < 0 || o.material < 0) return c.material < 0 && o.material < 0;
  return c.label == o.label && c.material == o.material &&
         std::abs(c.n.dot(o.p - c.p)) <= flat_tolerance_m(c.distance_m);
}

template <class ProbeAt>
bool RangeCamera::flat_at(int u, int v, const ProbeAt& probe, int taps) const {
  const int w = sensor_.width_px, h = sensor_.height_px;
  if (u < 1 || v < 1 || u > w - 2 || v > h - 2) return false;
  const int px = v * w + u;
  for (int k = 0; k < taps; ++k) {
    const Probe& c = probe(px, k);
    for (int dv = -1; dv <= 1; ++dv)
      for (int du = -1; du <= 1; ++du)
        if ((du != 0 || dv != 0) && !same_surface(c, probe(px + dv * w + du, k))) return false;
  }
  return true;
}

void RangeCamera::accumulate(const Return& ret, int k, PixelSum& sum) const {
  if (ret.a > saturation_amplitude()) sum.saturated = true;
  sum.C[k] += ret.a * std::cos(ret.phi - k * (kTwoPi / 4));
  if (!sum.any) {
    sum.any = true;
    sum.first_p = ret.p;
    sum.first_n = ret.n;
    sum.first_refl = ret.refl;
    sum.first_r = ret.r;
  }
}

void RangeCamera::finish_pixel(const Scene& scene, std::span<const StrayLight> stray, int px, int m,
                               const PixelSum& sum, PixelRng& rng, DepthFrame& out) const {
  const Artifacts& art = artifacts_;
  const double r_amb = sensor_.max_range_m;
  double I = sum.C[0] - sum.C[2], Q = sum.C[1] - sum.C[3];
  // A static scene gives C0 + C2 = C1 + C3 (here 0: no offset is modelled); taps that saw
  // different surfaces (motion during the exposure) do not, and a ToF camera's confidence
  // filter discards such pixels: the long exposure costs valid pixels on moving people.
  const bool moved = art.motion_confidence &&
                     std::hypot(sum.C[0] + sum.C[2], sum.C[1] + sum.C[3]) > art.motion_confidence_max * std::hypot(I, Q);
  if (art.interference && sum.any) {
    for (const StrayLight& s : stray) {
      double cos2, d2;
      if (!stray_at(scene, s, sum.first_p, sum.first_n, 0.5f, cos2, d2)) continue;
      // The other camera's light travels d2 to the surface and first_r back; its
      // modulation phase is unrelated to ours.
      const double a = art.interference_gain * s.overlap * sum.first_refl * cos2 *
                       std::pow(reference_range_m() / std::max(d2, 0.05), 2) *
                       std::pow(reference_range_m() / std::max(sum.first_r, 0.05), 2);
      const double phi = kTwoPi * 0.5 * (d2 + sum.first_r) / r_amb + s.phase_rad;
      I += 2 * m * a * std::cos(phi);
      Q += 2 * m * a * std::sin(phi);
    }
  }
  const double amplitude = std::sqrt(I * I + Q * Q) / (2.0 * m);
  double phi = std::atan2(Q, I);
  if (phi < 0) phi += kTwoPi;
  double range = phi / kTwoPi * r_amb;
  float depth = 0.0f;
  const bool weak = amplitude < std::max(sensor_.range.min_ir_return, 1e-6);
  const bool dropped = (art.ir_dropouts ? (weak || sum.saturated) : amplitude <= 1e-9) || moved;
  if (sum.any && !dropped) {
    if (art.noise) range += depth_sigma_m(sensor_, range, std::min(amplitude, 1.0)) * rng.gaussian();
    const double z = range * double(rays_.centre(px).z());
    if (range >= sensor_.min_range_m && range < r_amb && z > 0) depth = float(z);
  }
  out.depth_m[px] = depth;
  out.intensity[px] = uint8_t(std::clamp(127.5 * amplitude, 0.0, 255.0));
}

void RangeCamera::allocate(Scratch& sc, DepthFrame& out) const {
  const int w = sensor_.width_px, h = sensor_.height_px;
  if (out.depth_m.width() != w || out.depth_m.height() != h) {
    out.depth_m = Image<float>(w, h);
    out.intensity = Image<uint8_t>(w, h);
  }
  const size_t n = size_t(w) * size_t(h);
  sc.probes.resize(4 * n);
  sc.dynamic.resize(n);
  sc.flat.resize(n);
}

namespace {
// The noise draws come from their own stream, so they do not depend on how many footprint
// rays a pixel traced.
uint64_t noise_stream(uint64_t stream) { return mix64(stream ^ 0x72616e67656e6f69ull); }
}  // namespace

void RangeCamera::render(const Scene& scene, const Pose3d& T, uint64_t stream, std::span<const StrayLight> stray,
                         Scratch& sc, DepthFrame& out) const {
  allocate(sc, out);
  const int w = sensor_.width_px, h = sensor_.height_px;
  const size_t n = size_t(w) * size_t(h);
  const Artifacts& art = artifacts_;
  const int side = footprint_side(), m = side * side;
  const double tfar = art.phase_wrap ? 3.0 * sensor_.max_range_m : sensor_.max_range_m;
  const Mat3d R = T.linear();
  const Vec3d org = T.translation();

  // The static scene once per pose: each centre ray's hit, flatness and taps.
  if (sc.static_camera != id_ || sc.static_scene != scene.static_id() || sc.static_pose != T.matrix() ||
      sc.static_probes.size() != n) {
    sc.static_probes.assign(n, {});
    sc.static_flat.assign(n, 0);
    sc.static_sums.assign(n, {});
    tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
      Hit hit;
      for (int v = rows.begin(); v < rows.end(); ++v)
        for (int u = 0; u < w; ++u) {
          const int px = v * w + u;
          const Vec3d dir = R * rays_.ray(u, v, 0, 0);
          if (!scene.intersect_static(org, dir, 0.02, tfar, hit, false)) continue;
          sc.static_probes[size_t(px)] = probe_of(hit);
          const Return ret = make_return(hit, dir);
          for (int k = 0; k < 4; ++k) accumulate(ret, k, sc.static_sums[size_t(px)]);
        }
    });
    const auto static_probe = [&](int q, int) -> const Probe& { return sc.static_probes[size_t(q)]; };
    tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
      for (int v = rows.begin(); v < rows.end(); ++v)
        for (int u = 0; u < w; ++u) sc.static_flat[size_t(v * w + u)] = flat_at(u, v, static_probe, 1);
    });
    sc.static_camera = id_;
    sc.static_scene = scene.static_id();
    sc.static_pose = T.matrix();
  }

  ViewRects dynamic_view;
  dynamic_view.build(scene.dynamic_bounds(), T, &rays_);
  // Could the ray through (u, v) with these directions meet a dynamic body before t1? Only
  // the boxes whose image rectangle holds the direction are tested against the ray.
  const auto may_meet_dynamic = [&](int u, int v, const Vec3d& d_sensor, const Vec3d& dir, double t1) {
    return dynamic_view.any_candidate(
        u, v, d_sensor, [&](int i) { return scene.may_meet_dynamic_box(i, org, dir, 0.02, t1); });
  };
  // Pass 1: the centre rays at the taps' times, against the dynamic bodies only where one may
  // lie on the ray before the static hit.
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    Hit hit;
    for (int v = rows.begin(); v < rows.end(); ++v)
      for (int u = 0; u < w; ++u) {
        const int px = v * w + u;
        sc.dynamic[size_t(px)] = 0;
        if (dynamic_view.tile_clear(u, v)) continue;
        const Vec3d d_sensor = rays_.ray(u, v, 0, 0);
        const Vec3d dir = R * d_sensor;
        const Probe& st = sc.static_probes[size_t(px)];
        const double t_dynamic = st.material >= 0 ? double(st.distance_m) : tfar;
        if (!may_meet_dynamic(u, v, d_sensor, dir, t_dynamic)) continue;
        PixelRng rng(stream, uint64_t(px));
        bool any = false;
        Probe* probes = &sc.probes[4 * size_t(px)];
        for (int k = 0; k < 4; ++k) {
          const float time = tap_time(k, rng, art.motion_blur);
          if (scene.intersect_dynamic(org, dir, 0.02, t_dynamic, time, hit, false)) {
            probes[k] = probe_of(hit);
            any = true;
          } else {
            probes[k] = st;
          }
        }
        sc.dynamic[size_t(px)] = any;
      }
  });
  // Pass 2: flat pixels from their centre, the others from their footprint.
  const auto probe_at = [&](int q, int k) -> const Probe& {
    return sc.dynamic[size_t(q)] ? sc.probes[4 * size_t(q) + size_t(k)] : sc.static_probes[size_t(q)];
  };
  const uint64_t nstream = noise_stream(stream);
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    Hit hit;
    for (int v = rows.begin(); v < rows.end(); ++v)
      for (int u = 0; u < w; ++u) {
        const int px = v * w + u;
        bool near_dynamic = false;
        for (int dv = std::max(-1, -v); dv <= std::min(1, h - 1 - v) && !near_dynamic; ++dv)
          for (int du = std::max(-1, -u); du <= std::min(1, w - 1 - u); ++du)
            near_dynamic |= sc.dynamic[size_t(px + dv * w + du)] != 0;
        const bool flat = !art.mixed_pixels || (near_dynamic ? flat_at(u, v, probe_at, 4) : sc.static_flat[size_t(px)] != 0);
        sc.flat[size_t(px)] = flat;
        PixelSum sum;
        int m_used = 1;
        if (flat && !sc.dynamic[size_t(px)]) {
          sum = sc.static_sums[size_t(px)];
        } else if (flat) {
          sum = centre_sum(&sc.probes[4 * size_t(px)], R * rays_.ray(u, v, 0, 0));
        } else {
          m_used = m;
          PixelRng rng(stream, uint64_t(px));
          if (art.motion_blur)
            for (int k = 0; k < 4; ++k) rng.uniform();  // the centre's tap times
          for (int j = 0; j < m; ++j) {
            const Vec2d off = footprint_offset(j, side, rng, art.mixed_pixels);
            const Vec3d d_sensor = rays_.ray(u, v, off.x(), off.y());
            const Vec3d dir = R * d_sensor;
            float time[4];
            for (int k = 0; k < 4; ++k) time[k] = tap_time(k, rng, art.motion_blur);
            // The static scene does not move: one trace serves the four taps; only a ray that
            // may meet a dynamic body is re-traced against them, per tap.
            const bool on_static = scene.intersect_static(org, dir, 0.02, tfar, hit, false);
            Return ret_static;
            if (on_static) ret_static = make_return(hit, dir);
            const double t_dynamic = on_static ? double(hit.distance_m) : tfar;
            const bool may_meet = may_meet_dynamic(u, v, d_sensor, dir, t_dynamic);
            for (int k = 0; k < 4; ++k) {
              if (may_meet && scene.intersect_dynamic(org, dir, 0.02, t_dynamic, time[k], hit, false))
                accumulate(make_return(hit, dir), k, sum);
              else if (on_static)
                accumulate(ret_static, k, sum);
            }
          }
        }
        PixelRng noise(nstream, uint64_t(px));
        finish_pixel(scene, stray, px, m_used, sum, noise, out);
      }
  });
}

void RangeCamera::render_reference(const Scene& scene, const Pose3d& T, uint64_t stream,
                                   std::span<const StrayLight> stray, Scratch& sc, DepthFrame& out) const {
  allocate(sc, out);
  const int w = sensor_.width_px, h = sensor_.height_px;
  const Artifacts& art = artifacts_;
  const int side = footprint_side(), m = side * side;
  const double tfar = art.phase_wrap ? 3.0 * sensor_.max_range_m : sensor_.max_range_m;
  const Mat3d R = T.linear();
  const Vec3d org = T.translation();
  // Pass 1: every centre ray at its four taps' times.
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    Hit hit;
    for (int v = rows.begin(); v < rows.end(); ++v)
      for (int u = 0; u < w; ++u) {
        const int px = v * w + u;
        PixelRng rng(stream, uint64_t(px));
        const Vec3d dir = R * rays_.ray(u, v, 0, 0);
        for (int k = 0; k < 4; ++k) {
          const float time = tap_time(k, rng, art.motion_blur);
          sc.probes[4 * size_t(px) + size_t(k)] =
              scene.intersect(org, dir, 0.02, tfar, time, hit, false) ? probe_of(hit) : Probe{};
        }
      }
  });
  // Pass 2: flat pixels from their centre, the others from their footprint.
  const auto probe_at = [&](int q, int k) -> const Probe& { return sc.probes[4 * size_t(q) + size_t(k)]; };
  const uint64_t nstream = noise_stream(stream);
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    Hit hit;
    for (int v = rows.begin(); v < rows.end(); ++v)
      for (int u = 0; u < w; ++u) {
        const int px = v * w + u;
        const bool flat = !art.mixed_pixels || flat_at(u, v, probe_at, 4);
        sc.flat[size_t(px)] = flat;
        PixelSum sum;
        int m_used = 1;
        if (flat) {
          sum = centre_sum(&sc.probes[4 * size_t(px)], R * rays_.ray(u, v, 0, 0));
        } else {
          m_used = m;
          PixelRng rng(stream, uint64_t(px));
          if (art.motion_blur)
            for (int k = 0; k < 4; ++k) rng.uniform();  // the centre's tap times
          for (int j = 0; j < m; ++j) {
            const Vec2d off = footprint_offset(j, side, rng, art.mixed_pixels);
            const Vec3d dir = R * rays_.ray(u, v, off.x(), off.y());
            for (int k = 0; k < 4; ++k) {
              const float time = tap_time(k, rng, art.motion_blur);
              if (scene.intersect(org, dir, 0.02, tfar, time, hit, false)) accumulate(make_return(hit, dir), k, sum);
            }
          }
        }
        PixelRng noise(nstream, uint64_t(px));
        finish_pixel(scene, stray, px, m_used, sum, noise, out);
      }
  });
}

}  // namespace cellguard::sim
