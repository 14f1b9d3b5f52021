#pragma once
// Depth images -> point clouds, and stereo disparity -> depth.
// A depth pixel is valid when it is finite and inside the sensor's [min, max] range;
// 0, NaN, inf and out-of-range values all mean "no return" and produce no point.
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/geometry.hpp"
#include "core/image.hpp"
#include "sensors/camera_model.hpp"

namespace cellguard {

struct DepthRange {
  float min_m = 0.0f;
  float max_m = 1e30f;
  static DepthRange of(const SensorConfig& s) { return {float(s.min_range_m), float(s.max_range_m)}; }
  // NaN fails both comparisons, so it is invalid without a separate test.
  bool valid(float depth_m) const { return depth_m >= min_m && depth_m <= max_m && depth_m > 0.0f; }
};

// Points of one frame, with the pixel index (v * width + u) each came from.
// Reserve once (reserve_for) and reuse: filling it then allocates nothing.
struct PointCloud {
  std::vector<Vec3f> points_m;
  std::vector<int32_t> pixel;
  void clear() { points_m.clear(); pixel.clear(); }
  void reserve_for(int64_t pixels) { points_m.reserve(size_t(pixels)); pixel.reserve(size_t(pixels)); }
  int64_t size() const { return int64_t(points_m.size()); }
};

// Points of every valid pixel, transformed by T_out_sensor (identity: sensor frame).
// depth must match the rays' size; returns the number of points.
int64_t depth_to_points(const PixelRays& rays, const Image<float>& depth_m, DepthRange range,
                        const Pose3d& T_out_sensor, PointCloud& out);

// z = f * b / d for disparity d > 0 (pixels); d <= 0 or NaN gives 0 (invalid).
// depth_m is resized to the disparity image's size when it differs (start-up only).
void depth_from_disparity(const Image<float>& disparity_px, double fx_px, double baseline_m,
                          Image<float>& depth_m);

}  // namespace cellguard
