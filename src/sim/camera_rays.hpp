#pragma once
// Pixel ray directions of a sensor, computed once: the undistorted normalised coordinates
// at every pixel corner (Brown-Conrady undone iteratively), so that the direction through
// any point inside a pixel is a bilinear interpolation (exact without distortion), and the
// unit direction through every pixel centre. Sensor frame, OpenCV axes.
#include <span>
#include <vector>

#include "core/geometry.hpp"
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
  // Tiles of kTile x kTile pixels; tile_bounds(t): a rectangle in normalised image coordinates
  // (x/z, y/z) that holds every direction through the footprints of its pixels (ray()) and
  // through their centres (centre()), slightly enlarged against rounding.
  static constexpr int kTile = 8;
  int tiles_x() const { return (width_ + kTile - 1) / kTile; }
  int tiles_y() const { return (height_ + kTile - 1) / kTile; }
  struct Rect {
    double x0, y0, x1, y1;
  };
  const Rect& tile_bounds(int tile) const { return tile_bounds_[size_t(tile)]; }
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
  std::vector<Rect> tile_bounds_;
};

// Where world boxes can appear in a camera: per box, a rectangle in normalised undistorted
// image coordinates (x/z, y/z, sensor frame) that holds the central projection of the whole
// box, a little enlarged; unbounded when the box reaches behind the camera. A ray from the
// camera centre whose direction lies in no rectangle cannot meet any of the boxes.
class ViewRects {
 public:
  // With `rays`, also lists per tile of rays' pixels the rectangles that overlap it, so that
  // for_candidates(u, v, ...) tests only those.
  void build(std::span<const Aabb> boxes_world, const Pose3d& T_world_sensor, const CameraRays* rays = nullptr);
  // Could the ray with sensor-frame direction d (d.z() > 0) meet one of the boxes?
  bool may_hit(const Vec3d& d_sensor) const {
    if (unbounded_) return true;
    if (d_sensor.z() <= 0) return false;  // every box lies in front of the camera
    const double x = d_sensor.x() / d_sensor.z(), y = d_sensor.y() / d_sensor.z();
    for (const Rect& r : rects_)
      if (x >= r.x0 && x <= r.x1 && y >= r.y0 && y <= r.y1) return true;
    return false;
  }
  bool empty() const { return rects_.empty() && !unbounded_; }
  // Calls f(i) for the boxes i whose rectangle holds direction d (sensor frame; every box when
  // one reaches behind the camera) until f returns true; returns whether one did. A ray
  // whose direction lies in no rectangle meets none of the boxes.
  template <class F>
  bool any_candidate(const Vec3d& d_sensor, const F& f) const {
    if (unbounded_) return any_box(f);
    if (d_sensor.z() <= 0) return false;
    const double x = d_sensor.x() / d_sensor.z(), y = d_sensor.y() / d_sensor.z();
    for (size_t i = 0; i < rects_.size(); ++i)
      if (inside(rects_[i], x, y) && f(int(i))) return true;
    return false;
  }
  // The same for a direction through the footprint of pixel (u, v) of the CameraRays given
  // to build(), testing only the rectangles that overlap the pixel's tile.
  template <class F>
  bool any_candidate(int u, int v, const Vec3d& d_sensor, const F& f) const {
    if (unbounded_) return any_box(f);
    if (d_sensor.z() <= 0) return false;
    const int t = (v / CameraRays::kTile) * tiles_x_ + u / CameraRays::kTile;
    const int b = tile_start_[size_t(t)], e = tile_start_[size_t(t) + 1];
    if (b == e) return false;
    const double x = d_sensor.x() / d_sensor.z(), y = d_sensor.y() / d_sensor.z();
    for (int k = b; k < e; ++k) {
      const int i = tile_rects_[size_t(k)];
      if (inside(rects_[size_t(i)], x, y) && f(i)) return true;
    }
    return false;
  }
  // No rectangle overlaps the tile of pixel (u, v) (and none is unbounded).
  bool tile_clear(int u, int v) const {
    if (unbounded_) return false;
    const int t = (v / CameraRays::kTile) * tiles_x_ + u / CameraRays::kTile;
    return tile_start_[size_t(t)] == tile_start_[size_t(t) + 1];
  }

 private:
  using Rect = CameraRays::Rect;
  static bool inside(const Rect& r, double x, double y) { return x >= r.x0 && x <= r.x1 && y >= r.y0 && y <= r.y1; }
  template <class F>
  bool any_box(const F& f) const {
    for (int i = 0; i < box_count_; ++i)
      if (f(i)) return true;
    return false;
  }
  std::vector<Rect> rects_;
  bool unbounded_ = false;
  int box_count_ = 0;
  int tiles_x_ = 0;
  std::vector<int> tile_start_, tile_rects_;  // per tile, its overlapping rectangles
};

// Normalised, undistorted image coordinates (x/z, y/z) of pixel position (u, v).
Vec2d undistort_pixel(const Intrinsics& k, double u, double v);
// Pixel position of a sensor-frame point (with distortion); false if behind the camera.
bool project_point(const Intrinsics& k, const Vec3d& p_sensor, Vec2d& uv);

}  // namespace cellguard::sim
