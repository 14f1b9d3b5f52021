// Projective integration: every voxel of a sensor's view looks itself up in the depth
// image (as nvblox does), conservatively. A voxel is FREE only if every pixel its
// projected silhouette touches (a conservative bound of it) lies in the image, has a
// return, and sees past the voxel's far side minus the hit band: z_far < min(d - b). A
// single pixel with no return, a pixel seeing something nearer (a thin bar), or a part
// outside the field of view keeps it from being free: a hidden object could be there.
// OCCUPIED comes from splatting each valid pixel's hit band [d - b, d + b] into the voxels
// along its ray, so no measured surface, however thin, is lost. Everything else stays 0.
//
// Speed: whole blocks (block_voxels^3) are decided by one footprint lookup when their
// footprint is entirely free or entirely behind every surface; only blocks that straddle
// a surface or the frustum edge run the per-voxel rule. A block whose uniform content did
// not change since the last cycle is not rewritten.
//
// Fast kernels (ProjectiveOptions::fast_kernels, the default), each with its simple twin
// below it and the same bits (tests/fusion/fusion_fast_kernels_test.cpp): the geometry of
// every block and voxel is static (sensors do not move), so the model holds each block's
// depth range and pyramid cells and each voxel's "footprint inside the image" bit
// (ProjectiveView); a mixed block runs its rows of voxels with the projection written
// over arrays (the compiler vectorises it), rows wholly outside the image are cleared
// without projecting, and the footprint rule runs without branches.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>

#include "fusion/internal/depth_pyramid.hpp"
#include "fusion/internal/integrators.hpp"

namespace cellguard::fusion::internal {
namespace {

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
  Vec3f c000;         // camera-frame centre of voxel (0,0,0)
  Vec3f ex, ey, ez;   // camera-frame step per voxel along world x, y, z
};

// The geometry of sensor `sensor`; with buffers, also this cycle's pyramids.
Kernel make_kernel(const FusionModel& m, int sensor, const SensorBuffers* buffers) {
  const SensorFusionModel& s = m.sensor(sensor);
  Kernel k;
  k.R = s.R_sensor_world;
  k.t = s.t_sensor_world;
  k.fx = s.fx, k.fy = s.fy, k.cx = s.cx, k.cy = s.cy;
  k.W = s.width, k.H = s.height;
  k.voxel_half = s.voxel_half_extent;
  k.levels = std::min(s.pyramid.levels(), int(k.level_width.size()));
  for (int l = 0; l < k.levels; ++l) {
    k.level_width[size_t(l)] = s.pyramid.width[size_t(l)];
    k.level_offset[size_t(l)] = s.pyramid.offset[size_t(l)];
  }
  if (buffers) {
    const SensorBuffers& buf = *buffers;
    k.free_pyr = {&s.pyramid, buf.free_limit.data()};
    k.occ_pyr = {&s.pyramid, buf.occ_limit.data()};
    if (!buf.returns_sat.empty()) {
      k.share_rule = true;
      k.min_share = float(m.config().free_min_return_share);
      k.free_returns_pyr = {&s.pyramid, buf.free_limit_returns.data()};
      k.returns_sat = buf.returns_sat.data();
    }
  }
  const GridGeometry& g = m.grid();
  const float vs = float(g.voxel_size_m());
  k.c000 = k.R * (g.origin_m().cast<float>() + Vec3f::Constant(0.5f * vs)) + k.t;
  k.ex = k.R.col(0) * vs;
  k.ey = k.R.col(1) * vs;
  k.ez = k.R.col(2) * vs;
  return k;
}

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

// The per-voxel rule (the simple twin of the block shortcuts).
inline bool voxel_free(const Kernel& k, const Vec3f& c) {
  Window w;
  if (!window_of(k, c, k.voxel_half, w) || !inside_image(k, w)) return false;
  const int i0 = int(w.i0), i1 = int(w.i1), j0 = int(w.j0), j1 = int(w.j1);
  if (!k.share_rule) return c.z() + k.voxel_half.z() < k.free_pyr.min(i0, i1, j0, j1);
  // Every return in the footprint (read over a superset: conservative) sees past the voxel,
  // and enough of the footprint's own pixels (counted exactly) have a return.
  if (!(c.z() + k.voxel_half.z() < k.free_returns_pyr.min(i0, i1, j0, j1))) return false;
  const int pixels = (i1 - i0 + 1) * (j1 - j0 + 1);
  const int returns = returns_in(k, i0, i1, j0, j1);
  return returns >= 1 && float(returns) >= k.min_share * float(pixels);
}

enum class BlockClass { unknown, free, mixed };

// Block b in the camera frame: centre c and half extents h (shared by the reference
// classification and the static view, so both see the same floats).
inline void block_in_camera(const FusionModel& m, const Kernel& k, int64_t b, Vec3f& c, Vec3f& h) {
  c = k.R * m.block_center_world(b) + k.t;
  h = k.R.cwiseAbs() * m.block_half_extent_world(b);
}

// The reference block classification (geometry and pyramid reads every cycle).
BlockClass classify_block(const Kernel& k, const Vec3f& c, const Vec3f& h) {
  if (c.z() + h.z() <= kMinDepth) return BlockClass::unknown;  // behind the camera
  Window w;
  if (!window_of(k, c, h, w)) return BlockClass::mixed;         // contains the camera plane
  if (w.i1 < 0.0f || w.i0 >= float(k.W) || w.j1 < 0.0f || w.j0 >= float(k.H))
    return BlockClass::unknown;                                 // outside the field of view
  const bool inside = inside_image(k, w);
  const int i0 = int(std::max(w.i0, 0.0f)), i1 = int(std::min(w.i1, float(k.W - 1)));
  const int j0 = int(std::max(w.j0, 0.0f)), j1 = int(std::min(w.j1, float(k.H - 1)));
  // Behind every hit band it could be seen through (or seen by no return at all).
  if (c.z() - h.z() > k.occ_pyr.max(i0, i1, j0, j1)) return BlockClass::unknown;
  if (inside && c.z() + h.z() < k.free_pyr.min(i0, i1, j0, j1)) return BlockClass::free;
  return BlockClass::mixed;
}

// The same decision from the block's static view: two reads of four cells.
inline BlockClass classify_block_fast(const ProjectiveView::Block& v, const float* occ, const float* free) {
  if (v.reach == ProjectiveView::Reach::outside) return BlockClass::unknown;
  if (v.reach == ProjectiveView::Reach::camera_plane) return BlockClass::mixed;
  const auto& c = v.cells;
  if (v.z_near > std::max(std::max(occ[c[0]], occ[c[1]]), std::max(occ[c[2]], occ[c[3]]))) return BlockClass::unknown;
  if (v.inside && v.z_far < std::min(std::min(free[c[0]], free[c[1]]), std::min(free[c[2]], free[c[3]])))
    return BlockClass::free;
  return BlockClass::mixed;
}

struct BlockSpan {
  Vec3i lo, hi;
};

BlockSpan block_span(const FusionModel& m, int64_t b) {
  const int B = m.block_voxels();
  const Vec3i lo = m.block_coords(b) * B;
  return {lo, (lo.array() + B).min(m.grid().dims().array())};
}

// Camera-frame centre of the first voxel of row (y, z) from x = x0; the row's next voxels
// follow by c += ex (both the reference and the fast rows step exactly so).
inline Vec3f row_start(const Kernel& k, int x0, int y, int z) {
  return k.c000 + k.ex * float(x0) + k.ey * float(y) + k.ez * float(z);
}

void fill_block(const GridGeometry& g, const BlockSpan& s, int8_t value, int8_t* ev) {
  for (int z = s.lo.z(); z < s.hi.z(); ++z)
    for (int y = s.lo.y(); y < s.hi.y(); ++y) {
      int8_t* row = ev + g.index(s.lo.x(), y, z);
      std::fill(row, row + (s.hi.x() - s.lo.x()), value);
    }
}

// The reference per-voxel pass over a block.
void per_voxel_block(const GridGeometry& g, const Kernel& k, const BlockSpan& s, int8_t free_units, int8_t* ev) {
  for (int z = s.lo.z(); z < s.hi.z(); ++z)
    for (int y = s.lo.y(); y < s.hi.y(); ++y) {
      int8_t* row = ev + g.index(0, y, z);
      Vec3f c = row_start(k, s.lo.x(), y, z);
      for (int x = s.lo.x(); x < s.hi.x(); ++x, c += k.ex) row[x] = voxel_free(k, c) ? free_units : int8_t(0);
    }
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

// The fast per-voxel pass: rows of voxels, the voxels outside the image (static) skipped,
// the projection of the others written over arrays so that it vectorises. Per voxel the
// same operations as window_of / voxel_free in the same order: the same bits.
template <bool kShareRule>
void per_voxel_block_fast(const GridGeometry& g, const Kernel& k, const BitGrid& inside, const BlockSpan& s,
                          int8_t free_units, int8_t* ev) {
  constexpr int kMax = 64;  // block_voxels <= 64 (FusionModel)
  alignas(32) float cx[kMax], cy[kMax], cz[kMax], wi0[kMax], wi1[kMax], wj0[kMax], wj1[kMax], zfar[kMax];
  const int n = s.hi.x() - s.lo.x();
  const uint64_t row_mask = n >= 64 ? ~0ull : (1ull << n) - 1;
  const float hx = k.voxel_half.x(), hy = k.voxel_half.y(), hz = k.voxel_half.z();
  for (int z = s.lo.z(); z < s.hi.z(); ++z)
    for (int y = s.lo.y(); y < s.hi.y(); ++y) {
      int8_t* row = ev + g.index(s.lo.x(), y, z);
      // Blocks start at multiples of block_voxels (a power of two <= 64): one word.
      const uint64_t bits = (inside.row(y, z)[s.lo.x() >> 6] >> (s.lo.x() & 63)) & row_mask;
      if (!bits) {
        std::memset(row, 0, size_t(n));
        continue;
      }
      const int len = 64 - std::countl_zero(bits);  // voxels [0, len) need their centre
      Vec3f c = row_start(k, s.lo.x(), y, z);
      for (int i = 0; i < len; ++i, c += k.ex) cx[i] = c.x(), cy[i] = c.y(), cz[i] = c.z();
      for (int i = 0; i < len; ++i) {  // window_of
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
      for (int i = 0; i < n; ++i) {
        // Voxels outside the image read pixel 0 (converting their window could overflow).
        const bool in = (bits >> i) & 1;
        const int i0 = in ? int(wi0[i]) : 0, i1 = in ? int(wi1[i]) : 0;
        const int j0 = in ? int(wj0[i]) : 0, j1 = in ? int(wj1[i]) : 0;
        const bool free = in & footprint_free<kShareRule>(k, zfar[i], i0, i1, j0, j1);
        row[i] = int8_t(free_units & -int8_t(free));
      }
    }
}

void integrate_block(const FusionModel& m, const Kernel& k, int sensor, int64_t b, SensorBuffers& buf,
                     const ProjectiveOptions& opt) {
  const GridGeometry& g = m.grid();
  const SensorFusionModel& sm = m.sensor(sensor);
  const int8_t free_units = sm.free_units;
  BlockClass cls = BlockClass::mixed;
  if (opt.block_shortcuts && opt.fast_kernels) {
    cls = classify_block_fast(sm.projective.blocks[size_t(b)], k.occ_pyr.cells, k.free_pyr.cells);
  } else if (opt.block_shortcuts) {
    Vec3f c, h;
    block_in_camera(m, k, b, c, h);
    cls = classify_block(k, c, h);
  }
  uint8_t& state = buf.block_state[size_t(b)];
  const BlockSpan span = block_span(m, b);
  int8_t* ev = buf.evidence.data();
  if (cls == BlockClass::unknown || cls == BlockClass::free) {
    const auto want = cls == BlockClass::free ? BlockState::free : BlockState::unknown;
    if (state != uint8_t(want)) fill_block(g, span, cls == BlockClass::free ? free_units : int8_t(0), ev);
    state = uint8_t(want);
    return;
  }
  if (!opt.fast_kernels)
    per_voxel_block(g, k, span, free_units, ev);
  else if (k.share_rule)
    per_voxel_block_fast<true>(g, k, sm.projective.voxel_inside, span, free_units, ev);
  else
    per_voxel_block_fast<false>(g, k, sm.projective.voxel_inside, span, free_units, ev);
  state = uint8_t(BlockState::mixed);
}

// Marks the voxels along pixel row v's hit bands occupied (the reference twin of
// splat_row_fast). Rows of one sensor run in parallel and may store the same value into
// one voxel: relaxed atomic stores. (Tried and dropped: samples over arrays of 8 lanes, and
// skipping stores that repeat the previous voxel; both were slower, the second from
// unpredictable branches.)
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

void splat_row(const FusionModel& m, int sensor, int v, SensorBuffers& buf) {
  const SplatRow row(m, sensor, v, buf);
  for (int u = 0; u < row.s.width; ++u) {
    const float d = row.depth[u];
    if (!(d > 0.0f)) continue;
    const Vec3f r = row.row_base + row.du * (float(u) - row.s.cx);
    const float b = row.s.band(d);
    // Samples along [d - b, d + b] at most one voxel apart (a voxel the band only clips
    // at a corner may be missed; the ray-cast reference marks it).
    const float len = 2.0f * b * r.norm();
    const int n = int(len) + 2;
    const float dz = 2.0f * b / float(n - 1);
    for (int i = 0; i < n; ++i) row.mark_sample(r, d - b, dz, i);
  }
}

// The same samples, the per-pixel set-up (ray, band, sample count and spacing: a square
// root and a division per pixel) written over arrays of a chunk of the row so that it
// vectorises, then the samples. With 14 stereo cameras (2.3 M pixels a cycle) the set-up
// dominated. Same floats as splat_row: tests/fusion/fusion_fast_kernels_test.cpp.
void splat_row_fast(const FusionModel& m, int sensor, int v, SensorBuffers& buf) {
  const SplatRow row(m, sensor, v, buf);
  const SensorFusionModel& s = row.s;
  constexpr int kChunk = 128;
  alignas(32) float rx[kChunk], ry[kChunk], rz[kChunk], t0[kChunk], dz[kChunk], band[kChunk];
  alignas(32) int count[kChunk];
  for (int u0 = 0; u0 < s.width; u0 += kChunk) {
    const int len_px = std::min(kChunk, s.width - u0);
    const float* depth = row.depth + u0;
    for (int k = 0; k < len_px; ++k) band[k] = depth[k] > 0.0f ? s.band(depth[k]) : 0.0f;
    for (int k = 0; k < len_px; ++k) {
      const float f = float(u0 + k) - s.cx;
      const Vec3f r = row.row_base + row.du * f;
      const float b = band[k];
      const float len = 2.0f * b * r.norm();
      const int n = int(len) + 2;
      rx[k] = r.x(), ry[k] = r.y(), rz[k] = r.z();
      t0[k] = depth[k] - b;
      dz[k] = 2.0f * b / float(n - 1);
      count[k] = depth[k] > 0.0f ? n : 0;
    }
    for (int k = 0; k < len_px; ++k) {
      const Vec3f r(rx[k], ry[k], rz[k]);
      for (int i = 0; i < count[k]; ++i) row.mark_sample(r, t0[k], dz[k], i);
    }
  }
}

}  // namespace

ProjectiveView projective_view(const FusionModel& m, int sensor) {
  const Kernel k = make_kernel(m, sensor, nullptr);
  const PyramidLayout& L = m.sensor(sensor).pyramid;
  ProjectiveView view;
  view.blocks.resize(size_t(m.block_count()));
  for (int64_t b = 0; b < m.block_count(); ++b) {
    // classify_block's geometric part, with the same floats.
    ProjectiveView::Block& out = view.blocks[size_t(b)];
    Vec3f c, h;
    block_in_camera(m, k, b, c, h);
    out.z_near = c.z() - h.z();
    out.z_far = c.z() + h.z();
    Window w;
    if (c.z() + h.z() <= kMinDepth) continue;  // outside
    if (!window_of(k, c, h, w)) {
      out.reach = ProjectiveView::Reach::camera_plane;
      continue;
    }
    if (w.i1 < 0.0f || w.i0 >= float(k.W) || w.j1 < 0.0f || w.j0 >= float(k.H)) continue;  // outside
    out.reach = ProjectiveView::Reach::in_view;
    out.inside = inside_image(k, w);
    const int i0 = int(std::max(w.i0, 0.0f)), i1 = int(std::min(w.i1, float(k.W - 1)));
    const int j0 = int(std::max(w.j0, 0.0f)), j1 = int(std::min(w.j1, float(k.H - 1)));
    out.cells = PyramidView::footprint_cells(L, i0, i1, j0, j1);
  }
  // voxel_free's geometric part, voxel by voxel along the rows of each block.
  const GridGeometry& g = m.grid();
  view.voxel_inside = BitGrid(g);
  for (int64_t b = 0; b < m.block_count(); ++b) {
    const BlockSpan s = block_span(m, b);
    for (int z = s.lo.z(); z < s.hi.z(); ++z)
      for (int y = s.lo.y(); y < s.hi.y(); ++y) {
        Vec3f c = row_start(k, s.lo.x(), y, z);
        for (int x = s.lo.x(); x < s.hi.x(); ++x, c += k.ex) {
          Window w;
          if (window_of(k, c, k.voxel_half, w) && inside_image(k, w)) view.voxel_inside.set(x, y, z);
        }
      }
  }
  return view;
}

void integrate_projective(const FusionModel& m, std::span<const int> active, FusionBuffers& buffers,
                          const ProjectiveOptions& opt) {
  const int64_t nb = m.block_count();
  const int64_t total = int64_t(active.size()) * nb;
  std::array<Kernel, kMaxSensors> kernels;
  for (size_t a = 0; a < active.size(); ++a)
    kernels[a] = make_kernel(m, active[a], &buffers.sensors[size_t(active[a])]);
  tbb::parallel_for(tbb::blocked_range<int64_t>(0, total, 8), [&](const tbb::blocked_range<int64_t>& r) {
    for (int64_t t = r.begin(); t != r.end(); ++t) {
      const size_t a = size_t(t / nb);
      const int sensor = active[a];
      integrate_block(m, kernels[a], sensor, t % nb, buffers.sensors[size_t(sensor)], opt);
    }
  });
  // Rows of all active sensors, flattened.
  std::array<int64_t, kMaxSensors + 1> row_start{};
  for (size_t a = 0; a < active.size(); ++a) row_start[a + 1] = row_start[a] + m.sensor(active[a]).height;
  const int64_t rows = row_start[active.size()];
  tbb::parallel_for(tbb::blocked_range<int64_t>(0, rows, 4), [&](const tbb::blocked_range<int64_t>& r) {
    size_t a = 0;
    for (int64_t t = r.begin(); t != r.end(); ++t) {
      while (t >= row_start[a + 1]) ++a;
      const int sensor = active[a];
      if (opt.fast_kernels)
        splat_row_fast(m, sensor, int(t - row_start[a]), buffers.sensors[size_t(sensor)]);
      else
        splat_row(m, sensor, int(t - row_start[a]), buffers.sensors[size_t(sensor)]);
    }
  });
}

}  // namespace cellguard::fusion::internal
