#pragma once
// Shared helpers of the placement tests: analytic sensors and scenes.
#include <cmath>

#include "core/geometry.hpp"
#include "placement/box_scene.hpp"
#include "placement/observation.hpp"

namespace cellguard::placement::testing {

// A range camera like the default SR4000 (176 x 144, 43.6 x 34.6 deg).
inline SensorView range_camera(const Vec3d& eye_m, const Vec3d& target_m, std::string id = "cam",
                               double min_range_m = 0.1, double max_range_m = 5.0) {
  SensorView v;
  v.id = std::move(id);
  Intrinsics k;
  k.fx = 220.0;
  k.fy = 231.0;
  k.cx = 87.5;
  k.cy = 71.5;
  v.camera = CameraModel(k, 176, 144);
  v.T_world_sensor = look_at(eye_m, target_m);
  v.min_range_m = min_range_m;
  v.max_range_m = max_range_m;
  return v;
}

// The testbed cell's box: 4 m x 4 m x 2 m.
inline GridGeometry cell_grid(double voxel_m) {
  return GridGeometry(Vec3d(-2, -2, 0), Vec3d(2, 2, 2), voxel_m);
}

inline void add_floor(BoxScene& scene) { scene.add_plane(Vec3d::Zero(), Vec3d::UnitZ()); }

// Signed distances of a world point to the four side planes of the sensor's frustum
// (through the outer pixel edges), positive inside. Built from the corner rays only, it
// does not share code with the projection of the kernel.
struct Frustum {
  Vec3d origin;
  Vec3d normal[4];
  explicit Frustum(const SensorView& v) {
    const CameraModel& c = v.camera;
    const double u0 = -0.5, u1 = c.width_px() - 0.5, v0 = -0.5, v1 = c.height_px() - 0.5;
    const Vec3d corner[4] = {c.unproject({u0, v0}), c.unproject({u1, v0}), c.unproject({u1, v1}),
                             c.unproject({u0, v1})};
    origin = v.T_world_sensor.translation();
    const Vec3d inside(0, 0, 1);
    for (int i = 0; i < 4; ++i) {
      Vec3d n = corner[i].cross(corner[(i + 1) % 4]).normalized();
      if (n.dot(inside) < 0) n = -n;
      normal[i] = v.T_world_sensor.linear() * n;
    }
  }
  double min_distance(const Vec3d& p) const {
    double d = 1e300;
    for (const Vec3d& n : normal) d = std::min(d, n.dot(p - origin));
    return d;
  }
};

}  // namespace cellguard::placement::testing
