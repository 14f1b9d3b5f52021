#pragma once
// A scene plus voxel occluders: the posed robots as their (conservative) voxel occupancy.
// The occupancy over-approximates the robot by up to a voxel, so the robot casts at least
// its real shadow: coverage is never over-reported because of it.
#include "core/bit_grid.hpp"
#include "placement/ray_scene.hpp"

namespace cellguard::placement {

class OccluderScene final : public RayScene {
 public:
  // Both must outlive this object.
  OccluderScene(const RayScene& base, const BitGrid& occupied);
  void first_hits(std::span<const Ray> rays, std::span<float> t_hit_m) const override;

 private:
  const RayScene& base_;
  const BitGrid& occupied_;
  GridGeometry box_;   // the sub-grid holding every occupied voxel (DDA runs only there)
  Vec3i box_min_ = Vec3i::Zero();
  bool empty_ = true;
};

}  // namespace cellguard::placement
