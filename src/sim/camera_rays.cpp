#include "sim/camera_rays.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "core/config_error.hpp"
#include "core/lens.hpp"

namespace cellguard::sim {

namespace {

// The undistorted normalised coordinates of pixel position (u, v), or a ConfigError: a NaN
// or runaway direction here reaches Embree, which aborts on it (QA F2). Loaded workcells
// are checked at load (lens::lens_problem); this guards sensors built in code.
Vec2d ray_xy(const Intrinsics& k, double u, double v, std::string_view sensor_id) {
  const Vec2d target((u - k.cx) / k.fx, (v - k.cy) / k.fy);
  if (!k.has_distortion()) return target;
  if (const std::optional<Vec2d> xy = lens::undistort(k.distortion, target)) return *xy;
  const std::string who = sensor_id.empty() ? "" : fmt::format("sensor '{}': ", sensor_id);
  throw ConfigError(fmt::format("{}{} (no ray)", who, lens::no_ray_message(k.distortion, u, v)));
}

}  // namespace

Vec2d undistort_pixel(const Intrinsics& k, double u, double v) { return ray_xy(k, u, v, ""); }

bool project_point(const Intrinsics& k, const Vec3d& p, Vec2d& uv) {
  if (p.z() <= 1e-9) return false;
  const Vec2d xy = lens::distort(k.distortion, Vec2d(p.x() / p.z(), p.y() / p.z()));
  uv = {k.fx * xy.x() + k.cx, k.fy * xy.y() + k.cy};
  return true;
}

void ViewRects::build(std::span<const Aabb> boxes, const Pose3d& T, const CameraRays* rays) {
  rects_.clear();
  unbounded_ = false;
  box_count_ = int(boxes.size());
  tile_start_.clear();
  tile_rects_.clear();
  tiles_x_ = 0;
  if (rays) {
    tiles_x_ = rays->tiles_x();
    tile_start_.assign(size_t(rays->tiles_x()) * size_t(rays->tiles_y()) + 1, 0);
  }
  const Pose3d T_sensor_world = T.inverse(Eigen::Isometry);
  // Margins: the boxes (world) for Embree's single-precision geometry, the rectangles for the
  // single-precision ray directions; both far larger than the rounding they cover.
  constexpr double kBoxMargin_m = 1e-3, kRectMargin = 1e-5, kMinDepth_m = 1e-3;
  for (const Aabb& b : boxes) {
    Rect r{1e300, 1e300, -1e300, -1e300};
    for (int c = 0; c < 8; ++c) {
      const Vec3d p_world((c & 1 ? b.max_m.x() + kBoxMargin_m : b.min_m.x() - kBoxMargin_m),
                          (c & 2 ? b.max_m.y() + kBoxMargin_m : b.min_m.y() - kBoxMargin_m),
                          (c & 4 ? b.max_m.z() + kBoxMargin_m : b.min_m.z() - kBoxMargin_m));
      const Vec3d p = T_sensor_world * p_world;
      if (p.z() < kMinDepth_m) {
        unbounded_ = true;
        return;
      }
      const double x = p.x() / p.z(), y = p.y() / p.z();
      r.x0 = std::min(r.x0, x);
      r.y0 = std::min(r.y0, y);
      r.x1 = std::max(r.x1, x);
      r.y1 = std::max(r.y1, y);
    }
    r.x0 -= kRectMargin;
    r.y0 -= kRectMargin;
    r.x1 += kRectMargin;
    r.y1 += kRectMargin;
    rects_.push_back(r);
  }
  if (!rays) return;
  const size_t tiles = tile_start_.size() - 1;
  for (size_t t = 0; t < tiles; ++t) {
    tile_start_[t] = int(tile_rects_.size());
    const Rect& tb = rays->tile_bounds(int(t));
    for (size_t i = 0; i < rects_.size(); ++i) {
      const Rect& r = rects_[i];
      if (r.x0 <= tb.x1 && r.x1 >= tb.x0 && r.y0 <= tb.y1 && r.y1 >= tb.y0) tile_rects_.push_back(int(i));
    }
  }
  tile_start_[tiles] = int(tile_rects_.size());
}

CameraRays::CameraRays(const SensorConfig& s) : width_(s.width_px), height_(s.height_px) {
  corners_.resize((size_t(width_) + 1) * (size_t(height_) + 1));
  centres_.resize(size_t(width_) * size_t(height_));
  for (int v = 0; v <= height_; ++v)
    for (int u = 0; u <= width_; ++u)
      corners_[size_t(v) * (size_t(width_) + 1) + size_t(u)] =
          ray_xy(s.intrinsics, u - 0.5, v - 0.5, s.id).cast<float>();
  for (int v = 0; v < height_; ++v)
    for (int u = 0; u < width_; ++u) {
      const Vec2d c = ray_xy(s.intrinsics, u, v, s.id);
      centres_[size_t(v) * size_t(width_) + size_t(u)] = Vec3d(c.x(), c.y(), 1.0).normalized().cast<float>();
    }
  // Tile bounds: a footprint direction is normalize(bilinear mix of the pixel's corners), so
  // its x/z, y/z lie in the corners' box up to rounding; centre directions are taken as the
  // cameras use them (float, cast to double).
  tile_bounds_.assign(size_t(tiles_x()) * size_t(tiles_y()), Rect{1e300, 1e300, -1e300, -1e300});
  const auto grow = [&](int u, int v, double x, double y) {
    Rect& r = tile_bounds_[size_t(v / kTile) * size_t(tiles_x()) + size_t(u / kTile)];
    r.x0 = std::min(r.x0, x);
    r.y0 = std::min(r.y0, y);
    r.x1 = std::max(r.x1, x);
    r.y1 = std::max(r.y1, y);
  };
  for (int v = 0; v < height_; ++v)
    for (int u = 0; u < width_; ++u) {
      for (int c = 0; c < 4; ++c) {
        const Vec2f& p = corners_[size_t(v + c / 2) * (size_t(width_) + 1) + size_t(u + c % 2)];
        grow(u, v, p.x(), p.y());
      }
      const Vec3d d = centres_[size_t(v) * size_t(width_) + size_t(u)].cast<double>();
      grow(u, v, d.x() / d.z(), d.y() / d.z());
    }
  for (Rect& r : tile_bounds_) {
    const double m = 1e-6 * (1.0 + std::max({std::abs(r.x0), std::abs(r.x1), std::abs(r.y0), std::abs(r.y1)}));
    r.x0 -= m;
    r.y0 -= m;
    r.x1 += m;
    r.y1 += m;
  }
}

}  // namespace cellguard::sim
