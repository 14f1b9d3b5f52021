#pragma once
// Pinhole camera with optional Brown-Conrady distortion (OpenCV order k1 k2 p1 p2 k3).
// Pixel centres lie at integer (u, v); pixel (i, j) covers [i-0.5, i+0.5) x [j-0.5, j+0.5).
// Camera frame: OpenCV (x right, y down, z forward).
#include <optional>
#include <vector>

#include "core/geometry.hpp"
#include "core/workcell_config.hpp"

namespace cellguard {

class CameraModel {
 public:
  CameraModel() = default;
  CameraModel(const Intrinsics& intrinsics, int width_px, int height_px);
  static CameraModel from_config(const SensorConfig& s) {
    return CameraModel(s.intrinsics, s.width_px, s.height_px);
  }

  const Intrinsics& intrinsics() const { return k_; }
  int width_px() const { return width_; }
  int height_px() const { return height_; }
  bool has_distortion() const { return k_.has_distortion(); }

  // Normalised image coordinates (x/z, y/z) -> distorted normalised coordinates
  // (core/lens.hpp, the formula the config check verified).
  Vec2d distort(const Vec2d& xy) const;
  // Inverse of distort() (lens::undistort); nullopt where the lens has no inverse.
  std::optional<Vec2d> undistort(const Vec2d& xy_distorted) const;

  // Pixel of a camera-frame point; false when it lies on or behind the image plane (z <= 0).
  bool project(const Vec3d& p_sensor_m, Vec2d& uv_px) const;
  // The ray of pixel (u, v) scaled to z = 1 (so depth_m * ray is the camera-frame point).
  // Throws ConfigError where the distortion cannot be inverted: a loaded workcell never
  // gets there (lens::lens_problem at load), intrinsics built in code might, and a NaN ray
  // would crash the ray caster instead.
  Vec3d unproject(const Vec2d& uv_px) const;

 private:
  Intrinsics k_;
  int width_ = 0;
  int height_ = 0;
};

// Per-pixel rays (z = 1, distortion undone) of a camera, computed once at start-up so that
// depth -> points is one multiply per coordinate in the cycle.
class PixelRays {
 public:
  PixelRays() = default;
  explicit PixelRays(const CameraModel& camera);
  int width_px() const { return width_; }
  int height_px() const { return height_; }
  const Vec3f& ray(int u, int v) const { return rays_[size_t(v) * size_t(width_) + size_t(u)]; }
  const Vec3f& operator[](int64_t i) const { return rays_[size_t(i)]; }

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<Vec3f> rays_;
};

}  // namespace cellguard
