#include "background/internal/support_kernels.hpp"

#include <algorithm>
#include <cassert>
#include <tuple>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include "background/dilation.hpp"
#include "background/internal/bit_rows.hpp"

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
// At least this many layers per chunk: each chunk recomputes the y-ORed layers at its two
// ends.
constexpr int kMinChunkLayers = 4;
}  // namespace

GeodesicGrowth::GeodesicGrowth(const GridGeometry& geometry)
    : geometry_(geometry),
      nx_(geometry.nx()),
      ny_(geometry.ny()),
      nz_(geometry.nz()),
      words_((geometry.nx() + 63) / 64),
      frontier_(geometry),
      next_(geometry),
      front_rows_(size_t(ny_) * size_t(nz_), 0),
      next_rows_(front_rows_.size(), 0),
      rem_rows_(front_rows_.size(), 0),
      front_layers_(size_t(nz_), 0),
      next_layers_(size_t(nz_), 0),
      rem_layers_(size_t(nz_), 0) {
  for (Chunk& c : chunks_) {
    c.ybuf.assign(size_t(3) * size_t(ny_) * size_t(words_), 0ull);
    c.yflag.assign(size_t(3) * size_t(ny_), 0);
    c.u.assign(size_t(words_), 0ull);
  }
}

void GeodesicGrowth::init_flags(const BitGrid& remaining) {
  const int W = words_;
  for (int z = 0; z < nz_; ++z) {
    uint8_t front_any = 0, rem_any = 0;
    for (int y = 0; y < ny_; ++y) {
      const size_t r = size_t(z) * ny_ + y;
      front_rows_[r] = row_any(frontier_.row(y, z), W);
      rem_rows_[r] = row_any(remaining.row(y, z), W);
      next_rows_[r] = 0;
      front_any |= front_rows_[r];
      rem_any |= rem_rows_[r];
    }
    front_layers_[size_t(z)] = front_any;
    rem_layers_[size_t(z)] = rem_any;
    next_layers_[size_t(z)] = 0;
  }
}

namespace {
// Row length in words: a compile-time constant for the common short rows (up to 256 voxels),
// so that the per-row loops unroll; kW = 0 reads it from the grid.
template <int kW>
struct Words {
  int n;
  int operator()() const { return kW > 0 ? kW : n; }
};
}  // namespace

// Ring slot (z + 3) % 3 of chunk c = frontier layer z ORed over y-1..y+1, with row flags;
// only the rows an output row of [z0, z1) with something remaining needs.
template <int kW>
void GeodesicGrowth::y_layer(int z, int z0, int z1, Chunk& c) const {
  const int slot = (z + 3) % 3;
  if (z < 0 || z >= nz_ || !front_layers_[size_t(z)]) {
    c.ylayer[size_t(slot)] = 0;
    return;
  }
  const int W = Words<kW>{words_}();
  const uint8_t* f = &front_rows_[size_t(z) * ny_];
  const int za = std::max(z - 1, z0), zb = std::min(z + 1, z1 - 1);
  for (int y = 0; y < ny_; ++y) {
    const bool fm = y > 0 && f[y - 1], f0 = f[y], fp = y + 1 < ny_ && f[y + 1];
    uint8_t& flag = c.yflag[size_t(slot) * ny_ + y];
    bool needed = false;
    for (int zz = za; zz <= zb; ++zz) needed |= rem_rows_[size_t(zz) * ny_ + y] != 0;
    flag = needed && (fm || f0 || fp);
    if (!flag) continue;
    uint64_t* d = &c.ybuf[(size_t(slot) * ny_ + y) * W];
    const uint64_t* sm = fm ? frontier_.row(y - 1, z) : nullptr;
    const uint64_t* s0 = f0 ? frontier_.row(y, z) : nullptr;
    const uint64_t* sp = fp ? frontier_.row(y + 1, z) : nullptr;
    for (int w = 0; w < W; ++w) d[w] = (sm ? sm[w] : 0) | (s0 ? s0[w] : 0) | (sp ? sp[w] : 0);
  }
  c.ylayer[size_t(slot)] = 1;
}

void GeodesicGrowth::clear_next_layer(int z) {
  if (!next_layers_[size_t(z)]) return;
  for (int y = 0; y < ny_; ++y) {
    uint8_t& flag = next_rows_[size_t(z) * ny_ + y];
    if (!flag) continue;
    std::fill_n(next_.row(y, z), words_, 0ull);
    flag = 0;
  }
  next_layers_[size_t(z)] = 0;
}

template <int kW>
void GeodesicGrowth::round_layers(int z0, int z1, BitGrid& remaining, Chunk& c) {
  const int W = Words<kW>{words_}();
  y_layer<kW>(z0 - 1, z0, z1, c);
  y_layer<kW>(z0, z0, z1, c);
  for (int z = z0; z < z1; ++z) {
    y_layer<kW>(z + 1, z0, z1, c);
    const int s[3] = {(z + 2) % 3, z % 3, (z + 1) % 3};  // layers z-1, z, z+1
    const bool l[3] = {c.ylayer[size_t(s[0])] != 0, c.ylayer[size_t(s[1])] != 0, c.ylayer[size_t(s[2])] != 0};
    if (!rem_layers_[size_t(z)] || !(l[0] || l[1] || l[2])) {
      clear_next_layer(z);
      continue;
    }
    uint8_t layer_next = 0, layer_rem = 0;
    for (int y = 0; y < ny_; ++y) {
      const size_t r = size_t(z) * ny_ + y;
      const uint64_t* src[3];
      bool any = false;
      for (int i = 0; i < 3; ++i) {
        const bool on = l[i] && c.yflag[size_t(s[i]) * ny_ + y];
        src[i] = on ? &c.ybuf[(size_t(s[i]) * ny_ + y) * W] : nullptr;
        any |= on;
      }
      uint64_t* n = next_.row(y, z);
      if (!rem_rows_[r] || !any) {
        if (next_rows_[r]) {
          std::fill_n(n, W, 0ull);
          next_rows_[r] = 0;
        }
        layer_rem |= rem_rows_[r];
        continue;
      }
      uint64_t* u = c.u.data();
      for (int w = 0; w < W; ++w) u[w] = (src[0] ? src[0][w] : 0) | (src[1] ? src[1][w] : 0) | (src[2] ? src[2][w] : 0);
      uint64_t* rem = remaining.row(y, z);
      uint64_t next_any = 0, rem_any = 0;
      for (int w = 0; w < W; ++w) {
        uint64_t x = u[w] | (u[w] << 1) | (u[w] >> 1);
        if (w > 0) x |= u[w - 1] >> 63;
        if (w + 1 < W) x |= u[w + 1] << 63;
        const uint64_t grown = x & rem[w];  // padding bits of rem are zero
        rem[w] &= ~grown;
        n[w] = grown;
        next_any |= grown;
        rem_any |= rem[w];
      }
      next_rows_[r] = next_any != 0;
      rem_rows_[r] = rem_any != 0;
      layer_next |= next_rows_[r];
      layer_rem |= rem_rows_[r];
    }
    next_layers_[size_t(z)] = layer_next;
    rem_layers_[size_t(z)] = layer_rem;
  }
}

void GeodesicGrowth::run_layers(int z0, int z1, BitGrid& remaining, Chunk& c) {
  switch (words_) {
    case 1: round_layers<1>(z0, z1, remaining, c); break;
    case 2: round_layers<2>(z0, z1, remaining, c); break;
    case 3: round_layers<3>(z0, z1, remaining, c); break;
    case 4: round_layers<4>(z0, z1, remaining, c); break;
    default: round_layers<0>(z0, z1, remaining, c); break;
  }
}

int GeodesicGrowth::grow(const BitGrid& seeds, BitGrid& remaining, int max_rounds) {
  assert(seeds.geometry() == geometry_ && remaining.geometry() == geometry_ && !seeds.intersects(remaining));
  frontier_.copy_from(seeds);
  next_.clear();
  init_flags(remaining);
  int rounds = 0;
  while (rounds < max_rounds) {
    int zlo = 0, zhi = nz_ - 1;
    while (zlo < nz_ && !front_layers_[size_t(zlo)]) ++zlo;
    if (zlo == nz_) break;  // the frontier is empty
    while (!front_layers_[size_t(zhi)]) --zhi;
    ++rounds;
    // The layers that can grow: one beyond the frontier's on each side. Stale rows of the
    // next buffer elsewhere (the frontier two rounds back) are cleared.
    const int a = std::max(0, zlo - 1), b = std::min(nz_, zhi + 2);
    for (int z = 0; z < a; ++z) clear_next_layer(z);
    for (int z = b; z < nz_; ++z) clear_next_layer(z);
    const int layers = b - a;
    const int chunks = int64_t(layers) * ny_ * words_ >= kParallelWords
                           ? std::clamp(layers / kMinChunkLayers, 1, kMaxChunks)
                           : 1;
    if (chunks == 1) {
      run_layers(a, b, remaining, chunks_[0]);
    } else {
      tbb::parallel_for(
          tbb::blocked_range<int>(0, chunks, 1),
          [&](const tbb::blocked_range<int>& range) {
            for (int c = range.begin(); c != range.end(); ++c)
              run_layers(a + layers * c / chunks, a + layers * (c + 1) / chunks, remaining, chunks_[size_t(c)]);
          },
          tbb::simple_partitioner());
    }
    std::swap(frontier_, next_);
    std::swap(front_rows_, next_rows_);
    std::swap(front_layers_, next_layers_);
  }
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
