#include "background/internal/support_kernels.hpp"

#include <algorithm>
#include <cassert>
#include <tuple>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include "background/dilation.hpp"
#include "background/internal/bit_rows.hpp"
#include "background/internal/geodesic_round.hpp"
#include "core/cpu_features.hpp"

namespace cellguard::background::internal {

// ---- ReachDisc ----------------------------------------------------------------------------

ReachDisc::ReachDisc(int nx, int ny, std::span<const std::pair<int, int>> disc_rows)
    : nx_(nx), ny_(ny), words_((nx + 63) / 64), by_half_(disc_rows.begin(), disc_rows.end()) {
  last_mask_ = (nx % 64) ? ((1ull << (nx % 64)) - 1) : ~0ull;
  std::sort(by_half_.begin(), by_half_.end(),
            [](const auto& a, const auto& b) { return std::tie(a.second, a.first) < std::tie(b.second, b.first); });
  cur_.assign(size_t(ny) * size_t(words_), 0ull);
  tmp_.assign(cur_.size(), 0ull);
}

void ReachDisc::apply(const uint64_t* foot_rows, uint64_t* out_rows) {
  const int W = words_;
  std::fill_n(out_rows, size_t(ny_) * W, 0ull);
  std::copy_n(foot_rows, size_t(ny_) * W, cur_.begin());
  int half_now = 0;  // cur_ = foot rows dilated along x by half_now
  for (const auto& [dy, half] : by_half_) {
    if (half > half_now) {
      for (int y = 0; y < ny_; ++y) {
        const uint64_t* s = &cur_[size_t(y) * W];
        uint64_t* d = &tmp_[size_t(y) * W];
        if (row_any(s, W)) dilate_row_x(d, s, W, half - half_now, last_mask_);
        else std::fill_n(d, W, 0ull);
      }
      std::swap(cur_, tmp_);
      half_now = half;
    }
    // out[yy] |= cur[yy - dy] for every yy with yy - dy inside the map.
    for (int yy = std::max(0, dy); yy < std::min(ny_, ny_ + dy); ++yy) {
      const uint64_t* s = &cur_[size_t(yy - dy) * W];
      uint64_t* d = out_rows + size_t(yy) * W;
      for (int w = 0; w < W; ++w) d[w] |= s[w];
    }
  }
}

void reach_disc_reference(const std::vector<uint8_t>& foot, int nx, int ny,
                          std::span<const std::pair<int, int>> disc_rows, std::vector<uint8_t>& reach) {
  reach.assign(size_t(nx) * size_t(ny), 0);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      if (!foot[size_t(y) * nx + x]) continue;
      for (const auto& [dy, half] : disc_rows) {
        const int yy = y + dy;
        if (yy < 0 || yy >= ny) continue;
        uint8_t* r = &reach[size_t(yy) * nx];
        std::fill(r + std::max(0, x - half), r + std::min(nx, x + half + 1), uint8_t(1));
      }
    }
}

// ---- GeodesicGrowth -----------------------------------------------------------------------

namespace {
// Rounds over fewer words than this run on the calling thread (the TBB hand-off would cost
// more than it saves; 5 cm grids of the default cell stay below it, 2 cm grids above).
constexpr int64_t kParallelWords = 16384;
// At least this many layers per chunk (each chunk is one TBB task).
constexpr int kMinChunkLayers = 4;
// Rows up to this many words are one AVX2 register.
constexpr int kAvx2Words = 4;

// next = cube(frontier rows around, 1) ∧ rem; rem ∖= next, a word at a time: the 3 x 3
// frontier rows are ORed into u one word ahead, so that the dilation along x sees the
// neighbouring words. kW: the row length in words as a compile-time constant (the loops
// unroll), 0 to read it from words.
template <int kW>
struct ScalarRow {
  int words;
  uint64_t column(const uint64_t* f, ptrdiff_t row_step, ptrdiff_t layer_step, int w) const {
    uint64_t u = 0;
    for (ptrdiff_t dz = -layer_step; dz <= layer_step; dz += layer_step)
      u |= f[dz - row_step + w] | f[dz + w] | f[dz + row_step + w];
    return u;
  }
  unsigned operator()(const uint64_t* f, ptrdiff_t row_step, ptrdiff_t layer_step, uint64_t* rem,
                      uint64_t* next) const {
    const int W = kW > 0 ? kW : words;
    uint64_t prev = 0, cur = column(f, row_step, layer_step, 0), next_any = 0, rem_any = 0;
    for (int w = 0; w < W; ++w) {
      const uint64_t after = w + 1 < W ? column(f, row_step, layer_step, w + 1) : 0;
      const uint64_t x = cur | (cur << 1) | (cur >> 1) | (prev >> 63) | (after << 63);
      const uint64_t grown = x & rem[w];  // padding bits of rem are zero
      rem[w] &= ~grown;
      next[w] = grown;
      next_any |= grown;
      rem_any |= rem[w];
      prev = cur;
      cur = after;
    }
    return unsigned(next_any != 0) | (unsigned(rem_any != 0) << 1);
  }
};
}  // namespace

GeodesicGrowth::GeodesicGrowth(const GridGeometry& geometry, bool allow_avx2)
    : nx_(geometry.nx()),
      ny_(geometry.ny()),
      nz_(geometry.nz()),
      words_((geometry.nx() + 63) / 64),
      avx2_(allow_avx2 && words_ <= kAvx2Words && cpu_has_avx2()),
      geometry_(geometry) {
  stride_ = avx2_ ? kAvx2Words : words_;
  const size_t padded_rows = (size_t(ny_) + 2) * (size_t(nz_) + 2);
  front_.assign(padded_rows * size_t(stride_), 0ull);
  next_.assign(front_.size(), 0ull);
  if (stride_ != words_) rem_.assign(size_t(ny_) * size_t(nz_) * size_t(stride_), 0ull);
  front_rows_.assign(padded_rows, 0);
  next_rows_.assign(padded_rows, 0);
  rem_rows_.assign(padded_rows, 0);
  front_layers_.assign(size_t(nz_) + 2, 0);
  next_layers_.assign(front_layers_.size(), 0);
  rem_layers_.assign(front_layers_.size(), 0);
}

// Copies the seeds into the padded frontier and (with another stride) remaining into rem_,
// sets the flags, and clears what the last call left in the next buffer. Words past a row's
// end (stride_ > words_) stay zero: remaining has none there, so nothing grows into them.
void GeodesicGrowth::load(const BitGrid& seeds, BitGrid& remaining) {
  const int W = words_, S = stride_;
  rem_rows_words_ = rem_.empty() ? remaining.row(0, 0) : rem_.data();
  for (int z = 0; z < nz_; ++z) {
    uint8_t front_any = 0, rem_any = 0;
    for (int y = 0; y < ny_; ++y) {
      const size_t p = padded_row(y, z);
      const uint64_t* s = seeds.row(y, z);
      const uint64_t* r = remaining.row(y, z);
      uint64_t* f = &front_[p * S];
      uint64_t* n = &next_[p * S];
      uint64_t* rm = rem_rows_words_ + (size_t(z) * ny_ + y) * S;
      for (int w = 0; w < W; ++w) {
        f[w] = s[w];
        n[w] = 0;
        rm[w] = r[w];
      }
      front_rows_[p] = row_any(s, W);
      rem_rows_[p] = row_any(r, W);
      next_rows_[p] = 0;
      front_any |= front_rows_[p];
      rem_any |= rem_rows_[p];
    }
    front_layers_[size_t(z) + 1] = front_any;
    rem_layers_[size_t(z) + 1] = rem_any;
    next_layers_[size_t(z) + 1] = 0;
  }
}

void GeodesicGrowth::store(BitGrid& remaining) const {
  if (rem_.empty()) return;  // grown in place
  for (int z = 0; z < nz_; ++z)
    for (int y = 0; y < ny_; ++y)
      std::copy_n(&rem_[(size_t(z) * ny_ + y) * stride_], words_, remaining.row(y, z));
}

geodesic::Round GeodesicGrowth::round_view() {
  geodesic::Round r;
  r.ny = ny_;
  r.stride = stride_;
  r.front = front_.data();
  r.next = next_.data();
  r.rem = rem_rows_words_;
  r.front_rows = front_rows_.data();
  r.next_rows = next_rows_.data();
  r.rem_rows = rem_rows_.data();
  r.front_layers = front_layers_.data();
  r.next_layers = next_layers_.data();
  r.rem_layers = rem_layers_.data();
  return r;
}

void GeodesicGrowth::run_layers(int z0, int z1) {
  const geodesic::Round r = round_view();
  if (avx2_) {
    geodesic::round_layers_avx2(r, z0, z1);
    return;
  }
  switch (words_) {
    case 1: geodesic::round_layers(r, z0, z1, ScalarRow<1>{1}); break;
    case 2: geodesic::round_layers(r, z0, z1, ScalarRow<2>{2}); break;
    case 3: geodesic::round_layers(r, z0, z1, ScalarRow<3>{3}); break;
    case 4: geodesic::round_layers(r, z0, z1, ScalarRow<4>{4}); break;
    default: geodesic::round_layers(r, z0, z1, ScalarRow<0>{words_}); break;
  }
}

int GeodesicGrowth::grow(const BitGrid& seeds, BitGrid& remaining, int max_rounds) {
  assert(seeds.geometry() == geometry_ && remaining.geometry() == geometry_ && !seeds.intersects(remaining));
  load(seeds, remaining);
  int rounds = 0;
  while (rounds < max_rounds) {
    int zlo = 0, zhi = nz_ - 1;
    while (zlo < nz_ && !front_layers_[size_t(zlo) + 1]) ++zlo;
    if (zlo == nz_) break;  // the frontier is empty
    while (!front_layers_[size_t(zhi) + 1]) --zhi;
    ++rounds;
    // The layers that can grow: one beyond the frontier's on each side. Stale rows of the
    // next buffer elsewhere (the frontier two rounds back) are cleared.
    const int a = std::max(0, zlo - 1), b = std::min(nz_, zhi + 2);
    const geodesic::Round clear = round_view();
    for (int z = 0; z < a; ++z) geodesic::clear_next_layer(clear, z);
    for (int z = b; z < nz_; ++z) geodesic::clear_next_layer(clear, z);
    const int layers = b - a;
    const int chunks = int64_t(layers) * ny_ * words_ >= kParallelWords
                           ? std::clamp(layers / kMinChunkLayers, 1, kMaxChunks)
                           : 1;
    if (chunks == 1) {
      run_layers(a, b);
    } else {
      tbb::parallel_for(
          tbb::blocked_range<int>(0, chunks, 1),
          [&](const tbb::blocked_range<int>& range) {
            for (int c = range.begin(); c != range.end(); ++c)
              run_layers(a + layers * c / chunks, a + layers * (c + 1) / chunks);
          },
          tbb::simple_partitioner());
    }
    std::swap(front_, next_);
    std::swap(front_rows_, next_rows_);
    std::swap(front_layers_, next_layers_);
  }
  store(remaining);
  return rounds;
}

int grow_geodesic_reference(const BitGrid& seeds, BitGrid& remaining, int max_rounds) {
  const GridGeometry& g = seeds.geometry();
  BitGrid frontier = seeds, next(g), tmp(g);
  int rounds = 0;
  while (rounds < max_rounds && frontier.any()) {
    ++rounds;
    dilate_cube(frontier, 1, tmp, next);
    next &= remaining;
    remaining.and_not(next);
    std::swap(frontier, next);
  }
  return rounds;
}

}  // namespace cellguard::background::internal
