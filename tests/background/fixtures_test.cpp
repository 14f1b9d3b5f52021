// Declared fixtures: which voxels are trusted as solid, that the learner seals a declared box
// whose face the sensors never saw, and that the monitor reports a fixture that is not there.
#include "background/fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "background/background_model.hpp"
#include "background/synthetic_cell.hpp"

namespace cellguard::background {
namespace {

// The testbed workcell's grid: origin (-2, -2, 0), 5 cm voxels.
FixtureConfig box(Vec3d size, Vec3d at, double yaw_rad = 0.0) { return {"box", size, at, yaw_rad}; }

TEST(FixtureVoxels, OnlyCubesWhollyInsideTheBoxAndOneVoxelDeeperForTheCheck) {
  const GridGeometry g = testbed_workcell().grid();
  // Aligned with the grid: x, y in [-0.5, -0.1] (voxels 30..37), z in [0, 0.4] (0..7).
  const FixtureConfig aligned = box({0.4, 0.4, 0.4}, {-0.3, -0.3, 0.0});
  EXPECT_EQ(fixture_voxels(g, aligned, 0.0).size(), 8u * 8u * 8u);
  // One voxel deep: 6 x 6 voxels across, and 6 layers (the bottom layer's cube grown by a
  // voxel reaches below the box).
  EXPECT_EQ(fixture_voxels(g, aligned, g.voxel_size_m()).size(), 6u * 6u * 6u);
  // Shifted by 2 cm, the voxels the faces cut are left out: x in [-0.48, -0.08] holds 31..37.
  const auto shifted = fixture_voxels(g, box({0.4, 0.4, 0.4}, {-0.28, -0.3, 0.0}), 0.0);
  EXPECT_EQ(shifted.size(), 7u * 8u * 8u);
  for (const Vec3i& v : shifted) EXPECT_TRUE(v.x() >= 31 && v.x() <= 37) << v.transpose();
}

// A turned box: every voxel returned lies inside (all eight corners, checked in the box's
// own frame by the inverse rotation), and every voxel whose circumscribed sphere lies inside
// is returned.
TEST(FixtureVoxels, TurnedBoxesHoldExactlyTheirInsideCubes) {
  const GridGeometry g = testbed_workcell().grid();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> size(0.2, 1.0), pos(-1.0, 1.0), yaw(-3.2, 3.2);
  const double vs = g.voxel_size_m();
  for (int trial = 0; trial < 20; ++trial) {
    const FixtureConfig f = box({size(rng), size(rng), size(rng)}, {pos(rng), pos(rng), 0.0}, yaw(rng));
    const auto in_box = [&](const Vec3d& p, double margin) {
      const Vec3d d = p - (f.at_m + Vec3d(0, 0, 0.5 * f.size_m.z()));
      const double u = std::cos(-f.yaw_rad) * d.x() - std::sin(-f.yaw_rad) * d.y();
      const double w = std::sin(-f.yaw_rad) * d.x() + std::cos(-f.yaw_rad) * d.y();
      return std::abs(u) <= 0.5 * f.size_m.x() - margin + 1e-9 && std::abs(w) <= 0.5 * f.size_m.y() - margin + 1e-9 &&
             std::abs(d.z()) <= 0.5 * f.size_m.z() - margin + 1e-9;
    };
    BitGrid got(g);
    for (const Vec3i& v : fixture_voxels(g, f, 0.0)) {
      got.set(v);
      const Vec3d a = g.min_corner_of(v);
      for (int k = 0; k < 8; ++k)
        EXPECT_TRUE(in_box(a + Vec3d(k & 1 ? vs : 0, k & 2 ? vs : 0, k & 4 ? vs : 0), 0.0)) << trial;
    }
    const double sphere = 0.5 * std::sqrt(3.0) * vs;
    int64_t must = 0;
    for (int z = 0; z < g.nz(); ++z)
      for (int y = 0; y < g.ny(); ++y)
        for (int x = 0; x < g.nx(); ++x)
          if (in_box(g.center_of(Vec3i(x, y, z)), sphere)) {
            ++must;
            EXPECT_TRUE(got.test(x, y, z)) << trial << " voxel " << x << " " << y << " " << z;
          }
    EXPECT_GE(got.count(), must);
  }
}

// The shell of a box with a 2 x 2 hole in one face (the accessibility analysis alone opens
// it: BackgroundModel.AOneVoxelHoleInAFaceDoesNotOpenABoxButATwoByTwoHoleDoes) is sealed
// when the box is declared, and a declared box elsewhere seals nothing here.
TEST(FixtureBackground, ADeclaredBoxIsSealedThoughAFaceWasNeverSeen) {
  WorkcellConfig cfg = testbed_workcell();
  const GridGeometry g = cfg.grid();
  BitGrid occ(g), free(g), none(g), inside(g);
  testing::set_shell(occ, {30, 30, 2}, {38, 38, 10});
  testing::set_box(inside, {31, 31, 3}, {37, 37, 9});
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) occ.reset(38, 33 + i, 5 + j);
  free.fill_all();
  free.and_not(occ);
  free.and_not(inside);
  // The shell spans voxels 30..38 in x and y (-0.5 .. -0.05 m) and 2..10 in z (0.1 .. 0.55 m).
  for (bool declared : {false, true}) {
    cfg.fixtures.clear();
    if (declared) cfg.fixtures.push_back(box({0.45, 0.45, 0.45}, {-0.275, -0.275, 0.1}));
    else cfg.fixtures.push_back(box({0.3, 0.3, 0.3}, {1.0, 1.0, 0.0}));
    BackgroundLearner learner(cfg);
    for (int k = 0; k < 3; ++k) learner.add_frame(occ, free);
    const BackgroundModel m = learner.finish(none);
    EXPECT_EQ(m.background().count_and(inside), declared ? inside.count() : 0) << declared;
  }
}

TEST(FixtureMonitor, ReportsAFixtureWhoseInsideIsSeenFree) {
  WorkcellConfig cfg = testbed_workcell();
  cfg.fixtures = {box({0.4, 0.4, 0.4}, {-0.3, -0.3, 0.0}), box({0.4, 0.4, 0.4}, {0.5, 0.5, 0.0})};
  cfg.fixtures[1].id = "other";
  const FixtureMonitor monitor(cfg);
  BitGrid free(cfg.grid());
  std::vector<Fault> faults;
  monitor.check(free, faults);
  EXPECT_TRUE(faults.empty());
  // Free space in the outermost inside layer (surface noise) is not a fault ...
  free.set(30, 33, 3);
  free.set(34, 34, 7);
  monitor.check(free, faults);
  EXPECT_TRUE(faults.empty());
  // ... free space one voxel deep is.
  free.set(31, 33, 3);
  monitor.check(free, faults);
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_EQ(faults[0].kind, FaultKind::fixture_missing);
  EXPECT_EQ(faults[0].source, "box");
  EXPECT_NE(faults[0].reason.find("1 of the 216 voxels"), std::string::npos) << faults[0].reason;
}

}  // namespace
}  // namespace cellguard::background
