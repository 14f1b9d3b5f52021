#include "sensors/camera_model.hpp"

#include <cmath>

namespace cellguard {

CameraModel::CameraModel(const Intrinsics& intrinsics, int width_px, int height_px)
    : k_(intrinsics), width_(width_px), height_(height_px) {}

Vec2d CameraModel::distort(const Vec2d& xy) const {
  const auto& d = k_.distortion;  // k1 k2 p1 p2 k3
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  return {x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x),
          y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y};
}

Vec2d CameraModel::undistort(const Vec2d& xy_distorted) const {
  if (!has_distortion()) return xy_distorted;
  // Fixed point of xy = xy_d - (distort(xy) - xy).
  Vec2d xy = xy_distorted;
  for (int it = 0; it < 20; ++it) {
    const Vec2d err = distort(xy) - xy_distorted;
    xy -= err;
    if (err.squaredNorm() < 1e-18) break;
  }
  return xy;
}

bool CameraModel::project(const Vec3d& p, Vec2d& uv) const {
  if (!(p.z() > 0.0)) return false;
  Vec2d xy(p.x() / p.z(), p.y() / p.z());
  if (has_distortion()) xy = distort(xy);
  uv = {k_.fx * xy.x() + k_.cx, k_.fy * xy.y() + k_.cy};
  return true;
}

Vec3d CameraModel::unproject(const Vec2d& uv) const {
  const Vec2d xy = undistort({(uv.x() - k_.cx) / k_.fx, (uv.y() - k_.cy) / k_.fy});
  return {xy.x(), xy.y(), 1.0};
}

PixelRays::PixelRays(const CameraModel& camera)
    : width_(camera.width_px()), height_(camera.height_px()),
      rays_(size_t(camera.width_px()) * size_t(camera.height_px())) {
  for (int v = 0; v < height_; ++v)
    for (int u = 0; u < width_; ++u)
      rays_[size_t(v) * size_t(width_) + size_t(u)] = camera.unproject(Vec2d(u, v)).cast<float>();
}

}  // namespace cellguard
