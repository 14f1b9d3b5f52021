#include <gtest/gtest.h>

#include <random>

#include "robot/internal/bit_ops.hpp"

namespace cellguard::robot_internal {
namespace {

BitGrid random_blobs(const GridGeometry& g, std::mt19937& rng, int blobs, double radius) {
  BitGrid b(g);
  std::uniform_int_distribution<int> ux(0, g.nx() - 1), uy(0, g.ny() - 1), uz(0, g.nz() - 1);
  for (int i = 0; i < blobs; ++i) {
    const Vec3i c(ux(rng), uy(rng), uz(rng));
    const int r = int(std::ceil(radius));
    for (int z = -r; z <= r; ++z)
      for (int y = -r; y <= r; ++y)
        for (int x = -r; x <= r; ++x)
          if (x * x + y * y + z * z <= radius * radius && g.contains(c + Vec3i(x, y, z))) b.set(c + Vec3i(x, y, z));
  }
  return b;
}

Box box_of(const BitGrid& b) {
  Box box = empty_box();
  b.for_each_set([&](int x, int y, int z) { grow(box, x, y, z); });
  return box;
}

TEST(BitOps, Dilate26MatchesReference) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const GridGeometry g(Vec3d::Zero(), Vec3d(70 + trial * 7, 20 + trial, 15) * 0.1, 0.1);
    const BitGrid src = random_blobs(g, rng, 6, 1.5 + trial % 3);
    BitGrid tmp(g), fast(g), ref(g);
    if (trial % 2) {  // dst already holds other cells (the sweep ORs into an accumulator)
      fast = random_blobs(g, rng, 3, 2.0);
      ref = fast;
    }
    dilate26_or(src, box_of(src), tmp, fast);
    reference_dilate26_or(src, ref);
    EXPECT_TRUE(fast == ref) << trial;
    EXPECT_EQ(tmp.count(), 0);
  }
}

// The zone's copy into the workcell grid: word-parallel shifted ORs set exactly the bits
// of the per-bit copy, for offsets of every sign and word phase (bits leaving the
// destination on any side are dropped, the destination's padding stays zero).
TEST(BitOps, OrShiftedMatchesPerBit) {
  std::mt19937 rng(9);
  int64_t set = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const GridGeometry sg(Vec3d::Zero(), Vec3d(70 + trial * 3, 25, 18) * 0.1, 0.1);
    const GridGeometry dg(Vec3d::Zero(), Vec3d(90 + trial % 7 * 11, 30, 20) * 0.1, 0.1);
    const BitGrid src = random_blobs(sg, rng, 8, 1.5 + trial % 3);
    BitGrid fast(dg), ref(dg);
    if (trial % 2) {  // the destination holds other cells already
      fast = random_blobs(dg, rng, 3, 2.0);
      ref = fast;
    }
    const Vec3i off(int(rng() % 200) - 100, int(rng() % 20) - 10, int(rng() % 14) - 7);
    const Box b = trial % 3 ? box_of(src) : Box{0, 0, 0, sg.nx() - 1, sg.ny() - 1, sg.nz() - 1};
    or_shifted(src, b, off, fast);
    reference_or_shifted(src, b, off, ref);
    EXPECT_TRUE(fast == ref) << trial << " off " << off.transpose();
    set += ref.count();
  }
  EXPECT_GT(set, 1000);
}

TEST(BitOps, CoarsenMatchesReference) {
  std::mt19937 rng(8);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec3d size = Vec3d(64 + 10 * trial, 30, 20) * 0.1;
    const GridGeometry fine_g(Vec3d::Zero(), size, 0.05), coarse_g(Vec3d::Zero(), size, 0.1);
    ASSERT_EQ(fine_g.nx(), 2 * coarse_g.nx());
    const BitGrid fine = random_blobs(fine_g, rng, 8, 1.0 + trial % 4);
    BitGrid fast(coarse_g), ref(coarse_g);
    coarsen_or(fine, box_of(fine), fast);
    reference_coarsen_or(fine, ref);
    EXPECT_TRUE(fast == ref) << trial;
  }
}

TEST(BitOps, FillCavitiesMatchesReference) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 30; ++trial) {
    const GridGeometry g(Vec3d::Zero(), Vec3d(40 + trial * 9, 30, 25) * 0.1, 0.1);
    // Hollow spheres (closed shells) and random noise.
    BitGrid b(g);
    std::uniform_int_distribution<int> ux(8, g.nx() - 9), uy(8, g.ny() - 9), uz(8, g.nz() - 9);
    for (int s = 0; s < 3; ++s) {
      const Vec3i c(ux(rng), uy(rng), uz(rng));
      const double r = 3 + s;
      for (int z = -8; z <= 8; ++z)
        for (int y = -8; y <= 8; ++y)
          for (int x = -8; x <= 8; ++x) {
            const double d = std::sqrt(double(x * x + y * y + z * z));
            if (std::abs(d - r) < 0.9 && g.contains(c + Vec3i(x, y, z))) b.set(c + Vec3i(x, y, z));
          }
    }
    BitGrid noise = random_blobs(g, rng, 40, 0.8);
    b |= noise;
    const Box box = expand(box_of(b), 1, g);
    BitGrid fast = b, ref = b, outside(g);
    fill_cavities(fast, box, outside);
    reference_fill_cavities(ref, box);
    EXPECT_TRUE(fast == ref) << trial << ": " << fast.count() << " vs " << ref.count();
    EXPECT_GT(ref.count(), b.count());
  }
}

TEST(BitOps, BoundaryCellsHaveAnUnsetFaceNeighbour) {
  std::mt19937 rng(10);
  const GridGeometry g(Vec3d::Zero(), Vec3d(13, 9, 8), 0.1);
  const BitGrid b = random_blobs(g, rng, 10, 3.0);
  BitGrid fast(g), ref(g);
  for_each_boundary(b, box_of(b), [&](int x, int y, int z) { fast.set(x, y, z); });
  b.for_each_set([&](int x, int y, int z) {
    const int d[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const auto& v : d)
      if (!g.contains(x + v[0], y + v[1], z + v[2]) || !b.test(x + v[0], y + v[1], z + v[2])) {
        ref.set(x, y, z);
        break;
      }
  });
  EXPECT_TRUE(fast == ref);
  EXPECT_LT(fast.count(), b.count());
}

TEST(BitOps, ReverseBits) {
  EXPECT_EQ(reverse_bits(1), 1ull << 63);
  EXPECT_EQ(reverse_bits(0xF0ull), 0x0F00000000000000ull);
}

}  // namespace
}  // namespace cellguard::robot_internal
