#include "core/bit_grid.hpp"

#include <cmath>
#include <stdexcept>

#include <algorithm>
#include <cassert>

namespace cellguard {

BitGrid::BitGrid(const GridGeometry& geometry)
    : geometry_(geometry), words_per_row_((geometry.nx() + 63) / 64) {
  const int tail = geometry.nx() % 64;
  last_word_mask_ = tail == 0 ? ~0ull : (1ull << tail) - 1;
  words_.assign(size_t(words_per_row_) * geometry.ny() * geometry.nz(), 0);
}

void BitGrid::clear() { std::fill(words_.begin(), words_.end(), 0ull); }

void BitGrid::clear_layers(int z_begin, int z_end) {
  z_begin = std::clamp(z_begin, 0, geometry_.nz());
  z_end = std::clamp(z_end, z_begin, geometry_.nz());
  // Layers are contiguous runs of rows: one fill.
  std::fill(words_.begin() + row_offset(0, z_begin), words_.begin() + row_offset(0, z_end), 0ull);
}

void BitGrid::fill_all() {
  std::fill(words_.begin(), words_.end(), ~0ull);
  if (last_word_mask_ != ~0ull)
    for (size_t i = size_t(words_per_row_) - 1; i < words_.size(); i += size_t(words_per_row_))
      words_[i] = last_word_mask_;
}

void BitGrid::invert() {
  for (auto& w : words_) w = ~w;
  if (last_word_mask_ != ~0ull)
    for (size_t i = size_t(words_per_row_) - 1; i < words_.size(); i += size_t(words_per_row_))
      words_[i] &= last_word_mask_;
}

BitGrid& BitGrid::operator|=(const BitGrid& o) {
  assert(geometry_ == o.geometry_);
  for (size_t i = 0; i < words_.size(); ++i) words_[i] |= o.words_[i];
  return *this;
}

BitGrid& BitGrid::operator&=(const BitGrid& o) {
  assert(geometry_ == o.geometry_);
  for (size_t i = 0; i < words_.size(); ++i) words_[i] &= o.words_[i];
  return *this;
}

BitGrid& BitGrid::and_not(const BitGrid& o) {
  assert(geometry_ == o.geometry_);
  for (size_t i = 0; i < words_.size(); ++i) words_[i] &= ~o.words_[i];
  return *this;
}

void BitGrid::copy_from(const BitGrid& o) {
  assert(geometry_ == o.geometry_);
  std::copy(o.words_.begin(), o.words_.end(), words_.begin());
}

int64_t BitGrid::count() const {
  int64_t n = 0;
  for (uint64_t w : words_) n += std::popcount(w);
  return n;
}

bool BitGrid::any() const {
  return std::any_of(words_.begin(), words_.end(), [](uint64_t w) { return w != 0; });
}

bool BitGrid::intersects(const BitGrid& o) const {
  assert(geometry_ == o.geometry_);
  for (size_t i = 0; i < words_.size(); ++i)
    if (words_[i] & o.words_[i]) return true;
  return false;
}

int64_t BitGrid::count_and(const BitGrid& o) const {
  assert(geometry_ == o.geometry_);
  int64_t n = 0;
  for (size_t i = 0; i < words_.size(); ++i) n += std::popcount(words_[i] & o.words_[i]);
  return n;
}

void refine_or(const BitGrid& coarse, int factor, BitGrid& fine) {
  const GridGeometry& c = coarse.geometry();
  const GridGeometry& f = fine.geometry();
  if (factor < 1 || c.origin_m() != f.origin_m() ||
      std::abs(c.voxel_size_m() - factor * f.voxel_size_m()) > 1e-9 * c.voxel_size_m())
    throw std::invalid_argument("refine_or: the coarse grid is not the fine grid coarsened by the factor");
  coarse.for_each_set([&](int x, int y, int z) {
    for (int dz = 0; dz < factor; ++dz) {
      const int zz = z * factor + dz;
      if (zz >= f.nz()) break;
      for (int dy = 0; dy < factor; ++dy) {
        const int yy = y * factor + dy;
        if (yy >= f.ny()) break;
        for (int dx = 0; dx < factor; ++dx) {
          const int xx = x * factor + dx;
          if (xx >= f.nx()) break;
          fine.set(xx, yy, zz);
        }
      }
    }
  });
}

}  // namespace cellguard
