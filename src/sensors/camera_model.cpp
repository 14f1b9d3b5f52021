#include "sensors/camera_model.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/config_error.hpp"
#include "core/lens.hpp"

namespace cellguard {

CameraModel::CameraModel(const Intrinsics& intrinsics, int width_px, int height_px)
    : k_(intrinsics), width_(width_px), height_(height_px) {}

Vec2d CameraModel::distort(const Vec2d& xy) const { return lens::distort(k_.distortion, xy); }

std::optional<Vec2d> CameraModel::undistort(const Vec2d& xy_distorted) const {
  if (!has_distortion()) return xy_distorted;
  return lens::undistort(k_.distortion, xy_distorted);
}

bool CameraModel::project(const Vec3d& p, Vec2d& uv) const {
  if (!(p.z() > 0.0)) return false;
  Vec2d xy(p.x() / p.z(), p.y() / p.z());
  if (has_distortion()) xy = distort(xy);
  uv = {k_.fx * xy.x() + k_.cx, k_.fy * xy.y() + k_.cy};
  return true;
}

Vec3d CameraModel::unproject(const Vec2d& uv) const {
  const std::optional<Vec2d> xy = undistort({(uv.x() - k_.cx) / k_.fx, (uv.y() - k_.cy) / k_.fy});
  if (!xy)
    throw ConfigError(fmt::format("{} of the {} x {} px image (no ray)", lens::no_ray_message(k_.distortion, uv.x(), uv.y()),
                                  width_, height_));
  return {xy->x(), xy->y(), 1.0};
}

PixelRays::PixelRays(const CameraModel& camera)
    : width_(camera.width_px()), height_(camera.height_px()),
      rays_(size_t(camera.width_px()) * size_t(camera.height_px())) {
  for (int v = 0; v < height_; ++v)
    for (int u = 0; u < width_; ++u)
      rays_[size_t(v) * size_t(width_) + size_t(u)] = camera.unproject(Vec2d(u, v)).cast<float>();
}

}  // namespace cellguard
