#include "sim/range_camera.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "sensors/noise_model.hpp"
#include "sim/rng.hpp"

namespace cellguard::sim {

namespace {
constexpr double kTwoPi = 6.283185307179586;

// Offsets of footprint sample j of n (n a square) in the pixel, jittered inside its stratum.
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

}  // namespace

RangeCamera::RangeCamera(const SensorConfig& sensor, const Artifacts& artifacts, const MaterialLibrary& materials)
    : sensor_(sensor), artifacts_(artifacts), materials_(&materials), rays_(sensor) {}

double RangeCamera::return_amplitude(const Material& m, double cos_inc, double range_m) const {
  const double falloff = std::pow(reference_range_m() / std::max(range_m, 0.05), 2);
  // Specular lobe: a mirror-like highlight only within a few degrees of normal incidence,
  // where it saturates the pixel; elsewhere the weak diffuse part is all that returns.
  const double spec = m.specular * 40.0 * std::pow(std::max(cos_inc, 0.0), 2000.0);
  return (m.ir_reflectivity * cos_inc + spec) * falloff;
}

void RangeCamera::render(const Scene& scene, const Pose3d& T, uint64_t stream,
                         std::span<const StrayLight> stray, DepthFrame& out) const {
  const int w = sensor_.width_px, h = sensor_.height_px;
  if (out.depth_m.width() != w || out.depth_m.height() != h) {
    out.depth_m = Image<float>(w, h);
    out.intensity = Image<uint8_t>(w, h);
  }
  const Artifacts& art = artifacts_;
  const int side = art.mixed_pixels ? std::max(1, int(std::lround(std::sqrt(double(art.range_footprint_samples))))) : 1;
  const int m = side * side;
  const double r_amb = sensor_.max_range_m;
  const double tfar = art.phase_wrap ? 3.0 * r_amb : r_amb;
  const Mat3d R = T.linear();
  const Vec3d org = T.translation();
  const double sat = saturation_amplitude();
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    Hit hit;
    for (int v = rows.begin(); v < rows.end(); ++v)
      for (int u = 0; u < w; ++u) {
        const int px = v * w + u;
        PixelRng rng(stream, uint64_t(px));
        double C[4] = {0, 0, 0, 0};
        bool saturated = false;
        Vec3d first_p = Vec3d::Zero(), first_n = Vec3d::Zero();
        double first_refl = 0, first_r = 0;
        bool any = false;
        for (int j = 0; j < m; ++j) {
          const Vec2d off = footprint_offset(j, side, rng, art.mixed_pixels);
          const Vec3d dir = R * rays_.ray(u, v, off.x(), off.y());
          for (int k = 0; k < 4; ++k) {
            const float time = art.motion_blur ? float((k + rng.uniform()) / 4.0) : 0.5f;
            if (!scene.intersect(org, dir, 0.02, tfar, time, hit, false)) continue;
            const Material& mat = (*materials_)[hit.material];
            const double r = hit.distance_m;
            const double cos_inc = std::abs(hit.normal_world.dot(dir));
            const double a = return_amplitude(mat, cos_inc, r);
            if (a > sat) saturated = true;
            const double phi = kTwoPi * r / r_amb;
            C[k] += a * std::cos(phi - k * (kTwoPi / 4));
            if (!any) {
              any = true;
              first_p = hit.p_world_m;
              first_n = hit.normal_world;
              first_refl = mat.ir_reflectivity;
              first_r = r;
            }
          }
        }
        double I = C[0] - C[2], Q = C[1] - C[3];
        if (art.interference && any) {
          for (const StrayLight& s : stray) {
            double cos2, d2;
            if (!stray_at(scene, s, first_p, first_n, 0.5f, cos2, d2)) continue;
            // The other camera's light travels d2 to the surface and first_r back; its
            // modulation phase is unrelated to ours.
            const double a = art.interference_gain * s.overlap * first_refl * cos2 *
                             std::pow(reference_range_m() / std::max(d2, 0.05), 2) *
                             std::pow(reference_range_m() / std::max(first_r, 0.05), 2);
            const double phi = kTwoPi * 0.5 * (d2 + first_r) / r_amb + s.phase_rad;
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
        const bool dropped = art.ir_dropouts ? (weak || saturated) : amplitude <= 1e-9;
        if (any && !dropped) {
          if (art.noise) range += depth_sigma_m(sensor_, range, std::min(amplitude, 1.0)) * rng.normal();
          const double z = range * double(rays_.centre(px).z());
          if (range >= sensor_.min_range_m && range < r_amb && z > 0) depth = float(z);
        }
        out.depth_m[px] = depth;
        out.intensity[px] = uint8_t(std::clamp(127.5 * amplitude, 0.0, 255.0));
      }
  });
}

}  // namespace cellguard::sim
