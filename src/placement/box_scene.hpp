#pragma once
// An analytic scene of oriented boxes and infinite planes: the test scenes of the placement
// tool (empty cell, wall, symmetric layouts), where the right answer can be computed by hand.
#include <vector>

#include "placement/ray_scene.hpp"

namespace cellguard::placement {

class BoxScene final : public RayScene {
 public:
  // A solid box: half extents along the axes of T_world_box, centred on its origin.
  void add_box(const Pose3d& T_world_box, const Vec3d& half_extent_m);
  void add_aabb(const Vec3d& min_m, const Vec3d& max_m);
  // A two-sided infinite plane through point_m with the given normal.
  void add_plane(const Vec3d& point_m, const Vec3d& normal);

  void first_hits(std::span<const Ray> rays, std::span<float> t_hit_m) const override;
  // One ray, double precision (the reference for the batch call).
  double first_hit(const Vec3d& origin_m, const Vec3d& dir, double t_max_m) const;

 private:
  struct Box {
    Pose3d T_box_world;
    Vec3d half_extent_m;
  };
  struct Plane {
    Vec3d normal;
    double offset_m;  // normal . p = offset_m on the plane
  };
  std::vector<Box> boxes_;
  std::vector<Plane> planes_;
};

}  // namespace cellguard::placement
