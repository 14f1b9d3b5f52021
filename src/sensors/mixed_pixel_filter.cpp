#include "sensors/mixed_pixel_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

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

namespace {

void check_sizes(const Image<float>& in, const Image<float>& out, const Image<uint8_t>* removed) {
  if (out.width() != in.width() || out.height() != in.height())
    throw std::invalid_argument("filter_mixed_pixels: output size differs from input");
  if (&in == &out) throw std::invalid_argument("filter_mixed_pixels: output aliases input");
  if (removed && (removed->width() != in.width() || removed->height() != in.height()))
    throw std::invalid_argument("filter_mixed_pixels: mask size differs from input");
}

// T(d) per pixel, with the constant part of mixed_pixel_jump_m hoisted.
struct Jump {
  const SensorConfig& s;
  double min_m, slope, noise;
  Jump(const SensorConfig& sc, const MixedPixelFilterParams& p)
      : s(sc),
        min_m(p.min_jump_m),
        slope(std::tan(p.max_incidence_deg * M_PI / 180.0) / std::min(sc.intrinsics.fx, sc.intrinsics.fy)),
        noise(p.noise_sigmas * std::sqrt(2.0)) {}
  float operator()(float z) const { return float(std::max(min_m, z * slope + noise * depth_sigma_m(s, z))); }
};

// The gap test of in_gap on the four values along one axis (a1, a2 on one side at 1 and 2
// pixels, b1, b2 on the other), without branches: the same comparisons.
inline bool gap(float z, float jump, float a1, float a2, float b1, float b2) {
  const float n1 = z - jump * 1.0f, n2 = z - jump * 2.0f, f1 = z + jump * 1.0f, f2 = z + jump * 2.0f;
  const bool a_near = (a1 < n1) | (a2 < n2), a_far = (a1 > f1) | (a2 > f2);
  const bool b_near = (b1 < n1) | (b2 < n2), b_far = (b1 > f1) | (b2 > f2);
  return (a_near & b_far) | (b_near & a_far);
}

}  // namespace

// The image is copied once into a frame 2 pixels wider on every side holding sample()'s
// values (NaN outside, +inf without a valid return), so that the test per pixel is 16 reads
// at fixed offsets and no bounds or range checks: the reference read every neighbour
// through both (about 25 ns a pixel).
int64_t filter_mixed_pixels(const SensorConfig& s, const MixedPixelFilterParams& p,
                            const Image<float>& in, Image<float>& out, Image<uint8_t>* removed) {
  check_sizes(in, out, removed);
  const DepthRange range = DepthRange::of(s);
  const Jump jump_of(s, p);
  const int W = in.width(), H = in.height(), PW = W + 4;
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  thread_local std::vector<float> padded;  // grows once per thread, then reused
  padded.resize(size_t(PW) * size_t(H + 4));
  // One pass: the 2-pixel frame (NaN) and the interior (sample()'s values).
  std::fill(padded.begin(), padded.begin() + 2 * PW, kNaN);
  std::fill(padded.end() - 2 * PW, padded.end(), kNaN);
  for (int v = 0; v < H; ++v) {
    float* row = padded.data() + size_t(v + 2) * PW;
    row[0] = row[1] = row[W + 2] = row[W + 3] = kNaN;
    for (int u = 0; u < W; ++u) {
      const float z = in.at(u, v);
      row[u + 2] = range.valid(z) ? z : std::numeric_limits<float>::infinity();
    }
  }
  // Offsets of the 1- and 2-pixel neighbours along the four axes of in_gap.
  const int64_t ax[4] = {1, PW, PW + 1, 1 - PW};
  int64_t n_removed = 0;
  for (int v = 0; v < H; ++v) {
    const float* row = padded.data() + size_t(v + 2) * PW + 2;
    for (int u = 0; u < W; ++u) {
      const float z = in.at(u, v);
      const bool valid = range.valid(z);
      bool drop = false;
      if (valid) {
        const float jump = jump_of(z);
        const float* c = row + u;
        for (const int64_t a : ax) drop |= gap(z, jump, c[-a], c[-2 * a], c[a], c[2 * a]);
      }
      out.at(u, v) = valid && !drop ? z : 0.0f;
      if (removed) removed->at(u, v) = drop ? 1 : 0;
      n_removed += drop;
    }
  }
  return n_removed;
}

int64_t filter_mixed_pixels_reference(const SensorConfig& s, const MixedPixelFilterParams& p,
                                      const Image<float>& in, Image<float>& out, Image<uint8_t>* removed) {
  check_sizes(in, out, removed);
  const DepthRange range = DepthRange::of(s);
  const Jump jump_of(s, p);
  static constexpr int kAxes[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
  int64_t n_removed = 0;
  for (int v = 0; v < in.height(); ++v)
    for (int u = 0; u < in.width(); ++u) {
      const float z = in.at(u, v);
      bool drop = false;
      if (range.valid(z)) {
        const float jump = jump_of(z);
        for (const auto& a : kAxes) drop = drop || in_gap(in, range, u, v, z, jump, a[0], a[1]);
      }
      out.at(u, v) = range.valid(z) && !drop ? z : 0.0f;
      if (removed) removed->at(u, v) = drop ? 1 : 0;
      n_removed += drop;
    }
  return n_removed;
}

}  // namespace cellguard
