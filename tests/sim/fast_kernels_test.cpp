// The simulator's fast kernels against their simple reference twins: the split trace (static
// scene once, dynamic bodies up to its hit) against the full scene, and the cameras' fast
// renderers against their reference renderers, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/rng.hpp"
#include "sim/simulator.hpp"

namespace cellguard::sim {
namespace {

TEST(Scene, SplitTraceGivesTheSameHitAsTheFullScene) {
  Simulator sim(testbed_scenario(), SimulatorOptions{false, false});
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
  expect_same_frames(testbed_scenario(), {9.0, 14.0, 14.5});
}

TEST(Cameras, FastRenderersGiveTheReferenceFramesWithInterferenceAndWithoutBlur) {
  Scenario sc = testbed_scenario();
  sc.artifacts.interference = true;
  expect_same_frames(sc, {14.0});
  sc.artifacts.interference = false;
  sc.artifacts.motion_blur = false;
  sc.artifacts.mixed_pixels = false;
  expect_same_frames(sc, {14.0});
}

// The cameras' noise draws (ziggurat) against the Box-Muller twin: the same standard normal.
// Moments and quantiles of 2M draws each; the tolerances are about 5 standard errors.
TEST(PixelRng, ZigguratGaussianMatchesBoxMuller) {
  constexpr int kN = 2000000;
  std::vector<double> zig, bm;
  zig.reserve(kN);
  bm.reserve(kN);
  for (int i = 0; i < kN / 100; ++i) {
    PixelRng a(12345, uint64_t(i)), b(54321, uint64_t(i));
    for (int j = 0; j < 100; ++j) {
      zig.push_back(a.gaussian());
      bm.push_back(b.normal());
    }
  }
  for (const auto* v : {&zig, &bm}) {
    double m1 = 0, m2 = 0, m4 = 0;
    for (double x : *v) {
      m1 += x;
      m2 += x * x;
      m4 += x * x * x * x;
    }
    m1 /= kN;
    m2 /= kN;
    m4 /= kN;
    EXPECT_NEAR(m1, 0.0, 5 * std::sqrt(1.0 / kN));
    EXPECT_NEAR(m2, 1.0, 5 * std::sqrt(2.0 / kN));
    EXPECT_NEAR(m4, 3.0, 5 * std::sqrt(96.0 / kN));
  }
  std::sort(zig.begin(), zig.end());
  std::sort(bm.begin(), bm.end());
  // Quantiles of N(0, 1) at 0.1 %, 2.5 %, 16 %, 50 %, 84 %, 97.5 %, 99.9 %.
  const double p[] = {0.001, 0.025, 0.16, 0.5, 0.84, 0.975, 0.999};
  const double q[] = {-3.0902, -1.9600, -0.99446, 0.0, 0.99446, 1.9600, 3.0902};
  for (int i = 0; i < 7; ++i) {
    const size_t k = size_t(p[i] * kN);
    EXPECT_NEAR(zig[k], q[i], 0.02) << p[i];
    EXPECT_NEAR(bm[k], q[i], 0.02) << p[i];
  }
  EXPECT_GT(zig.front(), -7.0);
  EXPECT_LT(zig.front(), -4.0) << "the tail beyond the ziggurat's base layer is sampled";
}

}  // namespace
}  // namespace cellguard::sim
