#pragma once
// A dense voxel grid of T over a GridGeometry: one flat array in memory order (x fastest).
#include <vector>

#include "core/grid_geometry.hpp"

namespace cellguard {

template <class T>
class Grid {
 public:
  Grid() = default;
  explicit Grid(const GridGeometry& geometry, T init = T{})
      : geometry_(geometry), data_(size_t(geometry.voxel_count()), init) {}

  const GridGeometry& geometry() const { return geometry_; }
  int64_t size() const { return int64_t(data_.size()); }
  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  T& operator[](int64_t i) { return data_[size_t(i)]; }
  const T& operator[](int64_t i) const { return data_[size_t(i)]; }
  T& at(int x, int y, int z) { return data_[size_t(geometry_.index(x, y, z))]; }
  const T& at(int x, int y, int z) const { return data_[size_t(geometry_.index(x, y, z))]; }
  T& at(const Vec3i& v) { return at(v.x(), v.y(), v.z()); }
  const T& at(const Vec3i& v) const { return at(v.x(), v.y(), v.z()); }
  void fill(T value) { std::fill(data_.begin(), data_.end(), value); }
  std::vector<T>& values() { return data_; }
  const std::vector<T>& values() const { return data_; }

 private:
  GridGeometry geometry_;
  std::vector<T> data_;
};

}  // namespace cellguard
