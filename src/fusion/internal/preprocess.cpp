// Per-sensor, per-cycle image preparation: the projective integrator's footprint tests
// and the splatting of hits read only the results written here. The pyramids are built
// by build_pyramid_fast (same bits as build_pyramid, its twin); the per-pixel loops run in
// AVX2 where the CPU has it (preprocess_avx2.hpp, same bits).
#include <algorithm>
#include <limits>

#include "fusion/internal/depth_pyramid.hpp"
#include "fusion/internal/integrators.hpp"
#include "fusion/internal/preprocess_avx2.hpp"
#include "fusion/internal/projective_kernel.hpp"

namespace cellguard::fusion::internal {

namespace {

// The scalar per-pixel loops (the twins of preprocess_avx2.hpp's) over pixels [i0, n).
void rectify(const int32_t* map, const float* in, float* out, int64_t i0, int64_t n) {
  for (int64_t i = i0; i < n; ++i) out[i] = map[i] >= 0 ? in[map[i]] : 0.0f;
}

void pixel_limits(const SensorFusionModel& s, const float* in, float* depth, float* free0, float* occ0, float* fr,
                  int64_t i0, int64_t n, int64_t& valid) {
  for (int64_t i = i0; i < n; ++i) {
    const float d = in[i];
    const bool ok = s.range.valid(d);
    const float b = ok ? s.band(d) : 0.0f;
    depth[i] = ok ? d : 0.0f;
    // No return: 0 in both, so it never lets a voxel be free and never holds a hit.
    free0[i] = ok ? d - b : 0.0f;
    occ0[i] = ok ? d + b : 0.0f;
    // The share rule: no-return pixels do not veto (+inf).
    if (fr) fr[i] = ok ? free0[i] : std::numeric_limits<float>::infinity();
    valid += ok;
  }
}

// Exact return counts over any rectangle: a summed-area table with W + 1 columns.
void returns_table(const float* depth, int W, int H, int32_t* sat) {
  std::fill(sat, sat + (W + 1), 0);
  for (int j = 0; j < H; ++j) {
    int32_t row = 0;
    int32_t* cur = sat + int64_t(j + 1) * (W + 1);
    const int32_t* up = cur - (W + 1);
    cur[0] = 0;
    for (int i = 0; i < W; ++i) {
      row += depth[int64_t(j) * W + i] > 0.0f;
      cur[i + 1] = up[i + 1] + row;
    }
  }
}

}  // namespace

void preprocess(const SensorFusionModel& s, const DepthFrame& frame, SensorBuffers& buf, bool avx2) {
  const Image<float>* src = &frame.depth_m;
  buf.mixed_pixels_removed = 0;
  if (s.filter_mixed_pixels) {
    buf.mixed_pixels_removed = filter_mixed_pixels(s.config, s.mixed_pixel, *src, buf.filtered_m);
    src = &buf.filtered_m;
  }
  avx2 = avx2 && cpu_has_avx2();
  const int64_t n = int64_t(s.width) * s.height;
  float* depth = buf.depth_m.data();
  const float* in = src->data();
  if (!s.rectify_map.empty()) {
    rectify(s.rectify_map.data(), in, depth, avx2 ? rectify_avx2(s.rectify_map.data(), in, depth, n) : 0, n);
    in = depth;
  }
  float* free0 = buf.free_limit.data();
  float* occ0 = buf.occ_limit.data();
  const bool share_rule = !buf.returns_sat.empty();
  float* fr = share_rule ? buf.free_limit_returns.data() : nullptr;
  int64_t valid = 0;
  const int64_t done = avx2 ? pixel_limits_avx2(s, in, depth, free0, occ0, fr, n, valid) : 0;
  pixel_limits(s, in, depth, free0, occ0, fr, done, n, valid);
  buf.valid_pixels = valid;
  build_pyramid_fast(s.pyramid, free0, [](float a, float b) { return std::min(a, b); });
  build_pyramid_fast(s.pyramid, occ0, [](float a, float b) { return std::max(a, b); });
  if (share_rule) {
    build_pyramid_fast(s.pyramid, fr, [](float a, float b) { return std::min(a, b); });
    returns_table(depth, s.width, s.height, buf.returns_sat.data());
  }
}

}  // namespace cellguard::fusion::internal
