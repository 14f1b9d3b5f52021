// Per-sensor, per-cycle image preparation: the projective integrator's footprint tests
// and the splatting of hits read only the results written here. The pyramids are built
// by build_pyramid_fast (same bits as build_pyramid, its twin).
#include <algorithm>
#include <limits>

#include "fusion/internal/depth_pyramid.hpp"
#include "fusion/internal/integrators.hpp"

namespace cellguard::fusion::internal {

void preprocess(const SensorFusionModel& s, const DepthFrame& frame, SensorBuffers& buf) {
  const Image<float>* src = &frame.depth_m;
  buf.mixed_pixels_removed = 0;
  if (s.filter_mixed_pixels) {
    buf.mixed_pixels_removed = filter_mixed_pixels(s.config, s.mixed_pixel, *src, buf.filtered_m);
    src = &buf.filtered_m;
  }
  const int64_t n = int64_t(s.width) * s.height;
  float* depth = buf.depth_m.data();
  const float* in = src->data();
  if (!s.rectify_map.empty()) {
    for (int64_t i = 0; i < n; ++i) {
      const int32_t m = s.rectify_map[size_t(i)];
      depth[i] = m >= 0 ? in[m] : 0.0f;
    }
    in = depth;
  }
  float* free0 = buf.free_limit.data();
  float* occ0 = buf.occ_limit.data();
  int64_t valid = 0;
  for (int64_t i = 0; i < n; ++i) {
    const float d = in[i];
    const bool ok = s.range.valid(d);
    const float b = ok ? s.band(d) : 0.0f;
    depth[i] = ok ? d : 0.0f;
    // No return: 0 in both, so it never lets a voxel be free and never holds a hit.
    free0[i] = ok ? d - b : 0.0f;
    occ0[i] = ok ? d + b : 0.0f;
    valid += ok;
  }
  buf.valid_pixels = valid;
  build_pyramid_fast(s.pyramid, free0, [](float a, float b) { return std::min(a, b); });
  build_pyramid_fast(s.pyramid, occ0, [](float a, float b) { return std::max(a, b); });
  if (!buf.returns_sat.empty()) {
    // The share rule: no-return pixels do not veto (+inf), and exact return counts.
    float* fr = buf.free_limit_returns.data();
    for (int64_t i = 0; i < n; ++i) fr[i] = depth[i] > 0.0f ? free0[i] : std::numeric_limits<float>::infinity();
    build_pyramid_fast(s.pyramid, fr, [](float a, float b) { return std::min(a, b); });
    const int W = s.width;
    int32_t* sat = buf.returns_sat.data();
    std::fill(sat, sat + (W + 1), 0);
    for (int j = 0; j < s.height; ++j) {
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
}

}  // namespace cellguard::fusion::internal
