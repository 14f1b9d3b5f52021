// dilate_cube on grids large enough for its layers to be split over TBB tasks, against its
// reference twin (dilation_test.cpp covers the small grids that run on one thread).
#include <gtest/gtest.h>

#include <random>

#include "background/dilation.hpp"

using namespace cellguard;
using namespace cellguard::background;

TEST(DilateCube, MatchesReferenceOnGridsSplitOverThreads) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 4; ++trial) {
    const GridGeometry g(Vec3d::Zero(), Vec3d(150 + 20 * trial, 120, 60 + trial) * 0.05, 0.05);
    BitGrid src(g), tmp(g), fast(g), ref(g);
    std::bernoulli_distribution on(0.0005 * (trial + 1));
    for (int z = 0; z < g.nz(); ++z)
      for (int y = 0; y < g.ny(); ++y)
        for (int x = 0; x < g.nx(); ++x)
          if (on(rng)) src.set(x, y, z);
    const int k = 1 + trial;
    fast.fill_all();  // stale content must be overwritten
    dilate_cube(src, k, tmp, fast);
    dilate_cube_reference(src, k, ref);
    EXPECT_EQ(fast, ref) << "trial " << trial << " k " << k;
    EXPECT_LT(ref.count(), g.voxel_count());
    EXPECT_GT(ref.count(), src.count());
  }
}
