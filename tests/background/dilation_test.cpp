#include "background/dilation.hpp"

#include <gtest/gtest.h>

#include <random>

#include "background/test_helpers.hpp"

namespace cellguard::background {
namespace {

TEST(BallDilator, MatchesReferenceOnRandomSparseGrids) {
  std::mt19937_64 rng(5);
  const int nxs[] = {3, 64, 65, 129};
  const double radii_vox[] = {0.0, 0.5, 1.0, 1.2, 1.5, 2.0, 2.9, 3.0, 4.4};
  for (int iter = 0; iter < 120; ++iter) {
    const int nx = nxs[iter % 4];
    const GridGeometry g(Vec3d::Zero(), Vec3d(nx, 9 + iter % 5, 7 + iter % 3) * 0.05, 0.05);
    const BitGrid src = testing::random_grid(g, 0.002 + 0.02 * double(iter % 5), rng);
    const double radius_m = radii_vox[iter % 9] * 0.05;
    BallDilator ball(g, radius_m);
    BitGrid fast(g), ref;
    ball.apply(src, fast);
    dilate_ball_reference(src, radius_m, ref);
    ASSERT_EQ(fast, ref) << "case " << iter << " radius " << radius_m;
    ASSERT_TRUE(testing::padding_clean(fast));
  }
}

TEST(BallDilator, RadiusSemantics) {
  const GridGeometry g(Vec3d::Zero(), Vec3d(2, 2, 2), 0.1);
  BitGrid src(g), out(g);
  src.set(10, 10, 10);
  BallDilator(g, 0.06).apply(src, out);  // less than one voxel: the voxel itself
  EXPECT_EQ(out.count(), 1);
  BallDilator(g, 0.1).apply(src, out);   // exactly one voxel: 6-neighbourhood
  EXPECT_EQ(out.count(), 7);
  BallDilator(g, 0.2).apply(src, out);   // radius 2: 33 voxels (|d|^2 <= 4)
  EXPECT_EQ(out.count(), 33);
  EXPECT_TRUE(out.test(12, 10, 10));
  EXPECT_FALSE(out.test(12, 11, 10));
}

TEST(DilateCube, MatchesReferenceOnRandomGrids) {
  std::mt19937_64 rng(9);
  const int nxs[] = {2, 63, 64, 66, 140};
  for (int iter = 0; iter < 100; ++iter) {
    const int nx = nxs[iter % 5];
    const GridGeometry g(Vec3d::Zero(), Vec3d(nx, 10 + iter % 4, 6 + iter % 5) * 0.05, 0.05);
    const BitGrid src = testing::random_grid(g, 0.001 + 0.01 * double(iter % 4), rng);
    // 0..5, and the large dilations the shadow tracker's seed gate uses (9 + 2 at 5 cm,
    // 19 + 4 at 2 cm), which run as a few doubling steps per axis.
    const int k = iter < 60 ? iter % 6 : 6 + (iter * 7) % 20;
    BitGrid fast(g), tmp(g), ref;
    dilate_cube(src, k, tmp, fast);
    dilate_cube_reference(src, k, ref);
    ASSERT_EQ(fast, ref) << "case " << iter << " k " << k;
    ASSERT_TRUE(testing::padding_clean(fast));
  }
}

}  // namespace
}  // namespace cellguard::background
