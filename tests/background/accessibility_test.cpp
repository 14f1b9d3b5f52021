#include "background/accessibility.hpp"

#include <gtest/gtest.h>

#include <random>

#include "background/internal/bit_rows.hpp"
#include "background/test_helpers.hpp"

namespace cellguard::background {
namespace {

using testing::random_grid;
using testing::set_box;
using testing::set_shell;

const std::vector<AccessFace> kAllFaces{AccessFace::x_min, AccessFace::x_max, AccessFace::y_min,
                                        AccessFace::y_max, AccessFace::z_max};

// Reference for one-word fills: walk bit by bit.
uint64_t fill_row_reference(uint64_t g, uint64_t p) {
  uint64_t out = g;
  for (int i = 0; i < 64; ++i) {
    if (!((g >> i) & 1)) continue;
    for (int j = i + 1; j < 64 && ((p >> j) & 1); ++j) out |= 1ull << j;
    for (int j = i - 1; j >= 0 && ((p >> j) & 1); --j) out |= 1ull << j;
  }
  return out;
}

TEST(RowFill, MatchesBitWalkOnRandomWords) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 20000; ++i) {
    uint64_t p = rng() | rng();  // dense passable: long runs
    if (i % 3 == 0) p &= rng();
    const uint64_t g = p & rng() & rng() & rng();
    uint64_t row[1] = {g};
    internal::fill_row(row, &p, 1);
    ASSERT_EQ(row[0], fill_row_reference(g, p)) << std::hex << "p=" << p << " g=" << g;
  }
}

TEST(RowFill, CrossesWordBoundaries) {
  uint64_t p[3] = {~0ull, ~0ull, 0x0full};
  uint64_t g[3] = {0, 0, 0x4ull};
  internal::fill_row(g, p, 3);
  EXPECT_EQ(g[0], ~0ull);
  EXPECT_EQ(g[1], ~0ull);
  EXPECT_EQ(g[2], 0x0full);
  uint64_t p2[2] = {~0ull ^ (1ull << 63), ~0ull};  // a wall at x = 63
  uint64_t g2[2] = {1, 0};
  internal::fill_row(g2, p2, 2);
  EXPECT_EQ(g2[0], ~0ull ^ (1ull << 63));
  EXPECT_EQ(g2[1], 0u);
}

// The word-parallel fill against the BFS twin on many random grids, sizes crossing
// word boundaries, densities around the percolation threshold (the hardest case:
// long winding paths), random access-face subsets.
TEST(AccessibleSpace, MatchesBfsReferenceOnRandomGrids) {
  std::mt19937_64 rng(2024);
  const int nxs[] = {1, 5, 63, 64, 65, 100, 130};
  int cases = 0;
  for (int iter = 0; iter < 400; ++iter) {
    const int nx = nxs[iter % 7];
    const int ny = 1 + int(rng() % 14), nz = 1 + int(rng() % 10);
    const GridGeometry g(Vec3d::Zero(), Vec3d(nx, ny, nz) * 0.1, 0.1);
    ASSERT_EQ(g.nx(), nx);
    const double density = 0.45 + 0.35 * double(rng() % 1000) / 1000.0;  // passable share
    const BitGrid passable = random_grid(g, density, rng);
    std::vector<AccessFace> faces;
    for (AccessFace f : kAllFaces)
      if (rng() % 2) faces.push_back(f);
    AccessBuffers buffers(g);
    BitGrid fast(g), ref;
    accessible_space(passable, faces, buffers, fast);
    accessible_space_reference(passable, faces, ref);
    ASSERT_EQ(fast, ref) << "case " << iter << " dims " << nx << "x" << ny << "x" << nz;
    ASSERT_TRUE(testing::padding_clean(fast));
    ++cases;
  }
  EXPECT_EQ(cases, 400);
}

// The 26-connected flood (the support filter's growth kernel, unbounded) against its BFS twin:
// random passable sets around the percolation threshold of 26-connectivity (low densities:
// diagonal-only joins matter), random seeds, some outside the passable set.
TEST(Connected26, MatchesBfsReferenceOnRandomGrids) {
  std::mt19937_64 rng(26);
  const int nxs[] = {1, 5, 63, 64, 65, 100, 130};
  for (int iter = 0; iter < 300; ++iter) {
    const int nx = nxs[iter % 7];
    const int ny = 1 + int(rng() % 14), nz = 1 + int(rng() % 10);
    const GridGeometry g(Vec3d::Zero(), Vec3d(nx, ny, nz) * 0.1, 0.1);
    const double density = 0.1 + 0.4 * double(rng() % 1000) / 1000.0;
    const BitGrid passable = random_grid(g, density, rng);
    const BitGrid seeds = random_grid(g, 0.002 + 0.02 * double(rng() % 100) / 100.0, rng);
    BitGrid fast(g), ref;
    connected_26(seeds, passable, fast);
    connected_26_reference(seeds, passable, ref);
    ASSERT_EQ(fast, ref) << "case " << iter << " dims " << nx << "x" << ny << "x" << nz;
    ASSERT_TRUE(testing::padding_clean(fast));
  }
  // A diagonal staircase is one 26-connected path but no 6-connected one.
  const GridGeometry g(Vec3d::Zero(), Vec3d(1.0, 1.0, 1.0), 0.1);
  BitGrid stairs(g), seed(g), out(g);
  for (int i = 0; i < 10; ++i) stairs.set(i, i, i);
  seed.set(0, 0, 0);
  connected_26(seed, stairs, out);
  EXPECT_EQ(out, stairs);
}

// in_face_layer is the per-voxel view of mark_face_layers.
TEST(FaceLayers, InFaceLayerIsWhatMarkFaceLayersSets) {
  const GridGeometry g(Vec3d::Zero(), Vec3d(0.7, 0.5, 0.4), 0.1);
  for (AccessFace f : kAllFaces) {
    BitGrid layers(g);
    mark_face_layers(std::vector<AccessFace>{f}, layers);
    for (int z = 0; z < g.nz(); ++z)
      for (int y = 0; y < g.ny(); ++y)
        for (int x = 0; x < g.nx(); ++x)
          ASSERT_EQ(in_face_layer(g, f, Vec3i(x, y, z)), layers.test(x, y, z)) << to_string(f) << " " << x << y << z;
  }
}

// A spiral corridor forces paths that turn back in every direction (many sweeps).
TEST(AccessibleSpace, MatchesReferenceOnMazes) {
  std::mt19937_64 rng(7);
  for (int iter = 0; iter < 60; ++iter) {
    const GridGeometry g(Vec3d::Zero(), Vec3d(70, 33, 9) * 0.1, 0.1);
    BitGrid blocked(g);
    for (int w = 0; w < 25; ++w) {  // random wall slabs with one random hole each
      const int axis = int(rng() % 3);
      Vec3i lo = Vec3i::Zero(), hi = g.dims() - Vec3i::Ones();
      const int at = int(rng() % unsigned(g.dims()[axis]));
      lo[axis] = hi[axis] = at;
      set_box(blocked, lo, hi);
      Vec3i hole(int(rng() % unsigned(g.nx())), int(rng() % unsigned(g.ny())), int(rng() % unsigned(g.nz())));
      hole[axis] = at;
      blocked.reset(hole.x(), hole.y(), hole.z());
    }
    BitGrid passable(blocked);
    passable.invert();
    const std::vector<AccessFace> faces{AccessFace::x_min};
    AccessBuffers buffers(g);
    BitGrid fast(g), ref;
    accessible_space(passable, faces, buffers, fast);
    accessible_space_reference(passable, faces, ref);
    ASSERT_EQ(fast, ref) << "maze " << iter;
  }
}

TEST(AccessibleSpace, ClosedBoxInsideIsInaccessibleAndScreenIsGoneAround) {
  const GridGeometry g(Vec3d::Zero(), Vec3d(4, 4, 2), 0.1);  // 40 x 40 x 20
  BitGrid blocked(g);
  set_box(blocked, {0, 0, 0}, {39, 39, 0});   // floor
  set_shell(blocked, {5, 5, 0}, {12, 12, 6});  // closed box on the floor
  set_box(blocked, {25, 30, 0}, {34, 30, 15}); // a screen, open at its ends
  BitGrid passable(blocked);
  passable.invert();
  const std::vector<AccessFace> faces{AccessFace::x_min, AccessFace::x_max, AccessFace::y_min};
  AccessBuffers buffers(g);
  BitGrid acc(g);
  accessible_space(passable, faces, buffers, acc);
  EXPECT_FALSE(acc.test(8, 8, 3));    // inside the box
  EXPECT_TRUE(acc.test(30, 35, 5));   // behind the screen (y_max side is not an access face)
  EXPECT_TRUE(acc.test(20, 20, 10));  // the open cell
  EXPECT_FALSE(acc.intersects(blocked));
  EXPECT_GT(buffers.sweeps, 0);
}

TEST(AccessibleSpace, NoFacesMeansNothingAccessible) {
  const GridGeometry g(Vec3d::Zero(), Vec3d(1, 1, 1), 0.1);
  BitGrid passable(g);
  passable.fill_all();
  AccessBuffers buffers(g);
  BitGrid acc(g);
  accessible_space(passable, {}, buffers, acc);
  EXPECT_FALSE(acc.any());
  const std::vector<AccessFace> top{AccessFace::z_max};
  accessible_space(passable, top, buffers, acc);
  EXPECT_EQ(acc.count(), g.voxel_count());
}

}  // namespace
}  // namespace cellguard::background

namespace cellguard::background {
namespace {

TEST(CloseOneVoxelGaps, MatchesTheReferenceOnRandomGrids) {
  std::mt19937_64 rng(5);
  for (const GridGeometry& g : {GridGeometry(Vec3d::Zero(), Vec3d(3.3, 0.5, 0.4), 0.05),   // 66 bits per row
                                GridGeometry(Vec3d::Zero(), Vec3d(0.64, 0.35, 0.3), 0.05)}) {  // 13 bits
    for (int trial = 0; trial < 20; ++trial) {
      const BitGrid walls = testing::random_grid(g, 0.2 + 0.03 * trial, rng);
      BitGrid fast(g), ref(g);
      close_one_voxel_gaps(walls, fast);
      close_one_voxel_gaps_reference(walls, ref);
      ASSERT_TRUE(fast == ref) << trial;
    }
  }
}

TEST(CloseOneVoxelGaps, SealsHolesOneVoxelWideAndLeavesWiderOnesOpen) {
  const GridGeometry g(Vec3d::Zero(), Vec3d(1.0, 1.0, 1.0), 0.1);
  BitGrid walls(g), out(g);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) walls.set(x, y, 5);  // a floor at z = 5 ...
  walls.reset(3, 3, 5);                               // ... with a one-voxel hole
  for (int y = 6; y < 8; ++y)                          // ... and a 2 x 2 hole
    for (int x = 6; x < 8; ++x) walls.reset(x, y, 5);
  walls.reset(0, 8, 5);                                // ... and a hole on the grid's edge
  close_one_voxel_gaps(walls, out);
  EXPECT_TRUE(out.test(3, 3, 5));
  for (int y = 6; y < 8; ++y)
    for (int x = 6; x < 8; ++x) EXPECT_FALSE(out.test(x, y, 5));
  EXPECT_TRUE(out.test(0, 8, 5));  // its y neighbours are walls: a one-voxel gap along y
  walls.reset(0, 7, 5);
  close_one_voxel_gaps(walls, out);
  EXPECT_FALSE(out.test(0, 8, 5));  // two wide along y, and x - 1 is outside: open
  EXPECT_EQ(out.count(), walls.count() + 1);
}

}  // namespace
}  // namespace cellguard::background
