#pragma once
// Word-parallel bit-grid kernels of the sweep (robot-internal), each with a simple
// reference twin that the tests compare against.
#include <array>

#include "core/bit_grid.hpp"

namespace cellguard::robot_internal {

// Inclusive voxel box x0 y0 z0 x1 y1 z1; empty when x1 < x0.
using Box = std::array<int, 6>;
inline Box empty_box() { return {0, 0, 0, -1, -1, -1}; }
inline bool is_empty(const Box& b) { return b[3] < b[0]; }
inline void grow(Box& b, int x, int y, int z) {
  if (is_empty(b)) {
    b = {x, y, z, x, y, z};
    return;
  }
  b[0] = std::min(b[0], x), b[1] = std::min(b[1], y), b[2] = std::min(b[2], z);
  b[3] = std::max(b[3], x), b[4] = std::max(b[4], y), b[5] = std::max(b[5], z);
}
void unite(Box& b, const Box& o);
// b expanded by n voxels, clipped to the grid.
Box expand(const Box& b, int n, const GridGeometry& g);

// Zeroes every word of the rows in b that overlaps b's x range.
void clear_box(BitGrid& grid, const Box& b);

// dst |= the 26-neighbourhood dilation of src (whose set bits all lie in src_box).
// Uses tmp (same geometry, all zero) as scratch and leaves it zero. Returns the box of
// what was written.
Box dilate26_or(const BitGrid& src, const Box& src_box, BitGrid& tmp, BitGrid& dst);
void reference_dilate26_or(const BitGrid& src, BitGrid& dst);

// coarse |= fine coarsened 2x2x2 (coarse voxel = OR of its 8 cells); the fine grid's
// dims are twice the coarse grid's. Returns the coarse box written.
Box coarsen_or(const BitGrid& fine, const Box& fine_box, BitGrid& coarse);
void reference_coarsen_or(const BitGrid& fine, BitGrid& coarse);

// dst |= the bits of src's rows in b (every bit of the words that b's x range overlaps),
// moved by off voxels; bits that land outside dst are dropped. Word-parallel (two shifted
// ORs per source word); reference_or_shifted is its per-bit twin.
void or_shifted(const BitGrid& src, const Box& b, const Vec3i& off, BitGrid& dst);
void reference_or_shifted(const BitGrid& src, const Box& b, const Vec3i& off, BitGrid& dst);

// Sets every voxel of `grid` inside box b that is not 6-connected through unset voxels
// to b's border (enclosed cavities). b must have an unset border layer. Uses `outside`
// as scratch (left dirty inside b; it is cleared first).
void fill_cavities(BitGrid& grid, const Box& b, BitGrid& outside);
void reference_fill_cavities(BitGrid& grid, const Box& b);

// Calls f(x, y, z) for every set voxel of `grid` in b that has an unset 6-neighbour
// (or lies on the grid border).
template <class F>
void for_each_boundary(const BitGrid& grid, const Box& b, F&& f);

uint64_t reverse_bits(uint64_t v);

}  // namespace cellguard::robot_internal

#include "robot/internal/bit_ops_inl.hpp"
