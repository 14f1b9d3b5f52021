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
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <array>
#include <atomic>
#include <cmath>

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
  Vec3f c000;         // camera-frame centre of voxel (0,0,0)
  Vec3f ex, ey, ez;   // camera-frame step per voxel along world x, y, z
};

Kernel make_kernel(const FusionModel& m, int sensor, const SensorBuffers& buf) {
  const SensorFusionModel& s = m.sensor(sensor);
  Kernel k;
  k.R = s.R_sensor_world;
  k.t = s.t_sensor_world;
  k.fx = s.fx, k.fy = s.fy, k.cx = s.cx, k.cy = s.cy;
  k.W = s.width, k.H = s.height;
  k.voxel_half = s.voxel_half_extent;
  k.free_pyr = {&s.pyramid, buf.free_limit.data()};
  k.occ_pyr = {&s.pyramid, buf.occ_limit.data()};
  if (!buf.returns_sat.empty()) {
    k.share_rule = true;
    k.min_share = float(m.config().free_min_return_share);
    k.free_returns_pyr = {&s.pyramid, buf.free_limit_returns.data()};
    k.returns_sat = buf.returns_sat.data();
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

struct BlockSpan {
  Vec3i lo, hi;
};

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

void per_voxel_block(const GridGeometry& g, const Kernel& k, const BlockSpan& s, int8_t free_units, int8_t* ev) {
  for (int z = s.lo.z(); z < s.hi.z(); ++z)
    for (int y = s.lo.y(); y < s.hi.y(); ++y) {
      int8_t* row = ev + g.index(0, y, z);
      Vec3f c = k.c000 + k.ex * float(s.lo.x()) + k.ey * float(y) + k.ez * float(z);
      for (int x = s.lo.x(); x < s.hi.x(); ++x, c += k.ex) row[x] = voxel_free(k, c) ? free_units : int8_t(0);
    }
}

void integrate_block(const FusionModel& m, const Kernel& k, int sensor, int64_t b, SensorBuffers& buf,
                     const ProjectiveOptions& opt) {
  const GridGeometry& g = m.grid();
  const int8_t free_units = m.sensor(sensor).free_units;
  const Vec3f c = k.R * m.block_center_world(b) + k.t;
  const Vec3f h = k.R.cwiseAbs() * m.block_half_extent_world(b);
  const BlockClass cls = opt.block_shortcuts ? classify_block(k, c, h) : BlockClass::mixed;
  uint8_t& state = buf.block_state[size_t(b)];
  const BlockSpan span = block_span(m, b);
  int8_t* ev = buf.evidence.data();
  if (cls == BlockClass::unknown || cls == BlockClass::free) {
    const auto want = cls == BlockClass::free ? BlockState::free : BlockState::unknown;
    if (state != uint8_t(want)) fill_block(g, span, cls == BlockClass::free ? free_units : int8_t(0), ev);
    state = uint8_t(want);
    return;
  }
  per_voxel_block(g, k, span, free_units, ev);
  state = uint8_t(BlockState::mixed);
}

// Marks the voxels along pixel row v's hit bands occupied. Rows of one sensor run in
// parallel and may store the same value into one voxel: relaxed atomic stores.
void splat_row(const FusionModel& m, int sensor, int v, SensorBuffers& buf) {
  const SensorFusionModel& s = m.sensor(sensor);
  const GridGeometry& g = m.grid();
  const float inv_vs = float(1.0 / g.voxel_size_m());
  const Vec3f eye_g = (s.eye_world_m - g.origin_m().cast<float>()) * inv_vs;
  const Eigen::Matrix3f Rg = s.R_world_sensor * inv_vs;  // sensor ray -> grid units
  const Vec3f row_base = Rg.col(1) * ((float(v) - s.cy) / s.fy) + Rg.col(2);
  const Vec3f du = Rg.col(0) / s.fx;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const int shift = m.block_shift();
  const int64_t bdx = m.block_dims().x(), bdy = m.block_dims().y();
  const float* depth = buf.depth_m.data() + int64_t(v) * s.width;
  int8_t* ev = buf.evidence.data();
  uint8_t* states = buf.block_state.data();
  const int8_t occ = s.occupied_units;
  for (int u = 0; u < s.width; ++u) {
    const float d = depth[u];
    if (!(d > 0.0f)) continue;
    const Vec3f r = row_base + du * (float(u) - s.cx);  // grid units per metre of depth
    const float b = s.band(d);
    // Samples along [d - b, d + b] at most one voxel apart (a voxel the band only clips
    // at a corner may be missed; the ray-cast reference marks it).
    const float len = 2.0f * b * r.norm();
    const int n = int(len) + 2;
    const float dz = 2.0f * b / float(n - 1);
    for (int i = 0; i < n; ++i) {
      const Vec3f p = eye_g + r * (d - b + dz * float(i));
      const int x = int(std::floor(p.x())), y = int(std::floor(p.y())), z = int(std::floor(p.z()));
      if (unsigned(x) >= unsigned(nx) || unsigned(y) >= unsigned(ny) || unsigned(z) >= unsigned(nz)) continue;
      std::atomic_ref<int8_t>(ev[g.index(x, y, z)]).store(occ, std::memory_order_relaxed);
      const int64_t blk = (x >> shift) + bdx * ((y >> shift) + bdy * (z >> shift));
      std::atomic_ref<uint8_t>(states[blk]).store(uint8_t(BlockState::mixed), std::memory_order_relaxed);
    }
  }
}

}  // namespace

void integrate_projective(const FusionModel& m, std::span<const int> active, FusionBuffers& buffers,
                          const ProjectiveOptions& opt) {
  const int64_t nb = m.block_count();
  const int64_t total = int64_t(active.size()) * nb;
  std::array<Kernel, kMaxSensors> kernels;
  for (size_t a = 0; a < active.size(); ++a)
    kernels[a] = make_kernel(m, active[a], buffers.sensors[size_t(active[a])]);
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
      splat_row(m, sensor, int(t - row_start[a]), buffers.sensors[size_t(sensor)]);
    }
  });
}

}  // namespace cellguard::fusion::internal
