#include "sensors/mixed_pixel_filter.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "sensors/noise_model.hpp"
#include "sensors/point_cloud.hpp"

namespace cellguard {

double mixed_pixel_jump_m(const SensorConfig& s, const MixedPixelFilterParams& p, double depth_m) {
  const double tan_inc = std::tan(p.max_incidence_deg * M_PI / 180.0);
  const double f = std::min(s.intrinsics.fx, s.intrinsics.fy);
  const double slope = depth_m * tan_inc / f;
  const double noise = p.noise_sigmas * std::sqrt(2.0) * depth_sigma_m(s, depth_m);
  return std::max(p.min_jump_m, slope + noise);
}

namespace {

// Depth used by the gap test: invalid pixels read as +inf (lost in the background),
// pixels outside the image as NaN (no information; every comparison fails).
inline float sample(const Image<float>& d, DepthRange range, int u, int v) {
  if (!d.inside(u, v)) return std::numeric_limits<float>::quiet_NaN();
  const float z = d.at(u, v);
  return range.valid(z) ? z : std::numeric_limits<float>::infinity();
}

// True if p sits in the gap between a nearer neighbour on one side of axis (du, dv) and a
// farther one on the other side, looking 1 and 2 pixels out.
bool in_gap(const Image<float>& d, DepthRange range, int u, int v, float z, float jump, int du, int dv) {
  float side[2][2];  // [side][distance - 1]
  for (int k = 1; k <= 2; ++k) {
    side[0][k - 1] = sample(d, range, u - k * du, v - k * dv);
    side[1][k - 1] = sample(d, range, u + k * du, v + k * dv);
  }
  for (int s = 0; s < 2; ++s) {
    bool nearer = false, farther = false;
    for (int k = 0; k < 2; ++k) {
      nearer = nearer || side[s][k] < z - jump * float(k + 1);
      farther = farther || side[1 - s][k] > z + jump * float(k + 1);
    }
    if (nearer && farther) return true;
  }
  return false;
}

}  // namespace

int64_t filter_mixed_pixels(const SensorConfig& s, const MixedPixelFilterParams& p,
                            const Image<float>& in, Image<float>& out, Image<uint8_t>* removed) {
  if (out.width() != in.width() || out.height() != in.height())
    throw std::invalid_argument("filter_mixed_pixels: output size differs from input");
  if (&in == &out) throw std::invalid_argument("filter_mixed_pixels: output aliases input");
  if (removed && (removed->width() != in.width() || removed->height() != in.height()))
    throw std::invalid_argument("filter_mixed_pixels: mask size differs from input");
  const DepthRange range = DepthRange::of(s);
  // T(d) is evaluated per pixel: hoist the constant part of mixed_pixel_jump_m.
  const double slope = std::tan(p.max_incidence_deg * M_PI / 180.0) / std::min(s.intrinsics.fx, s.intrinsics.fy);
  const double noise = p.noise_sigmas * std::sqrt(2.0);
  static constexpr int kAxes[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
  int64_t n_removed = 0;
  for (int v = 0; v < in.height(); ++v)
    for (int u = 0; u < in.width(); ++u) {
      const float z = in.at(u, v);
      bool drop = false;
      if (range.valid(z)) {
        const float jump = float(std::max(p.min_jump_m, z * slope + noise * depth_sigma_m(s, z)));
        for (const auto& a : kAxes) drop = drop || in_gap(in, range, u, v, z, jump, a[0], a[1]);
      }
      out.at(u, v) = range.valid(z) && !drop ? z : 0.0f;
      if (removed) removed->at(u, v) = drop ? 1 : 0;
      n_removed += drop;
    }
  return n_removed;
}

}  // namespace cellguard
