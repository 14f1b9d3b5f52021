// Property tests of the grid index math and the bit grid's word operations.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "core/bit_grid.hpp"
#include "core/grid.hpp"
#include "core/grid_geometry.hpp"

using namespace cellguard;

namespace {

GridGeometry random_geometry(std::mt19937& rng) {
  std::uniform_real_distribution<double> origin(-3.0, 3.0), extent(0.1, 2.5), voxel(0.01, 0.3);
  const Vec3d lo(origin(rng), origin(rng), origin(rng));
  const Vec3d hi = lo + Vec3d(extent(rng), extent(rng), extent(rng));
  return GridGeometry(lo, hi, voxel(rng));
}

}  // namespace

TEST(GridGeometry, DefaultWorkcellDimensionsAreExact) {
  const GridGeometry g5(Vec3d(-2, -2, 0), Vec3d(2, 2, 2), 0.05);
  EXPECT_EQ(g5.dims(), Vec3i(80, 80, 40));
  const GridGeometry g2(Vec3d(-2, -2, 0), Vec3d(2, 2, 2), 0.02);
  EXPECT_EQ(g2.dims(), Vec3i(200, 200, 100));
  EXPECT_EQ(g2.voxel_count(), 4000000);
}

TEST(GridGeometry, BoundsCoverRequestedBox) {
  std::mt19937 rng(7);
  for (int i = 0; i < 500; ++i) {
    const GridGeometry g = random_geometry(rng);
    const Aabb b = g.bounds();
    // covers the requested box and exceeds it by less than one voxel per axis
    for (int a = 0; a < 3; ++a) EXPECT_LT(b.max_m[a] - b.min_m[a] - g.dims()[a] * g.voxel_size_m(), 1e-9);
  }
}

TEST(GridGeometry, WorldIndexWorldRoundTrip) {
  std::mt19937 rng(11);
  for (int i = 0; i < 200; ++i) {
    const GridGeometry g = random_geometry(rng);
    std::uniform_int_distribution<int> ux(0, g.nx() - 1), uy(0, g.ny() - 1), uz(0, g.nz() - 1);
    for (int k = 0; k < 100; ++k) {
      const Vec3i v(ux(rng), uy(rng), uz(rng));
      const Vec3d c = g.center_of(v);
      EXPECT_EQ(g.voxel_of(c), v);
      EXPECT_EQ(g.coords(g.index(v)), v);
      // any point inside the voxel maps back to it
      std::uniform_real_distribution<double> off(-0.499, 0.499);
      const Vec3d p = c + Vec3d(off(rng), off(rng), off(rng)) * g.voxel_size_m();
      EXPECT_EQ(g.voxel_of(p), v);
      EXPECT_LE((g.center_of(g.voxel_of(p)) - p).cwiseAbs().maxCoeff(), 0.5 * g.voxel_size_m() + 1e-12);
    }
  }
}

TEST(GridGeometry, PointsOutsideAreNotContained) {
  const GridGeometry g(Vec3d(-2, -2, 0), Vec3d(2, 2, 2), 0.05);
  EXPECT_FALSE(g.contains(g.voxel_of(Vec3d(-2.001, 0, 1))));
  EXPECT_FALSE(g.contains(g.voxel_of(Vec3d(0, 0, 2.0001))));
  EXPECT_FALSE(g.contains(g.voxel_of(Vec3d(0, 0, -1e-9))));
  EXPECT_TRUE(g.contains(g.voxel_of(Vec3d(-2.0, -2.0, 0.0))));
  EXPECT_TRUE(g.contains(g.voxel_of(Vec3d(1.9999, 1.9999, 1.9999))));
}

TEST(GridGeometry, EveryVoxelReachableExactlyOnce) {
  std::mt19937 rng(3);
  for (int i = 0; i < 20; ++i) {
    GridGeometry g = random_geometry(rng);
    if (g.voxel_count() > 200000) g = GridGeometry(g.origin_m(), g.origin_m() + Vec3d(1, 0.7, 0.5), 0.05);
    std::vector<int> hits(size_t(g.voxel_count()), 0);
    for (int z = 0; z < g.nz(); ++z)
      for (int y = 0; y < g.ny(); ++y)
        for (int x = 0; x < g.nx(); ++x) {
          const int64_t idx = g.index(x, y, z);
          ASSERT_GE(idx, 0);
          ASSERT_LT(idx, g.voxel_count());
          ++hits[size_t(idx)];
        }
    for (int h : hits) ASSERT_EQ(h, 1);
  }
}

TEST(GridGeometry, RejectsBadParameters) {
  EXPECT_THROW(GridGeometry(Vec3d::Zero(), Vec3d::Ones(), 0.0), std::invalid_argument);
  EXPECT_THROW(GridGeometry(Vec3d::Zero(), Vec3d::Ones(), -0.1), std::invalid_argument);
  EXPECT_THROW(GridGeometry(Vec3d::Ones(), Vec3d::Ones(), 0.1), std::invalid_argument);
}

TEST(BitGrid, ClearLayersClearsExactlyThoseLayers) {
  const GridGeometry g(Vec3d(0, 0, 0), Vec3d(3.5, 0.5, 0.5), 0.05);  // 70 x 10 x 10: two words per row
  BitGrid b(g);
  b.fill_all();
  b.clear_layers(2, 5);
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x) ASSERT_EQ(b.test(x, y, z), z < 2 || z >= 5) << x << " " << y << " " << z;
  b.clear_layers(-3, 100);  // clamped to the grid
  EXPECT_FALSE(b.any());
}

TEST(BitGrid, WordOperationsMatchPerVoxelReference) {
  std::mt19937 rng(5);
  for (int i = 0; i < 30; ++i) {
    std::uniform_int_distribution<int> dim(1, 150);
    const GridGeometry g(Vec3d::Zero(), Vec3d(dim(rng), dim(rng) % 12 + 1, dim(rng) % 7 + 1) * 0.1, 0.1);
    BitGrid a(g), b(g);
    std::vector<char> ra(size_t(g.voxel_count())), rb(ra.size());
    std::bernoulli_distribution coin(0.3);
    for (int z = 0; z < g.nz(); ++z)
      for (int y = 0; y < g.ny(); ++y)
        for (int x = 0; x < g.nx(); ++x) {
          const size_t k = size_t(g.index(x, y, z));
          if ((ra[k] = coin(rng))) a.set(x, y, z);
          if ((rb[k] = coin(rng))) b.set(x, y, z);
        }
    auto expect = [&](const BitGrid& got, auto op) {
      int64_t n = 0;
      for (int z = 0; z < g.nz(); ++z)
        for (int y = 0; y < g.ny(); ++y)
          for (int x = 0; x < g.nx(); ++x) {
            const size_t k = size_t(g.index(x, y, z));
            const bool want = op(ra[k] != 0, rb[k] != 0);
            ASSERT_EQ(got.test(x, y, z), want);
            n += want;
          }
      EXPECT_EQ(got.count(), n);
    };
    BitGrid o = a;
    o |= b;
    expect(o, [](bool p, bool q) { return p || q; });
    BitGrid n = a;
    n &= b;
    expect(n, [](bool p, bool q) { return p && q; });
    EXPECT_EQ(a.count_and(b), n.count());
    EXPECT_EQ(a.intersects(b), n.count() > 0);
    BitGrid d = a;
    d.and_not(b);
    expect(d, [](bool p, bool q) { return p && !q; });
    BitGrid inv = a;
    inv.invert();
    expect(inv, [](bool p, bool) { return !p; });
    BitGrid full(g);
    full.fill_all();
    EXPECT_EQ(full.count(), g.voxel_count());
    int64_t seen = 0;
    a.for_each_set([&](int x, int y, int z) {
      ASSERT_TRUE(ra[size_t(g.index(x, y, z))]);
      ++seen;
    });
    EXPECT_EQ(seen, a.count());
  }
}

TEST(Grid, DenseStorageInMemoryOrder) {
  const GridGeometry g(Vec3d::Zero(), Vec3d(0.3, 0.2, 0.1), 0.1);
  Grid<float> grid(g, 0.0f);
  grid.at(2, 1, 0) = 5.0f;
  EXPECT_EQ(grid[g.index(2, 1, 0)], 5.0f);
  EXPECT_EQ(&grid.at(1, 0, 0) - &grid.at(0, 0, 0), 1);
  EXPECT_EQ(&grid.at(0, 1, 0) - &grid.at(0, 0, 0), g.nx());
}

TEST(RefineOr, EveryFineVoxelInsideASetCoarseVoxelIsSet) {
  const GridGeometry fine_g(Vec3d(-1.0, -0.5, 0.0), Vec3d(1.05, 0.5, 0.95), 0.05);  // 41 x 20 x 19
  const GridGeometry coarse_g(fine_g.origin_m(), fine_g.bounds().max_m, 0.10);
  std::mt19937 rng(3);
  BitGrid coarse(coarse_g), fine(fine_g);
  std::bernoulli_distribution on(0.2);
  for (int z = 0; z < coarse_g.nz(); ++z)
    for (int y = 0; y < coarse_g.ny(); ++y)
      for (int x = 0; x < coarse_g.nx(); ++x)
        if (on(rng)) coarse.set(x, y, z);
  fine.set(0, 0, 0);  // OR: what was set stays set
  refine_or(coarse, 2, fine);
  for (int z = 0; z < fine_g.nz(); ++z)
    for (int y = 0; y < fine_g.ny(); ++y)
      for (int x = 0; x < fine_g.nx(); ++x) {
        const Vec3i c = coarse_g.voxel_of(fine_g.center_of(Vec3i(x, y, z)));
        const bool expect = coarse.test(c) || (x == 0 && y == 0 && z == 0);
        ASSERT_EQ(fine.test(x, y, z), expect) << x << " " << y << " " << z;
      }
  EXPECT_THROW(refine_or(coarse, 3, fine), std::invalid_argument);
}
