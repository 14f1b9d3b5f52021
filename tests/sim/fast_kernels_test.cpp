// The simulator's fast kernels against their simple reference twins: the split trace (static
// scene once, dynamic bodies up to its hit) against the full scene, and the cameras' fast
// renderers against their reference renderers, bit for bit.
#include <gtest/gtest.h>

#include "sim/rng.hpp"
#include "sim/simulator.hpp"

namespace cellguard::sim {
namespace {

TEST(Scene, SplitTraceGivesTheSameHitAsTheFullScene) {
  Simulator sim(default_scenario(), SimulatorOptions{false, false});
  const World& world = sim.world();
  int hits = 0, dynamic_hits = 0;
  for (double t : {9.0, 14.0, 14.5}) {
    for (int s = 0; s < 4; ++s) {
      DepthFrame f;
      sim.render_frame(s, t, 7, f);  // leaves the scene posed for this exposure
      const Scene& scene = world.scene();
      const SensorConfig& cfg = world.workcell().sensors[size_t(s)];
      const CameraRays rays(cfg);
      const Mat3d R = cfg.T_world_sensor.linear();
      const Vec3d org = cfg.T_world_sensor.translation();
      PixelRng rng(uint64_t(s) * 31 + uint64_t(t * 10), 0);
      for (int v = 0; v < cfg.height_px; v += 2)
        for (int u = 0; u < cfg.width_px; u += 2) {
          const Vec3d dir = R * rays.ray(u, v, rng.uniform() - 0.5, rng.uniform() - 0.5);
          const auto time = float(rng.uniform());
          Hit full, split;
          const bool a = scene.intersect(org, dir, 0.02, 15.0, time, full, true);
          const bool b = scene.intersect_split(org, dir, 0.02, 15.0, time, split, true);
          ASSERT_EQ(a, b) << s << " " << u << " " << v;
          if (!a) continue;
          ++hits;
          dynamic_hits += label_kind(full.label) != LabelKind::static_object;
          ASSERT_EQ(full.distance_m, split.distance_m) << s << " " << u << " " << v;
          EXPECT_EQ(full.label, split.label);
          EXPECT_EQ(full.material, split.material);
          EXPECT_TRUE(full.normal_world == split.normal_world);
          EXPECT_TRUE(full.p_local_m == split.p_local_m);
        }
    }
  }
  EXPECT_GT(hits, 100000);
  EXPECT_GT(dynamic_hits, 2000) << "the worker and the robot must be in view";
}

void expect_same_frames(const Scenario& sc, std::initializer_list<double> times) {
  Simulator fast(sc, SimulatorOptions{false, false});
  Simulator reference(sc, SimulatorOptions{.ground_truth = false, .truth_images = false, .reference_kernels = true});
  for (double t : times)
    for (int s = 0; s < int(sc.workcell.sensors.size()); ++s) {
      DepthFrame a, b;
      fast.render_frame(s, t, 11, a);
      reference.render_frame(s, t, 11, b);
      int64_t valid = 0;
      for (int64_t i = 0; i < a.depth_m.size(); ++i) valid += a.depth_m[i] > 0;
      EXPECT_GT(valid, a.depth_m.size() / 10) << s << " at " << t;
      EXPECT_TRUE(a.depth_m == b.depth_m) << s << " at " << t;
      EXPECT_TRUE(a.intensity == b.intensity) << s << " at " << t;
    }
}

TEST(Cameras, FastRenderersGiveTheReferenceFramesBitForBit) {
  expect_same_frames(default_scenario(), {9.0, 14.0, 14.5});
}

TEST(Cameras, FastRenderersGiveTheReferenceFramesWithInterferenceAndWithoutBlur) {
  Scenario sc = default_scenario();
  sc.artifacts.interference = true;
  expect_same_frames(sc, {14.0});
  sc.artifacts.interference = false;
  sc.artifacts.motion_blur = false;
  sc.artifacts.mixed_pixels = false;
  expect_same_frames(sc, {14.0});
}

}  // namespace
}  // namespace cellguard::sim
