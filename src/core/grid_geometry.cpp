#include "core/grid_geometry.hpp"

#include <stdexcept>

namespace cellguard {

GridGeometry::GridGeometry(const Vec3d& min_m, const Vec3d& max_m, double voxel_size_m)
    : origin_m_(min_m), voxel_size_m_(voxel_size_m) {
  if (!(voxel_size_m > 0.0) || !std::isfinite(voxel_size_m))
    throw std::invalid_argument("GridGeometry: voxel size must be > 0");
  if (!((max_m.array() > min_m.array()).all()))
    throw std::invalid_argument("GridGeometry: max must exceed min on every axis");
  inv_voxel_size_ = 1.0 / voxel_size_m;
  for (int a = 0; a < 3; ++a) {
    // Tolerate float noise: 4.0 / 0.05 must give 80 voxels, not 81.
    dims_[a] = int(std::ceil((max_m[a] - min_m[a]) / voxel_size_m - 1e-9));
    if (dims_[a] < 1) dims_[a] = 1;
  }
}

}  // namespace cellguard
