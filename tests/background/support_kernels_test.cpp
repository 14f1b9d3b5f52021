// The grounded-person filter's fast kernels (background/internal/support_kernels.hpp and
// select_feet) against their reference twins, on random grids.
#include <gtest/gtest.h>

#include <random>

#include "background/internal/support_kernels.hpp"
#include "background/support.hpp"
#include "background/test_helpers.hpp"

using namespace cellguard;
using namespace cellguard::background;

namespace {

using cellguard::background::testing::random_grid;

// Random passable space and seeds; one GeodesicGrowth per geometry is reused across trials,
// as SupportFilter reuses its own every cycle. Returns the voxels grown over all trials.
// allow_avx2: false checks the scalar kernel (the AVX2 one takes rows up to 4 words).
int64_t compare_growth(uint32_t seed, int trials, int max_dim, int max_nz, bool allow_avx2 = true) {
  std::mt19937_64 rng(seed);
  int64_t grown = 0;
  for (int trial = 0; trial < trials; ++trial) {
    std::uniform_int_distribution<int> dim(1, max_dim), dim_z(1, max_nz);
    const GridGeometry g(Vec3d::Zero(), Vec3d(dim(rng), dim(rng), dim_z(rng)) * 0.05, 0.05);
    internal::GeodesicGrowth growth(g, allow_avx2);
    // The kernel the test means to check is the one that runs.
    const bool avx2_expected = allow_avx2 && g.nx() <= 256 && __builtin_cpu_supports("avx2");
    EXPECT_EQ(growth.uses_avx2(), avx2_expected);
    for (int repeat = 0; repeat < 3; ++repeat) {
      const double share = std::uniform_real_distribution<double>(0.2, 0.95)(rng);
      const double seed_share = std::uniform_real_distribution<double>(0.0005, 0.02)(rng);
      BitGrid passable = random_grid(g, share, rng);
      BitGrid seeds = random_grid(g, seed_share, rng);
      seeds &= passable;
      BitGrid remaining = passable;
      remaining.and_not(seeds);
      const int max_rounds = std::uniform_int_distribution<int>(0, 3 * max_dim)(rng);
      BitGrid fast = remaining, ref = remaining;
      const int fast_rounds = growth.grow(seeds, fast, max_rounds);
      const int ref_rounds = internal::grow_geodesic_reference(seeds, ref, max_rounds);
      EXPECT_EQ(fast, ref) << "seed " << seed << " trial " << trial << " repeat " << repeat << " grid " << g.nx()
                           << " x " << g.ny() << " x " << g.nz() << " rounds " << max_rounds;
      EXPECT_EQ(fast_rounds, ref_rounds) << "seed " << seed << " trial " << trial;
      grown += remaining.count() - fast.count();
    }
  }
  return grown;
}

}  // namespace

TEST(SupportKernels, GeodesicGrowthMatchesReferenceOnSmallRandomGrids) {
  EXPECT_GT(compare_growth(5, 60, 24, 12), 0);
}

TEST(SupportKernels, GeodesicGrowthMatchesReferenceAcrossWords) {
  // Rows of up to 200 voxels (4 words): carries across word boundaries.
  EXPECT_GT(compare_growth(6, 8, 200, 8), 0);
}

TEST(SupportKernels, GeodesicGrowthScalarKernelMatchesReference) {
  EXPECT_GT(compare_growth(15, 60, 24, 12, false), 0);
  EXPECT_GT(compare_growth(16, 8, 200, 8, false), 0);
}

TEST(SupportKernels, GeodesicGrowthMatchesReferenceOnLongRows) {
  // Rows of up to 400 voxels (7 words): past the AVX2 kernel's 4 words, and the scalar
  // kernel's run-time row length.
  EXPECT_GT(compare_growth(17, 6, 400, 6), 0);
}

TEST(SupportKernels, GeodesicGrowthMatchesReferenceOnGridsSplitOverThreads) {
  // Large enough for the rounds to be split into layer chunks run with TBB; both kernels.
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 6; ++trial) {
    const GridGeometry g(Vec3d::Zero(), Vec3d(130 + (trial / 2) * 30, 128, 64 + trial) * 0.05, 0.05);
    internal::GeodesicGrowth growth(g, trial % 2 == 0);
    BitGrid passable = random_grid(g, 0.6 + 0.1 * trial, rng);
    BitGrid seeds(g);
    // Seeds as SupportFilter's: a floor band and one side face.
    for (int z = 2; z < 5; ++z)
      for (int y = 0; y < g.ny(); ++y)
        for (int x = 0; x < g.nx(); ++x)
          if (std::bernoulli_distribution(0.05)(rng)) seeds.set(x, y, z);
    for (int z = 0; z < g.nz(); ++z)
      for (int y = 0; y < g.ny(); ++y) seeds.set(0, y, z);
    seeds &= passable;
    BitGrid fast = passable, ref = passable;
    fast.and_not(seeds);
    ref.and_not(seeds);
    const int rounds = 40 + 40 * (trial / 2);
    EXPECT_EQ(growth.grow(seeds, fast, rounds), internal::grow_geodesic_reference(seeds, ref, rounds));
    EXPECT_EQ(fast, ref) << "trial " << trial;
    EXPECT_LT(fast.count(), passable.count() - seeds.count());
  }
}

TEST(SupportKernels, GeodesicGrowthStopsWhenTheFrontierIsEmpty) {
  const GridGeometry g(Vec3d::Zero(), Vec3d(10, 10, 10) * 0.05, 0.05);
  internal::GeodesicGrowth growth(g);
  BitGrid seeds(g), remaining(g);
  seeds.set(5, 5, 5);
  remaining.set(6, 6, 6);
  remaining.set(7, 7, 7);
  remaining.set(9, 9, 9);  // not connected
  EXPECT_EQ(growth.grow(seeds, remaining, 100), 3);  // the third round finds nothing
  BitGrid left(g);
  left.set(9, 9, 9);
  EXPECT_EQ(remaining, left);
  BitGrid none(g);
  EXPECT_EQ(growth.grow(none, remaining, 100), 0);
}

TEST(SupportKernels, ReachDiscMatchesReference) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 60; ++trial) {
    const int nx = std::uniform_int_distribution<int>(1, 200)(rng), ny = std::uniform_int_distribution<int>(1, 90)(rng);
    const int r = std::uniform_int_distribution<int>(0, 30)(rng);
    std::vector<std::pair<int, int>> disc;
    for (int dy = -r; dy <= r; ++dy) {
      const int half = std::uniform_int_distribution<int>(-1, r + 5)(rng);
      if (half >= 0) disc.push_back({dy, half});
    }
    std::vector<uint8_t> foot(size_t(nx) * ny, 0);
    std::bernoulli_distribution on(trial % 3 == 0 ? 0.3 : 0.005);
    for (auto& f : foot) f = on(rng);
    internal::ReachDisc fast(nx, ny, disc);
    const int W = fast.words_per_row();
    std::vector<uint64_t> rows(size_t(ny) * W, 0), out(rows.size(), 0);
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x)
        if (foot[size_t(y) * nx + x]) rows[size_t(y) * W + x / 64] |= 1ull << (x % 64);
    fast.apply(rows.data(), out.data());
    std::vector<uint8_t> ref;
    internal::reach_disc_reference(foot, nx, ny, disc, ref);
    int mismatches = 0;
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x)
        mismatches += int((out[size_t(y) * W + x / 64] >> (x % 64)) & 1u) != int(ref[size_t(y) * nx + x]);
    if (nx % 64) {
      for (int y = 0; y < ny; ++y) mismatches += (out[size_t(y) * W + W - 1] >> (nx % 64)) != 0;  // padding stays zero
    }
    EXPECT_EQ(mismatches, 0) << "trial " << trial << " nx " << nx << " ny " << ny << " r " << r;
  }
}

TEST(SupportKernels, SelectFeetMatchesReference) {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 60; ++trial) {
    std::uniform_int_distribution<int> dim(1, 150);
    const GridGeometry g(Vec3d::Zero(), Vec3d(dim(rng), dim(rng) % 40 + 1, 8) * 0.05, 0.05);
    const BitGrid possible = random_grid(g, std::uniform_real_distribution<double>(0.3, 0.95)(rng), rng);
    const int first = std::uniform_int_distribution<int>(0, 4)(rng);
    const int end = std::uniform_int_distribution<int>(first + 1, 8)(rng);
    for (bool legs : {true, false}) {
      BitGrid fast = random_grid(g, 0.5, rng), ref(g);  // stale content must be overwritten
      select_feet(possible, first, end, legs, fast);
      select_feet_reference(possible, first, end, legs, ref);
      EXPECT_EQ(fast, ref) << "trial " << trial << " legs " << legs;
      if (trial == 0 && legs) {
        EXPECT_GT(ref.count(), 0);
      }
    }
  }
}
