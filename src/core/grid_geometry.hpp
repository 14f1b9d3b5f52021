#pragma once
// The one grid geometry every volumetric grid of a workcell shares: an axis-aligned box
// split into cubic voxels, x fastest in memory, then y, then z.
#include <cmath>
#include <cstdint>

#include "core/geometry.hpp"

namespace cellguard {

class GridGeometry {
 public:
  GridGeometry() = default;
  // The grid starts at min_m and covers at least max_m: dims = ceil((max - min) / voxel).
  // Throws std::invalid_argument for a non-positive voxel size or an empty box.
  GridGeometry(const Vec3d& min_m, const Vec3d& max_m, double voxel_size_m);

  const Vec3d& origin_m() const { return origin_m_; }  // min corner of voxel (0,0,0)
  double voxel_size_m() const { return voxel_size_m_; }
  const Vec3i& dims() const { return dims_; }
  int nx() const { return dims_.x(); }
  int ny() const { return dims_.y(); }
  int nz() const { return dims_.z(); }
  int64_t voxel_count() const { return int64_t(dims_.x()) * dims_.y() * dims_.z(); }
  // The box the voxels really cover (max may exceed the requested max by < one voxel).
  Aabb bounds() const { return {origin_m_, origin_m_ + dims_.cast<double>() * voxel_size_m_}; }

  bool contains(int x, int y, int z) const {
    return unsigned(x) < unsigned(dims_.x()) && unsigned(y) < unsigned(dims_.y()) &&
           unsigned(z) < unsigned(dims_.z());
  }
  bool contains(const Vec3i& v) const { return contains(v.x(), v.y(), v.z()); }

  int64_t index(int x, int y, int z) const {
    return int64_t(x) + int64_t(dims_.x()) * (int64_t(y) + int64_t(dims_.y()) * z);
  }
  int64_t index(const Vec3i& v) const { return index(v.x(), v.y(), v.z()); }
  Vec3i coords(int64_t idx) const {
    const int64_t plane = int64_t(dims_.x()) * dims_.y();
    const int z = int(idx / plane);
    const int64_t r = idx - int64_t(z) * plane;
    return {int(r % dims_.x()), int(r / dims_.x()), z};
  }

  // Voxel holding the world point (floor); may lie outside the grid: check contains().
  Vec3i voxel_of(const Vec3d& p_world_m) const {
    const Vec3d f = (p_world_m - origin_m_) * inv_voxel_size_;
    return {int(std::floor(f.x())), int(std::floor(f.y())), int(std::floor(f.z()))};
  }
  Vec3d center_of(const Vec3i& v) const {
    return origin_m_ + (v.cast<double>() + Vec3d::Constant(0.5)) * voxel_size_m_;
  }
  Vec3d min_corner_of(const Vec3i& v) const { return origin_m_ + v.cast<double>() * voxel_size_m_; }

  bool operator==(const GridGeometry& o) const {
    return origin_m_ == o.origin_m_ && voxel_size_m_ == o.voxel_size_m_ && dims_ == o.dims_;
  }
  bool operator!=(const GridGeometry& o) const { return !(*this == o); }

 private:
  Vec3d origin_m_ = Vec3d::Zero();
  double voxel_size_m_ = 1.0;
  double inv_voxel_size_ = 1.0;
  Vec3i dims_ = Vec3i::Zero();
};

}  // namespace cellguard
