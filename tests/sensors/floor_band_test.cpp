#include "sensors/floor_band.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/geometry.hpp"

namespace cellguard {
namespace {

// The testbed workcell with only its first range camera, moved to look straight down.
WorkcellConfig one_downward_tof(double height_m) {
  WorkcellConfig cfg = testbed_workcell();
  SensorConfig s = cfg.sensors.front();
  EXPECT_EQ(s.modality, Modality::range);
  s.T_world_sensor = look_at(Vec3d(0, 0, height_m), Vec3d(0, 0, 0), Vec3d::UnitY());
  s.max_range_m = 10.0;
  cfg.sensors = {s};
  return cfg;
}

// Looking straight down, every floor point has z-depth h and a vertical ray: the band top is
// (2 + 2) sigma(h) everywhere the camera sees, sigma(h) = sigma_1m (1 + growth (h - 1)).
TEST(FloorBand, StraightDownIsFourSigmaOfTheHeight) {
  for (double h : {1.5, 2.0, 3.0}) {
    const WorkcellConfig cfg = one_downward_tof(h);
    const auto& r = cfg.sensors.front().range;
    const double sigma = r.noise_sigma_at_1m_m * (1.0 + r.noise_growth_per_m * (h - 1.0));
    const FloorBand fb = floor_hit_band(cfg);
    ASSERT_GT(fb.columns_seen, 0);
    EXPECT_LT(fb.columns_seen, fb.columns);  // a 44 x 35 degree camera does not see 4 x 4 m from 1.5 m
    EXPECT_NEAR(fb.max_m, 4 * sigma, 1e-9);
    EXPECT_NEAR(fb.p50_m, 4 * sigma, 1e-9);
    EXPECT_EQ(fb.worst_sensor, cfg.sensors.front().id);
  }
}

// A tilted view: the top is (2 + k) sigma(d) * |r_z| with d the z-depth; checked at the one
// floor point on the optical axis (r = the axis itself) against a direct computation.
TEST(FloorBand, TiltedViewScalesWithTheRayComponent) {
  WorkcellConfig cfg = one_downward_tof(2.0);
  SensorConfig& s = cfg.sensors.front();
  s.T_world_sensor = look_at(Vec3d(-1.0, 0, 2.0), Vec3d(0.5, 0, 0), Vec3d::UnitZ());
  const FloorBand fb = floor_hit_band(cfg, 1.0);
  const Vec3d axis = Vec3d(1.5, 0, -2.0);
  const double d = axis.norm();  // on the axis the z-depth is the range and r = axis / d
  const double sigma = s.range.noise_sigma_at_1m_m * (1.0 + s.range.noise_growth_per_m * (d - 1.0));
  const double on_axis = 3.0 * sigma * (2.0 / d);
  EXPECT_GT(fb.max_m, on_axis);  // farther floor points lie deeper and steeper
  EXPECT_GT(fb.p50_m, 0.5 * on_axis);
  EXPECT_LT(fb.p50_m, 2.0 * on_axis);
}

// The shipped layouts: the paper's testbed band stays below its 0.1 m clearance; the
// wide-angle examples set their clearance above their (wider, stereo) bands.
TEST(FloorBand, ShippedWorkcellsSetTheClearanceAboveTheBand) {
  const WorkcellConfig def = testbed_workcell();
  EXPECT_LT(floor_hit_band(def).max_m, def.people.floor_clearance_m);
  for (const char* f : {"examples/wide_fov/workcell.yaml", "examples/wide_fov/high_mount_workcell.yaml"}) {
    const WorkcellConfig cfg = load_workcell_file(std::filesystem::path(CELLGUARD_SOURCE_DIR) / f);
    const FloorBand fb = floor_hit_band(cfg);
    EXPECT_EQ(fb.columns_seen, fb.columns) << f;
    EXPECT_GT(fb.max_m, 0.1) << f;  // the stereo cameras' far floor
    EXPECT_LT(fb.max_m, cfg.people.floor_clearance_m) << f;
  }
}

}  // namespace
}  // namespace cellguard
