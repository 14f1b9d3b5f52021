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
#include "fusion/internal/projective_kernel.hpp"

namespace cellguard::fusion::internal {
namespace {

using namespace projective;  // Kernel, Window, BlockSpan and the per-voxel rule's pieces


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
    k.level_width32[size_t(l)] = int32_t(s.pyramid.width[size_t(l)]);
    k.level_offset32[size_t(l)] = int32_t(s.pyramid.offset[size_t(l)]);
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


BlockSpan block_span(const FusionModel& m, int64_t b) {
  const int B = m.block_voxels();
  const Vec3i lo = m.block_coords(b) * B;
  return {lo, (lo.array() + B).min(m.grid().dims().array())};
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


// The fast per-voxel pass: rows of voxels, the voxels outside the image (static) skipped,
// the projection of the others written over arrays so that it vectorises. Per voxel the
// same operations as window_of / voxel_free in the same order: the same bits.
template <bool kShareRule>
void per_voxel_block_fast(const GridGeometry& g, const Kernel& k, const BitGrid& inside, const BlockSpan& s,
                          int8_t free_units, int8_t* ev) {
  constexpr int kMax = 64;  // block_voxels <= 64 (FusionModel)
  alignas(32) float wi0[kMax], wi1[kMax], wj0[kMax], wj1[kMax], zfar[kMax];
  const int n = s.hi.x() - s.lo.x();
  for (int z = s.lo.z(); z < s.hi.z(); ++z)
    for (int y = s.lo.y(); y < s.hi.y(); ++y) {
      int8_t* row = ev + g.index(s.lo.x(), y, z);
      const uint64_t bits = row_inside_bits(inside, s, y, z);
      if (!bits) {
        std::memset(row, 0, size_t(n));
        continue;
      }
      const int len = 64 - std::countl_zero(bits);  // voxels [0, len) need their centre
      row_windows(k, row_start(k, s.lo.x(), y, z), len, wi0, wi1, wj0, wj1, zfar);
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
  else if (opt.avx2 && cpu_has_avx2())
    (k.share_rule ? per_voxel_block_avx2<true> : per_voxel_block_avx2<false>)(g, k, sm.projective.voxel_inside,
                                                                            span, free_units, ev);
  else
    (k.share_rule ? per_voxel_block_fast<true> : per_voxel_block_fast<false>)(g, k, sm.projective.voxel_inside,
                                                                            span, free_units, ev);
  state = uint8_t(BlockState::mixed);
}

void splat_row(const FusionModel& m, int sensor, int v, SensorBuffers& buf) {
  const SplatRow row(m, sensor, v, buf);
  for (int u = 0; u < row.s.width; ++u) {
    const float d = row.depth[u];
    if (!(d > 0.0f)) continue;
    const Vec3f r = row.row_base + row.du * (float(u) - row.s.cx);
    const float b = row.s.band(d);
    // Samples along [d - b, d + b] at most one voxel apart (a voxel the band only clips
    // at a corner may be missed; the ray-cast reference marks it).
    const float len = 2.0f * b * ray_norm(r);
    const int n = int(len) + 2;
    const float dz = 2.0f * b / float(n - 1);
    for (int i = 0; i < n; ++i) row.mark_sample(r, d - b, dz, i);
  }
}

// The same samples, the per-pixel set-up over arrays first (splat_setup), then the samples
// one pixel at a time. Same floats as splat_row: tests/fusion/fusion_fast_kernels_test.cpp.
void splat_row_fast(const FusionModel& m, int sensor, int v, SensorBuffers& buf) {
  const SplatRow row(m, sensor, v, buf);
  SplatChunk c;
  for (int u0 = 0; u0 < row.s.width; u0 += SplatChunk::kPixels) {
    splat_setup(row, u0, c);
    for (int k = 0; k < c.pixels; ++k) {
      const Vec3f r(c.rx[k], c.ry[k], c.rz[k]);
      for (int i = 0; i < c.count[k]; ++i) row.mark_sample(r, c.t0[k], c.dz[k], i);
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
  // The AVX2 splat computes voxel indices in 32-bit lanes.
  const bool use_avx2 = opt.fast_kernels && opt.avx2 && cpu_has_avx2() && m.grid().voxel_count() < (int64_t(1) << 31);
  tbb::parallel_for(tbb::blocked_range<int64_t>(0, rows, 4), [&](const tbb::blocked_range<int64_t>& r) {
    size_t a = 0;
    for (int64_t t = r.begin(); t != r.end(); ++t) {
      while (t >= row_start[a + 1]) ++a;
      const int sensor = active[a];
      if (use_avx2)
        splat_row_avx2(m, sensor, int(t - row_start[a]), buffers.sensors[size_t(sensor)]);
      else if (opt.fast_kernels)
        splat_row_fast(m, sensor, int(t - row_start[a]), buffers.sensors[size_t(sensor)]);
      else
        splat_row(m, sensor, int(t - row_start[a]), buffers.sensors[size_t(sensor)]);
    }
  });
}

}  // namespace cellguard::fusion::internal
