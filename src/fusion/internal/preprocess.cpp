// Per-sensor, per-cycle image preparation: the projective integrator's footprint tests
// and the splatting of hits read only the results written here.
#include <algorithm>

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
  build_pyramid(s.pyramid, free0, [](float a, float b) { return std::min(a, b); });
  build_pyramid(s.pyramid, occ0, [](float a, float b) { return std::max(a, b); });
}

}  // namespace cellguard::fusion::internal
