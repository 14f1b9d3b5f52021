#include "sim/camera_rays.hpp"

#include <cmath>

namespace cellguard::sim {

namespace {
Vec2d distort(const Intrinsics& k, const Vec2d& xy) {
  const auto& d = k.distortion;
  const double x = xy.x(), y = xy.y(), r2 = x * x + y * y;
  const double radial = 1 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
  return {x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x),
          y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y};
}
}  // namespace

Vec2d undistort_pixel(const Intrinsics& k, double u, double v) {
  const Vec2d target((u - k.cx) / k.fx, (v - k.cy) / k.fy);
  if (!k.has_distortion()) return target;
  // Fixed-point iteration x <- x + (target - distort(x)); converges for moderate distortion.
  Vec2d x = target;
  for (int i = 0; i < 30; ++i) x += target - distort(k, x);
  return x;
}

bool project_point(const Intrinsics& k, const Vec3d& p, Vec2d& uv) {
  if (p.z() <= 1e-9) return false;
  const Vec2d xy = distort(k, Vec2d(p.x() / p.z(), p.y() / p.z()));
  uv = {k.fx * xy.x() + k.cx, k.fy * xy.y() + k.cy};
  return true;
}

CameraRays::CameraRays(const SensorConfig& s) : width_(s.width_px), height_(s.height_px) {
  corners_.resize((size_t(width_) + 1) * (size_t(height_) + 1));
  centres_.resize(size_t(width_) * size_t(height_));
  for (int v = 0; v <= height_; ++v)
    for (int u = 0; u <= width_; ++u)
      corners_[size_t(v) * (size_t(width_) + 1) + size_t(u)] = undistort_pixel(s.intrinsics, u - 0.5, v - 0.5).cast<float>();
  for (int v = 0; v < height_; ++v)
    for (int u = 0; u < width_; ++u) {
      const Vec2d c = undistort_pixel(s.intrinsics, u, v);
      centres_[size_t(v) * size_t(width_) + size_t(u)] = Vec3d(c.x(), c.y(), 1.0).normalized().cast<float>();
    }
}

}  // namespace cellguard::sim
