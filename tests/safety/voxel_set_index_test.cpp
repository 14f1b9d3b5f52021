#include "safety/voxel_set_index.hpp"

#include <gtest/gtest.h>

#include <random>

#include "safety/safety_zone.hpp"

namespace cellguard::safety {
namespace {

GridGeometry grid(int nx, int ny, int nz) { return GridGeometry(Vec3d::Zero(), Vec3d(nx, ny, nz) * 0.05, 0.05); }

void random_blobs(std::mt19937& rng, BitGrid& out, int blobs, int max_half) {
  const GridGeometry& g = out.geometry();
  out.clear();
  for (int b = 0; b < blobs; ++b) {
    Vec3i c, h;
    for (int k = 0; k < 3; ++k) {
      c[k] = std::uniform_int_distribution<int>(0, g.dims()[k] - 1)(rng);
      h[k] = std::uniform_int_distribution<int>(0, max_half)(rng);
    }
    for (int z = c.z() - h.z(); z <= c.z() + h.z(); ++z)
      for (int y = c.y() - h.y(); y <= c.y() + h.y(); ++y)
        for (int x = c.x() - h.x(); x <= c.x() + h.x(); ++x) out.set_if_inside({x, y, z});
  }
}

std::vector<Vec3i> voxels_of(const BitGrid& g) {
  std::vector<Vec3i> v;
  g.for_each_set([&](int x, int y, int z) { v.emplace_back(x, y, z); });
  return v;
}

TEST(BoundaryOf, MatchesSixNeighbourDefinition) {
  std::mt19937 rng(7);
  for (const GridGeometry& g : {grid(70, 12, 9), grid(64, 5, 5), grid(129, 4, 3)}) {
    BitGrid in(g), out(g);
    for (int rep = 0; rep < 30; ++rep) {
      random_blobs(rng, in, 5, 6);
      boundary_of(in, out);
      for (int64_t i = 0; i < g.voxel_count(); ++i) {
        const Vec3i v = g.coords(i);
        bool boundary = false;
        if (in.test(v))
          for (int k = 0; k < 3; ++k)
            for (int s : {-1, 1}) {
              Vec3i n = v;
              n[k] += s;
              if (!g.contains(n) || !in.test(n)) boundary = true;
            }
        ASSERT_EQ(out.test(v), boundary) << v.transpose();
      }
    }
  }
}

TEST(MinCubeGap, MatchesAllPairsReference) {
  std::mt19937 rng(99);
  const GridGeometry g = grid(90, 40, 30);
  BitGrid a(g), b(g), boundary(g);
  VoxelSetIndex ia, ib;
  GapQueryScratch scratch;
  int nontrivial = 0;
  for (int rep = 0; rep < 120; ++rep) {
    random_blobs(rng, a, 1 + rep % 3, 3);
    random_blobs(rng, b, 1 + rep % 4, 4);
    b.and_not(a);  // disjoint sets: the overlap case is the caller's
    if (!b.any() || !a.any()) continue;
    boundary_of(a, boundary);
    ia.build_from_grid(boundary);
    boundary_of(b, boundary);
    ib.build_from_grid(boundary);
    const GapQueryResult ref = min_cube_gap_reference(voxels_of(a), voxels_of(b));
    const GapQueryResult fast = min_cube_gap(ia, ib, scratch);
    ASSERT_EQ(fast.gap2, ref.gap2) << "rep " << rep;
    ASSERT_TRUE(a.test(fast.a) && b.test(fast.b));
    const Vec3i d = fast.a - fast.b;
    ASSERT_EQ(cube_gap2(d.x(), d.y(), d.z()), fast.gap2);
    // Early stop: finds a witness within the threshold exactly when one exists.
    const int64_t stop = std::uniform_int_distribution<int64_t>(0, 400)(rng);
    const GapQueryResult early = min_cube_gap(ia, ib, scratch, stop);
    ASSERT_EQ(early.gap2 <= stop, ref.gap2 <= stop);
    ASSERT_GE(early.gap2, ref.gap2);
    if (ref.gap2 > 9) ++nontrivial;
  }
  EXPECT_GT(nontrivial, 40);
}

TEST(MinCubeGap, EmptySetsGiveNoResult) {
  VoxelSetIndex empty, one;
  const GridGeometry g = grid(8, 8, 8);
  BitGrid b(g);
  b.set(1, 1, 1);
  one.build_from_grid(b);
  GapQueryScratch s;
  EXPECT_FALSE(min_cube_gap(empty, one, s).found());
  EXPECT_FALSE(min_cube_gap(one, empty, s).found());
  EXPECT_EQ(min_cube_gap(one, one, s).gap2, 0);
}

}  // namespace
}  // namespace cellguard::safety
