#include "sensors/point_cloud.hpp"

#include <stdexcept>

namespace cellguard {

int64_t depth_to_points(const PixelRays& rays, const Image<float>& depth_m, DepthRange range,
                        const Pose3d& T_out_sensor, PointCloud& out) {
  if (depth_m.width() != rays.width_px() || depth_m.height() != rays.height_px())
    throw std::invalid_argument("depth_to_points: depth image size differs from the camera's");
  out.clear();
  const Eigen::Matrix3f R = T_out_sensor.rotation().cast<float>();
  const Vec3f t = T_out_sensor.translation().cast<float>();
  for (int64_t i = 0; i < depth_m.size(); ++i) {
    const float d = depth_m[i];
    if (!range.valid(d)) continue;
    out.points_m.push_back(R * (rays[i] * d) + t);
    out.pixel.push_back(int32_t(i));
  }
  return out.size();
}

void depth_from_disparity(const Image<float>& disparity_px, double fx_px, double baseline_m,
                          Image<float>& depth_m) {
  if (depth_m.width() != disparity_px.width() || depth_m.height() != disparity_px.height())
    depth_m = Image<float>(disparity_px.width(), disparity_px.height());
  const float fb = float(fx_px * baseline_m);
  for (int64_t i = 0; i < disparity_px.size(); ++i) {
    const float d = disparity_px[i];
    depth_m[i] = d > 0.0f && std::isfinite(d) ? fb / d : 0.0f;
  }
}

}  // namespace cellguard
