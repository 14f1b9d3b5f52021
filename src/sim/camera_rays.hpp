#pragma once
// Pixel ray directions of a sensor, computed once: the undistorted normalised coordinates
// at every pixel corner (Brown-Conrady undone iteratively), so that the direction through
// any point inside a pixel is a bilinear interpolation (exact without distortion), and the
// unit direction through every pixel centre. Sensor frame, OpenCV axes.
#include <vector>

#include "core/workcell_config.hpp"

namespace cellguard::sim {

class CameraRays {
 public:
  CameraRays() = default;
  explicit CameraRays(const SensorConfig& sensor);
  int width() const { return width_; }
  int height() const { return height_; }
  // Unit direction through the centre of pixel index v * width + u.
  const Vec3f& centre(int pixel) const { return centres_[size_t(pixel)]; }
  // Unit direction through image point (u + du, v + dv), du, dv in [-0.5, 0.5].
  Vec3d ray(int u, int v, double du, double dv) const {
    const size_t stride = size_t(width_) + 1;
    const Vec2f* c = corners_.data() + size_t(v) * stride + size_t(u);
    const double fx = du + 0.5, fy = dv + 0.5;
    const Vec2f top = c[0] * float(1 - fx) + c[1] * float(fx);
    const Vec2f bottom = c[stride] * float(1 - fx) + c[stride + 1] * float(fx);
    const Vec2f xy = top * float(1 - fy) + bottom * float(fy);
    return Vec3d(xy.x(), xy.y(), 1.0).normalized();
  }

 private:
  using Vec2f = Eigen::Vector2f;
  int width_ = 0, height_ = 0;
  std::vector<Vec2f> corners_;  // (width + 1) x (height + 1)
  std::vector<Vec3f> centres_;
};

// Normalised, undistorted image coordinates (x/z, y/z) of pixel position (u, v).
Vec2d undistort_pixel(const Intrinsics& k, double u, double v);
// Pixel position of a sensor-frame point (with distortion); false if behind the camera.
bool project_point(const Intrinsics& k, const Vec3d& p_sensor, Vec2d& uv);

}  // namespace cellguard::sim
