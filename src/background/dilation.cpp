#include "background/dilation.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "background/internal/bit_rows.hpp"

namespace cellguard::background {

using internal::dilate_row_x;
using internal::for_each_dilation_step;
using internal::row_any;

namespace {
// Largest integer offset n with n^2 <= r2 (r2 in voxel units squared), robust to rounding.
int max_offset(double r2) {
  if (r2 < 0) return -1;
  int n = int(std::floor(std::sqrt(r2)));
  while (double(n + 1) * (n + 1) <= r2) ++n;
  while (n > 0 && double(n) * n > r2) --n;
  return n;
}
// Squared radius in voxels, nudged by a relative epsilon so that a margin that is an
// exact multiple of the voxel size (0.1 m / 0.05 m) includes that offset.
double radius2_vox(double radius_m, double voxel_m) {
  const double r = radius_m / voxel_m;
  return r * r * (1.0 + 1e-9);
}
}  // namespace

BallDilator::BallDilator(const GridGeometry& geometry, double radius_m)
    : geometry_(geometry), radius_m_(radius_m) {
  const double r2 = radius2_vox(radius_m, geometry.voxel_size_m());
  k_ = std::max(0, max_offset(r2));
  for (int dz = -k_; dz <= k_; ++dz)
    for (int dy = -k_; dy <= k_; ++dy) {
      const int hw = max_offset(r2 - double(dy) * dy - double(dz) * dz);
      if (hw >= 0) offsets_.push_back({dy, dz, hw});
    }
  xrows_.assign(size_t(k_ + 1) * size_t((geometry.nx() + 63) / 64), 0ull);
}

void BallDilator::apply(const BitGrid& src, BitGrid& out) {
  assert(src.geometry() == geometry_ && out.geometry() == geometry_ && &src != &out);
  const int W = src.words_per_row();
  const uint64_t last_mask = src.row_word_mask(W - 1);
  const int ny = geometry_.ny(), nz = geometry_.nz();
  out.clear();
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y) {
      const uint64_t* s = src.row(y, z);
      if (!row_any(s, W)) continue;
      // xrows_[j] = s dilated by j along x, grown one step at a time.
      for (int w = 0; w < W; ++w) xrows_[size_t(w)] = s[w];
      for (int j = 1; j <= k_; ++j)
        dilate_row_x(&xrows_[size_t(j) * W], &xrows_[size_t(j - 1) * W], W, 1, last_mask);
      for (const Offset& o : offsets_) {
        const int ty = y + o.dy, tz = z + o.dz;
        if (unsigned(ty) >= unsigned(ny) || unsigned(tz) >= unsigned(nz)) continue;
        uint64_t* t = out.row(ty, tz);
        const uint64_t* xr = &xrows_[size_t(o.half_width_x) * W];
        for (int w = 0; w < W; ++w) t[w] |= xr[w];
      }
    }
}

void dilate_ball_reference(const BitGrid& src, double radius_m, BitGrid& out) {
  const GridGeometry& g = src.geometry();
  out = BitGrid(g);
  const double r2 = radius2_vox(radius_m, g.voxel_size_m());
  const int k = std::max(0, max_offset(r2));
  src.for_each_set([&](int x, int y, int z) {
    for (int dz = -k; dz <= k; ++dz)
      for (int dy = -k; dy <= k; ++dy)
        for (int dx = -k; dx <= k; ++dx)
          if (double(dx) * dx + double(dy) * dy + double(dz) * dz <= r2)
            out.set_if_inside(Vec3i(x + dx, y + dy, z + dz));
  });
}

namespace {
// Grids of fewer words than this are dilated on the calling thread; larger ones split their
// layers over TBB tasks (each output row is written by one task: the result does not depend
// on the split).
constexpr int64_t kParallelCubeWords = 32768;

template <class F>
void for_layers(const GridGeometry& g, int words_per_row, F&& f) {
  if (int64_t(g.nz()) * g.ny() * words_per_row < kParallelCubeWords) {
    f(0, g.nz());
    return;
  }
  tbb::parallel_for(tbb::blocked_range<int>(0, g.nz(), 4),
                    [&](const tbb::blocked_range<int>& r) { f(r.begin(), r.end()); });
}
}  // namespace

void dilate_cube(const BitGrid& src, int k, BitGrid& tmp, BitGrid& out) {
  assert(&src != &out && &tmp != &out && &tmp != &src);
  const GridGeometry& g = src.geometry();
  const int W = src.words_per_row();
  const uint64_t last_mask = src.row_word_mask(W - 1);
  const int ny = g.ny(), nz = g.nz();
  if (k <= 0) {
    out.copy_from(src);
    return;
  }
  // Each axis as a few steps "x | x shifted by +-s" (internal::for_each_dilation_step: the
  // shifts add up to k, ~log2 k steps instead of 2k + 1 row ORs per row; at 2 cm the shadow
  // tracker's seed gate dilates by 23). x: per row, into out. y: within each z-slice,
  // ping-ponging between out and tmp, ending in tmp. z: whole layers, tmp and out, ending in out.
  for_layers(g, W, [&](int z0, int z1) {
    for (int z = z0; z < z1; ++z) {
      for (int y = 0; y < ny; ++y) {
        const uint64_t* s = src.row(y, z);
        uint64_t* o = out.row(y, z);
        if (row_any(s, W)) dilate_row_x(o, s, W, k, last_mask);
        else for (int w = 0; w < W; ++w) o[w] = 0;
      }
      BitGrid* from = &out;
      BitGrid* to = &tmp;
      for_each_dilation_step(k, [&](int sh) {
        for (int y = 0; y < ny; ++y) {
          uint64_t* t = to->row(y, z);
          const uint64_t* c = from->row(y, z);
          const uint64_t* lo = y - sh >= 0 ? from->row(y - sh, z) : nullptr;
          const uint64_t* hi = y + sh < ny ? from->row(y + sh, z) : nullptr;
          for (int w = 0; w < W; ++w) t[w] = c[w] | (lo ? lo[w] : 0) | (hi ? hi[w] : 0);
        }
        std::swap(from, to);
      });
      if (from != &tmp)  // an even number of steps: the result is in out
        for (int y = 0; y < ny; ++y) std::copy_n(out.row(y, z), W, tmp.row(y, z));
    }
  });
  BitGrid* from = &tmp;
  BitGrid* to = &out;
  for_each_dilation_step(k, [&](int sh) {
    for_layers(g, W, [&](int z0, int z1) {
      for (int z = z0; z < z1; ++z)
        for (int y = 0; y < ny; ++y) {
          uint64_t* o = to->row(y, z);
          const uint64_t* c = from->row(y, z);
          const uint64_t* lo = z - sh >= 0 ? from->row(y, z - sh) : nullptr;
          const uint64_t* hi = z + sh < nz ? from->row(y, z + sh) : nullptr;
          for (int w = 0; w < W; ++w) o[w] = c[w] | (lo ? lo[w] : 0) | (hi ? hi[w] : 0);
        }
    });
    std::swap(from, to);
  });
  if (from != &out) out.copy_from(tmp);
}

void dilate_cube_reference(const BitGrid& src, int k, BitGrid& out) {
  out = BitGrid(src.geometry());
  src.for_each_set([&](int x, int y, int z) {
    for (int dz = -k; dz <= k; ++dz)
      for (int dy = -k; dy <= k; ++dy)
        for (int dx = -k; dx <= k; ++dx) out.set_if_inside(Vec3i(x + dx, y + dy, z + dz));
  });
}

}  // namespace cellguard::background
