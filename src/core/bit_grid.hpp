#pragma once
// One bit a voxel over a GridGeometry, for binary volumes (robot occupancy, zones,
// foreground, background). Each x-row starts on a fresh 64-bit word, so neighbours
// along y and z are whole-word offsets and dilations / flood fills run word-parallel.
// Invariant: padding bits past nx in a row's last word are always zero.
#include <bit>
#include <cstdint>
#include <vector>

#include "core/grid_geometry.hpp"

namespace cellguard {

class BitGrid {
 public:
  BitGrid() = default;
  explicit BitGrid(const GridGeometry& geometry);

  const GridGeometry& geometry() const { return geometry_; }
  int words_per_row() const { return words_per_row_; }
  int64_t word_count() const { return int64_t(words_.size()); }
  uint64_t* words() { return words_.data(); }
  const uint64_t* words() const { return words_.data(); }
  // First word of row (y, z).
  int64_t row_offset(int y, int z) const {
    return (int64_t(y) + int64_t(geometry_.ny()) * z) * words_per_row_;
  }
  uint64_t* row(int y, int z) { return words_.data() + row_offset(y, z); }
  const uint64_t* row(int y, int z) const { return words_.data() + row_offset(y, z); }
  // Mask of the valid bits of word w (0-based) of a row.
  uint64_t row_word_mask(int w) const { return w == words_per_row_ - 1 ? last_word_mask_ : ~0ull; }

  bool test(int x, int y, int z) const {
    return (words_[size_t(row_offset(y, z) + (x >> 6))] >> (x & 63)) & 1u;
  }
  bool test(const Vec3i& v) const { return test(v.x(), v.y(), v.z()); }
  void set(int x, int y, int z) { words_[size_t(row_offset(y, z) + (x >> 6))] |= 1ull << (x & 63); }
  void set(const Vec3i& v) { set(v.x(), v.y(), v.z()); }
  void reset(int x, int y, int z) { words_[size_t(row_offset(y, z) + (x >> 6))] &= ~(1ull << (x & 63)); }
  void assign(int x, int y, int z, bool on) { on ? set(x, y, z) : reset(x, y, z); }
  // Sets the voxel if it lies in the grid; returns whether it did.
  bool set_if_inside(const Vec3i& v) {
    if (!geometry_.contains(v)) return false;
    set(v);
    return true;
  }

  void clear();      // all zero
  void clear_layers(int z_begin, int z_end);  // layers [z_begin, z_end) zero (clamped to the grid)
  void fill_all();   // all voxels one (padding stays zero)
  BitGrid& operator|=(const BitGrid& o);
  BitGrid& operator&=(const BitGrid& o);
  BitGrid& and_not(const BitGrid& o);  // this &= ~o
  void invert();                       // padding stays zero
  void copy_from(const BitGrid& o);    // same geometry, no allocation

  int64_t count() const;
  bool any() const;
  bool intersects(const BitGrid& o) const;
  int64_t count_and(const BitGrid& o) const;
  bool operator==(const BitGrid& o) const { return geometry_ == o.geometry_ && words_ == o.words_; }

  // Calls f(x, y, z) for every set voxel in memory order.
  template <class F>
  void for_each_set(F&& f) const {
    for (int z = 0; z < geometry_.nz(); ++z)
      for (int y = 0; y < geometry_.ny(); ++y) {
        const uint64_t* r = row(y, z);
        for (int w = 0; w < words_per_row_; ++w) {
          uint64_t bits = r[w];
          while (bits) {
            const int b = std::countr_zero(bits);
            f(w * 64 + b, y, z);
            bits &= bits - 1;
          }
        }
      }
  }

 private:
  GridGeometry geometry_;
  int words_per_row_ = 0;
  uint64_t last_word_mask_ = ~0ull;
  std::vector<uint64_t> words_;
};

// fine |= every voxel of `fine` whose centre lies in a set voxel of `coarse`. The grids share
// their origin and coarse's voxel is `factor` times fine's (checked; throws
// std::invalid_argument otherwise). Conservative refinement: a coarse voxel's volume is
// exactly covered by its factor^3 fine voxels. No allocation.
void refine_or(const BitGrid& coarse, int factor, BitGrid& fine);

}  // namespace cellguard
