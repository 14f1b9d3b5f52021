#pragma once
// The projective integrator's per-sensor kernel and the per-voxel rule's pieces, shared by
// projective.cpp and the AVX2 per-voxel pass (projective_avx2.cpp).
#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>

#include "core/bit_grid.hpp"
#include "core/cpu_features.hpp"
#include "core/geometry.hpp"
#include "core/grid_geometry.hpp"
#include "fusion/fused_grid.hpp"
#include "fusion/internal/depth_pyramid.hpp"

namespace cellguard::fusion::internal::projective {

constexpr float kMinDepth = 1e-3f;  // boxes reaching closer to the image plane are undecidable

struct Kernel {
  Eigen::Matrix3f R;  // sensor <- world
  Vec3f t;
  float fx, fy, cx, cy;
  int W, H;
  Vec3f voxel_half;
  PyramidView free_pyr, occ_pyr;
  // The share rule (free_min_return_share < 1): no-return pixels do not veto freeing.
  bool share_rule = false;
  float min_share = 1.0f;
  PyramidView free_returns_pyr;
  const int32_t* returns_sat = nullptr;
  int levels = 0;     // pyramid levels, their widths and offsets (PyramidLayout)
  std::array<int64_t, 32> level_width{}, level_offset{};
  std::array<int32_t, 32> level_width32{}, level_offset32{};  // the same, for the AVX2 gathers
  Vec3f c000;         // camera-frame centre of voxel (0,0,0)
  Vec3f ex, ey, ez;   // camera-frame step per voxel along world x, y, z
};

// Pixel bounds (before floor) of a box with camera-frame centre c and half extents h:
// pixels floor(i0) .. floor(i1) x floor(j0) .. floor(j1) may see part of it.
struct Window {
  float i0, i1, j0, j1;
};

// |x'/z' - x/z| <= (h.x + |x/z| h.z) / (z - h.z) for every point of the box; false when
// the box reaches the image plane.
inline bool window_of(const Kernel& k, const Vec3f& c, const Vec3f& h, Window& w) {
  const float zn = c.z() - h.z();
  if (!(zn > kMinDepth)) return false;
  const float inv_z = 1.0f / c.z(), inv_n = 1.0f / zn;
  const float xz = c.x() * inv_z, yz = c.y() * inv_z;
  const float u = k.fx * xz + k.cx, v = k.fy * yz + k.cy;
  const float du = k.fx * (h.x() + std::abs(xz) * h.z()) * inv_n;
  const float dv = k.fy * (h.y() + std::abs(yz) * h.z()) * inv_n;
  // Pixel i covers [i - 0.5, i + 0.5): the touched pixels are floor(u -+ du + 0.5).
  w = {u - du + 0.5f, u + du + 0.5f, v - dv + 0.5f, v + dv + 0.5f};
  return true;
}

inline bool inside_image(const Kernel& k, const Window& w) {
  return w.i0 >= 0.0f && w.i1 < float(k.W) && w.j0 >= 0.0f && w.j1 < float(k.H);
}

// Pixels with a return in [i0, i1] x [j0, j1] (inclusive, inside the image), exactly.
inline int returns_in(const Kernel& k, int i0, int i1, int j0, int j1) {
  const int64_t W1 = k.W + 1;
  const int32_t* s = k.returns_sat;
  return s[(j1 + 1) * W1 + i1 + 1] - s[int64_t(j0) * W1 + i1 + 1] - s[(j1 + 1) * W1 + i0] + s[int64_t(j0) * W1 + i0];
}

struct BlockSpan {
  Vec3i lo, hi;
};

// The inside-the-image bits of row (y, z) of block span s (bit i: voxel s.lo.x + i). Blocks
// start at multiples of block_voxels (a power of two <= 64), so they are one word's.
inline uint64_t row_inside_bits(const BitGrid& inside, const BlockSpan& s, int y, int z) {
  const int n = s.hi.x() - s.lo.x();
  const uint64_t row_mask = n >= 64 ? ~0ull : (1ull << n) - 1;
  return (inside.row(y, z)[s.lo.x() >> 6] >> (s.lo.x() & 63)) & row_mask;
}

// Camera-frame centre of the first voxel of row (y, z) from x = x0; the row's next voxels
// follow by c += ex (both the reference and the fast rows step exactly so).
inline Vec3f row_start(const Kernel& k, int x0, int y, int z) {
  return k.c000 + k.ex * float(x0) + k.ey * float(y) + k.ez * float(z);
}

// The per-voxel rule for a voxel whose footprint [i0, i1] x [j0, j1] lies in the image and
// whose far side is at depth z_far (voxel_free after its inside-the-image test), without
// branches: near surfaces and view edges make the outcome unpredictable. The pyramid
// cells are those of PyramidView::footprint_cells (test FootprintCellsAreTheCellsReduceReads):
// the level search needs at most one step past s0 (the footprint spans < 2 cells there),
// and a one-pixel footprint reads level 0 (stride 1), which the same formulas give.
template <bool kShareRule>
inline bool footprint_free(const Kernel& k, float z_far, int i0, int i1, int j0, int j1) {
  const float* cells = kShareRule ? k.free_returns_pyr.cells : k.free_pyr.cells;
  const int s0 = std::max(0, int(std::bit_width(unsigned(std::max(i1 - i0, j1 - j0)))) - 2);
  const int s1 = s0 + int((i1 >> s0) - (i0 >> s0) > 3 || (j1 >> s0) - (j0 >> s0) > 3);
  const bool one_pixel = i0 == i1 && j0 == j1;
  const int level = one_pixel ? 0 : std::min(s1 + 1, k.levels - 1);
  const int s = std::max(level - 1, 0);
  const int64_t w = k.level_width[size_t(level)];
  const float* base = cells + k.level_offset[size_t(level)];
  const int ia = i0 >> s, ib = std::max(ia, (i1 >> s) - 1);
  const int ja = j0 >> s, jb = std::max(ja, (j1 >> s) - 1);
  const float lim = std::min(std::min(base[ja * w + ia], base[ja * w + ib]), std::min(base[jb * w + ia], base[jb * w + ib]));
  if constexpr (!kShareRule) {
    return z_far < lim;
  } else {
    const int pixels = (i1 - i0 + 1) * (j1 - j0 + 1);
    const int returns = returns_in(k, i0, i1, j0, j1);
    return bool(int(z_far < lim) & int(returns >= 1) & int(float(returns) >= k.min_share * float(pixels)));
  }
}

// Camera-frame window bounds and far depth of voxels [0, len) of a row starting at c (the
// window_of arithmetic over arrays, so that it vectorises; the same operations in the same
// order, so the same floats).
inline void row_windows(const Kernel& k, Vec3f c, int len, float* wi0, float* wi1, float* wj0, float* wj1,
                        float* zfar) {
  constexpr int kMax = 64;
  alignas(32) float cx[kMax], cy[kMax], cz[kMax];
  const float hx = k.voxel_half.x(), hy = k.voxel_half.y(), hz = k.voxel_half.z();
  for (int i = 0; i < len; ++i, c += k.ex) cx[i] = c.x(), cy[i] = c.y(), cz[i] = c.z();
  for (int i = 0; i < len; ++i) {
    const float zn = cz[i] - hz;
    const float inv_z = 1.0f / cz[i], inv_n = 1.0f / zn;
    const float xz = cx[i] * inv_z, yz = cy[i] * inv_z;
    const float u = k.fx * xz + k.cx, v = k.fy * yz + k.cy;
    const float du = k.fx * (hx + std::abs(xz) * hz) * inv_n;
    const float dv = k.fy * (hy + std::abs(yz) * hz) * inv_n;
    wi0[i] = u - du + 0.5f;
    wi1[i] = u + du + 0.5f;
    wj0[i] = v - dv + 0.5f;
    wj1[i] = v + dv + 0.5f;
    zfar[i] = cz[i] + hz;
  }
}

// Marks the voxels along pixel row v's hit bands occupied (splat_row, the reference; its
// fast twins splat_row_fast and splat_row_avx2). Rows of one sensor run in parallel and may
// store the same value into one voxel: relaxed atomic stores. (Tried and dropped in session
// 5: samples over arrays of 8 lanes in scalar code, and skipping stores that repeat the
// previous voxel; both were slower, the second from unpredictable branches.)
struct SplatRow {
  const SensorFusionModel& s;
  const GridGeometry& g;
  Vec3f eye_g, row_base, du;
  int shift;
  int64_t bdx, bdy;
  const float* depth;
  int8_t* ev;
  uint8_t* states;

  SplatRow(const FusionModel& m, int sensor, int v, SensorBuffers& buf)
      : s(m.sensor(sensor)), g(m.grid()), shift(m.block_shift()), bdx(m.block_dims().x()), bdy(m.block_dims().y()),
        depth(buf.depth_m.data() + int64_t(v) * m.sensor(sensor).width), ev(buf.evidence.data()),
        states(buf.block_state.data()) {
    const float inv_vs = float(1.0 / g.voxel_size_m());
    eye_g = (s.eye_world_m - g.origin_m().cast<float>()) * inv_vs;
    const Eigen::Matrix3f Rg = s.R_world_sensor * inv_vs;  // sensor ray -> grid units
    row_base = Rg.col(1) * ((float(v) - s.cy) / s.fy) + Rg.col(2);
    du = Rg.col(0) / s.fx;
  }
  // Sample i of n along the band [d - b, d + b] of ray r (grid units per metre of depth).
  void mark_sample(const Vec3f& r, float t0, float dz, int i) const {
    const Vec3f p = eye_g + r * (t0 + dz * float(i));
    const int x = int(std::floor(p.x())), y = int(std::floor(p.y())), z = int(std::floor(p.z()));
    if (unsigned(x) >= unsigned(g.nx()) || unsigned(y) >= unsigned(g.ny()) || unsigned(z) >= unsigned(g.nz())) return;
    std::atomic_ref<int8_t>(ev[g.index(x, y, z)]).store(s.occupied_units, std::memory_order_relaxed);
    const int64_t blk = (x >> shift) + bdx * ((y >> shift) + bdy * (z >> shift));
    std::atomic_ref<uint8_t>(states[blk]).store(uint8_t(BlockState::mixed), std::memory_order_relaxed);
  }
};

// |r| as x^2 + (y^2 + z^2) under the root, written out so that the AVX2 set-up
// (splat_setup_avx2) can use the same operations in lanes.
inline float ray_norm(const Vec3f& r) { return std::sqrt(r.x() * r.x() + (r.y() * r.y() + r.z() * r.z())); }

// The per-pixel set-up of a chunk of a row (ray, band, sample count and spacing: a square
// root and a division per pixel) over arrays, so that it vectorises. With 14 stereo cameras
// (2.3 M pixels a cycle) this set-up dominated the splat.
struct SplatChunk {
  static constexpr int kPixels = 128;
  int pixels = 0;
  alignas(32) float rx[kPixels], ry[kPixels], rz[kPixels], t0[kPixels], dz[kPixels], band[kPixels];
  alignas(32) int count[kPixels];  // samples of each pixel; 0 without a return
};

inline void splat_setup(const SplatRow& row, int u0, SplatChunk& c) {
  const SensorFusionModel& s = row.s;
  c.pixels = std::min(SplatChunk::kPixels, s.width - u0);
  const float* depth = row.depth + u0;
  for (int k = 0; k < c.pixels; ++k) c.band[k] = depth[k] > 0.0f ? s.band(depth[k]) : 0.0f;
  for (int k = 0; k < c.pixels; ++k) {
    const float f = float(u0 + k) - s.cx;
    const Vec3f r = row.row_base + row.du * f;
    const float b = c.band[k];
    const float len = 2.0f * b * ray_norm(r);
    const int n = int(len) + 2;
    c.rx[k] = r.x(), c.ry[k] = r.y(), c.rz[k] = r.z();
    c.t0[k] = depth[k] - b;
    c.dz[k] = 2.0f * b / float(n - 1);
    c.count[k] = depth[k] > 0.0f ? n : 0;
  }
}

// splat_row_fast with the samples of 8 pixels at a time in lanes (sample i of each), their
// voxel and block indices computed there, then stored one by one. Same voxels (tests/fusion/
// fusion_fast_kernels_test.cpp). Only call it when cpu_has_avx2().
void splat_row_avx2(const FusionModel& m, int sensor, int v, SensorBuffers& buf);

// The per-voxel pass of per_voxel_block_fast with the footprint rule over 8 voxels at a
// time (AVX2 gathers), the rows of the block batched so that short rows fill the lanes.
// Same bits (tests/fusion/fusion_fast_kernels_test.cpp). Only call it when cpu_has_avx2().
template <bool kShareRule>
void per_voxel_block_avx2(const GridGeometry& g, const Kernel& k, const BitGrid& inside, const BlockSpan& s,
                          int8_t free_units, int8_t* ev);

}  // namespace cellguard::fusion::internal::projective
