// A 7 cm-wide bar (a robot arm, a forearm) at 3 m is never lost at 5 cm voxels: every voxel
// holding its visible surface is occupied, and no voxel overlapping it is free, for random
// sub-voxel placements, both modalities and both integrators.
#include <gtest/gtest.h>

#include <random>

#include "fusion_test_util.hpp"

namespace cellguard {
namespace {

void check_bar(const SensorConfig& sensor, Integrator integrator, int trials, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> off(-0.05, 0.05), ang(-0.4, 0.4);
  int lost_surface = 0, freed = 0, surface_voxels = 0;
  for (int t = 0; t < trials; ++t) {
    WorkcellConfig c = fusion_test::wall_cell(0.05, 0);
    c.sensors.push_back(sensor);
    // Bar axis vertical (world z), at 3 m along the sensor's +x, shifted sideways.
    const double a = ang(rng);
    const Vec3d centre(3.0 * std::cos(a * 0.3), 3.0 * std::sin(a * 0.3) + off(rng), off(rng));
    synthetic::Scene scene;
    scene.floor = false;
    const double hw = 0.035;
    scene.boxes.push_back({{centre.x() - hw, centre.y() - hw, -0.5}, {centre.x() + hw, centre.y() + hw, 0.5}});
    const auto frames = fusion_test::render_all(c, scene);
    const auto g = fusion_test::fuse_once(c, frames.span(), integrator);
    const GridGeometry& geo = g.geometry();
    // Voxels overlapping the bar.
    const Vec3i lo = geo.voxel_of(scene.boxes[0].min_m + Vec3d(0, 0, 0.6)), hi = geo.voxel_of(scene.boxes[0].max_m - Vec3d(0, 0, 0.6));
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) freed += g.log_odds.at(x, y, z) <= c.fusion.free_threshold;
    // Voxels of the visible surface: the first hit of each pixel's ray.
    const DepthFrame& f = frames.frames[0];
    const CameraModel cam = CameraModel::from_config(sensor);
    for (int v = 0; v < f.depth_m.height(); ++v)
      for (int u = 0; u < f.depth_m.width(); ++u) {
        const float d = f.depth_m.at(u, v);
        if (d <= 0) continue;
        const Vec3d p = sensor.T_world_sensor * (cam.unproject(Vec2d(u, v)) * d);
        const Vec3i vox = geo.voxel_of(p);
        if (!geo.contains(vox)) continue;
        ++surface_voxels;
        lost_surface += g.log_odds.at(vox) < c.fusion.occupied_threshold;
      }
  }
  EXPECT_GT(surface_voxels, trials * 10);  // the bar was seen
  EXPECT_EQ(lost_surface, 0);
  EXPECT_EQ(freed, 0);
}

TEST(ThinBar, NeverLostByRangeCameraProjective) {
  check_bar(fusion_test::range_camera({0, 0, 0}, {1, 0, 0}), Integrator::projective, 12, 1);
}
TEST(ThinBar, NeverLostByStereoProjective) {
  check_bar(fusion_test::stereo_camera({0, 0, 0}, {1, 0, 0}), Integrator::projective, 6, 2);
}
TEST(ThinBar, NeverLostByRangeCameraRaycast) {
  check_bar(fusion_test::range_camera({0, 0, 0}, {1, 0, 0}), Integrator::raycast, 4, 3);
}

}  // namespace
}  // namespace cellguard
