#pragma once
// Kernels of one sweep stage (robot-internal): sampling a point's arc into a bit grid of
// model cells, and the interior shortcut for cells of a solid set. Each has a simple
// reference twin that the tests compare against.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

#include "core/bit_grid.hpp"
#include "robot/internal/bit_ops.hpp"

namespace cellguard::robot_internal {

// The motion of one stage: rotation about (or translation along) a fixed world axis over
// [d0, d0 + width], relative to the current pose.
struct SweepMotion {
  bool prismatic = false;
  Vec3d u = Vec3d::UnitZ();  // world axis (unit)
  Vec3d a = Vec3d::Zero();   // world point on the axis
  double d0 = 0, width = 0;  // rad or m
  double step_m = 0;         // largest allowed motion of a point between two samples
};

// A point's motion in cell units: f(phi) = F0 + cos(phi) E1 + sin(phi) E2 (revolute), or
// F0 + phi E1 (prismatic). r_m: the point's distance from the axis.
struct ArcFrame {
  Vec3d F0, E1, E2;
  double r_m = 0;
};


// float(cos), float(sin) of the angles lo + i step, i = 0..n, exactly as mark_rotation's
// recurrence computes them; c and s hold arc_angles_size(n) = 4 m entries, m groups of
// four, and sample i is lane i / m of group i % m: the four lanes of a group lie a quarter
// of the arc apart, so that their cells differ and the kernels' four read-modify-writes
// of a group do not wait on each other (consecutive samples mostly share a cell). Lanes
// past the last sample repeat it (a repeated sample sets its cell again).
struct ArcAngles {
  const float* c = nullptr;
  const float* s = nullptr;
  int n = 0;
};
inline int arc_angles_size(int n) { return (n + 4) & ~3; }
// Whether lane k of the group at entry i (a multiple of 4) holds a sample (not padding).
inline bool arc_lane_valid(int i, int k, int n) { return i / 4 + k * (arc_angles_size(n) / 4) <= n; }
void fill_arc_angles(double cos_lo, double sin_lo, double cos_step, double sin_step, int n, float* c, float* s);

// Sets the bit of the model cell of each sample (consecutive samples in the same cell set
// it once) and keeps the box of the cells set and the number of samples outside the grid.
class SampleMarker {
 public:
  explicit SampleMarker(BitGrid& grid);
  // f: position in cell units from the grid origin.
  void mark(double fx, double fy, double fz) {
    State st = state_;
    st.mark(*this, fx, fy, fz);
    state_ = st;
  }
  // Marks f(i), i = 0..n, with the marker's state held in locals (the grid's words could
  // alias members, which would keep them in memory).
  template <class F>
  void mark_path(int n, F&& f) {
    State st = state_;
    for (int i = 0; i <= n; ++i) {
      const auto p = f(i);
      st.mark(*this, p[0], p[1], p[2]);
    }
    state_ = st;
  }
  // The revolute path F0 + C_i E1 + S_i E2, (C_i, S_i) = (cos, sin)(lo + i step) by a
  // double recurrence, positions in single precision 4-lane vectors (rounding below
  // 1e-4 cells for grids up to 2^12 cells a side, inside the sweep's 0.009-cell slack).
  void mark_rotation(const ArcFrame& f, double cos_lo, double sin_lo, double cos_step, double sin_step, int n);
  // The same path for the cells (x, y, zs[k]) of one grid column, for an axis exactly along
  // the grid's z (the xy path does not depend on z): the xy cell of each sample is computed
  // once and, when it differs from the previous sample's, its bit set in every listed layer
  // (up to 4 layers: set at every sample, without the branchy same-cell test).
  // f: the frame of the column's cell at zs[0]; zs ascending. Sets the same cells as
  // mark_rotation on each cell of the column.
  void mark_rotation_column(const ArcFrame& f, double cos_lo, double sin_lo, double cos_step, double sin_step, int n,
                            const int* zs, int nzs);
  // The same two kernels with the angles read from a table (ArcAngles: the recurrence's
  // float(cos), float(sin) for one step count, shared by every point of the stage with that
  // count), four samples per step in single-precision lanes with the same operations as
  // above: the same cells, box, sample and outside counts (tests compare them). Without
  // the recurrence's loop-carried latency about 1.7x faster per sample.
  void mark_rotation(const ArcFrame& f, const ArcAngles& a);
  void mark_rotation_column(const ArcFrame& f, const ArcAngles& a, const int* zs, int nzs);
  // The table column kernel through a plane, for columns with several listed layers: each
  // sample sets its xy cell once in `plane` (a zeroed layer-shaped scratch: ny rows of the
  // grid's words_per_row words), and flush_plane then ORs the plane's touched words into
  // every listed layer and zeroes them again. Columns with the same layer list may share
  // one flush. mark_plane(f, a, nzs, ...) for each column of a list, then flush_plane(..., zs,
  // nzs) set the same cells, box, sample and outside counts as mark_rotation_column(f, a,
  // zs, nzs) on each of them (tests compare them). pb: the plane's dirty box x0 y0 x1 y1
  // (start it with empty_plane_box()).
  using PlaneBox = std::array<int, 4>;
  static PlaneBox empty_plane_box() { return {INT32_MAX, INT32_MAX, INT32_MIN, INT32_MIN}; }
  void mark_plane(const ArcFrame& f, const ArcAngles& a, int nzs, uint64_t* plane, PlaneBox& pb);
  void flush_plane(uint64_t* plane, PlaneBox& pb, const int* zs, int nzs);
  // Two samples (c[k], s[k]), k = 0, 1, of the revolute path: a shortcut cell's whole
  // sampling (inline: it runs once per such cell). The same lane operations and state
  // updates as mark_rotation with n = 1 on the same angles.
  void mark_two(const ArcFrame& f, const float* c, const float* s) {
    using v4f = float __attribute__((vector_size(16)));
    using v4i = int __attribute__((vector_size(16)));
    const v4f F0 = {float(f.F0.x()), float(f.F0.y()), float(f.F0.z()), 0.f};
    const v4f E1 = {float(f.E1.x()), float(f.E1.y()), float(f.E1.z()), 0.f};
    const v4f E2 = {float(f.E2.x()), float(f.E2.y()), float(f.E2.z()), 0.f};
    const v4f dims = {float(nx_), float(ny_), float(nz_), 1.f};
    const v4f zero = {0.f, 0.f, 0.f, 0.f};
    State& st = state_;
    for (int k = 0; k < 2; ++k) {
      const v4f p = F0 + c[k] * E1 + s[k] * E2;
      const v4i in = (p >= zero) & (p < dims);
      if (!(in[0] & in[1] & in[2])) {
        ++st.outside;  // cannot happen: the sweep grid holds the robot's reach (tests check)
        continue;
      }
      const v4i v = __builtin_convertvector(p, v4i);  // truncation == floor for p >= 0
      words_[(int64_t(v[1]) + int64_t(ny_i_) * v[2]) * wpr_ + (v[0] >> 6)] |= 1ull << (v[0] & 63);
      st.lo[0] = std::min(st.lo[0], v[0]), st.lo[1] = std::min(st.lo[1], v[1]), st.lo[2] = std::min(st.lo[2], v[2]);
      st.hi[0] = std::max(st.hi[0], v[0]), st.hi[1] = std::max(st.hi[1], v[1]), st.hi[2] = std::max(st.hi[2], v[2]);
    }
    st.samples += 2;
    st.last_word = -1;
  }
  // Whether the table kernels may take their 8-lane AVX2 paths (default: where the CPU
  // has AVX2); off gives the 4-lane twins (tests compare the two).
  void set_avx2(bool on);
  bool avx2() const { return avx2_; }
  // mark_two for a list of shortcut cells, with the marker's state (box, counts) in
  // registers for the whole list: called one cell at a time, each call's box update waits
  // on the previous call's stores of it. The same cells, box and counts as mark_two on each
  // entry in turn (tests compare them).
  struct TwoSamples {
    const ArcFrame* f;
    const float* c;
    const float* s;
  };
  void mark_two_list(const TwoSamples* list, int count);
  Box box() const {
    if (state_.hi[0] < state_.lo[0]) return empty_box();
    return {state_.lo[0], state_.lo[1], state_.lo[2], state_.hi[0], state_.hi[1], state_.hi[2]};
  }
  int64_t samples() const { return state_.samples; }
  int64_t outside() const { return state_.outside; }

 private:
  struct State {
    int64_t samples = 0, outside = 0;
    int64_t last_word = -1;
    uint64_t last_bit = 0;
    std::array<int, 3> lo{INT32_MAX, INT32_MAX, INT32_MAX}, hi{INT32_MIN, INT32_MIN, INT32_MIN};
    void mark(const SampleMarker& m, double fx, double fy, double fz) {
      ++samples;
      if (!(fx >= 0.0 && fy >= 0.0 && fz >= 0.0 && fx < m.nx_ && fy < m.ny_ && fz < m.nz_)) {
        ++outside;  // cannot happen: the sweep grid holds the robot's reach (tests check)
        return;
      }
      const int x = int(fx), y = int(fy), z = int(fz);  // truncation == floor for f >= 0
      const int64_t w = (int64_t(y) + int64_t(m.ny_i_) * z) * m.wpr_ + (x >> 6);
      const uint64_t bit = 1ull << (x & 63);
      if (w == last_word && bit == last_bit) return;  // same cell as the previous sample
      last_word = w, last_bit = bit;
      m.words_[w] |= bit;
      lo[0] = std::min(lo[0], x), lo[1] = std::min(lo[1], y), lo[2] = std::min(lo[2], z);
      hi[0] = std::max(hi[0], x), hi[1] = std::max(hi[1], y), hi[2] = std::max(hi[2], z);
    }
  };
  uint64_t* words_;
  int64_t wpr_;
  int ny_i_;
  double nx_, ny_, nz_;
  bool bytes_ok_;  // byte indices of the grid fit in 31 bits (the table kernels' byte stores)
  bool avx2_;      // the table kernels' in-grid paths run 8 lanes (arc_sweep_avx2.cpp)
  State state_;
};

// The arc frame of world point p (inline: it runs once per input point), with the grid's
// origin and inverse cell size passed in (the sweep computes 1 / c once per stage: the same
// value, without a division per point).
inline ArcFrame arc_frame(const SweepMotion& m, const Vec3d& origin_m, double inv_c, const Vec3d& p) {
  ArcFrame f;
  if (m.prismatic) {
    f.F0 = (p - origin_m) * inv_c;
    f.E1 = m.u * inv_c;
    f.E2 = Vec3d::Zero();
    return f;
  }
  // R(phi) (p - a) = h u + cos(phi) w_r + sin(phi) u x w_r, w_r: the part normal to u.
  const Vec3d w = p - m.a;
  const double h = w.dot(m.u);
  const Vec3d wr = w - h * m.u;
  f.r_m = wr.norm();
  f.F0 = (m.a + h * m.u - origin_m) * inv_c;
  f.E1 = wr * inv_c;
  f.E2 = m.u.cross(wr) * inv_c;
  return f;
}
inline ArcFrame arc_frame(const SweepMotion& m, const GridGeometry& g, const Vec3d& p) {
  return arc_frame(m, g.origin_m(), 1.0 / g.voxel_size_m(), p);
}

// Number of equal steps over a range of `range` (rad or m) such that the point moves at
// most m.step_m between samples: ceil(range * r / step) (prismatic: ceil(range / step)).
inline int arc_steps(const SweepMotion& m, const ArcFrame& f, double range) {
  const double travel = m.prismatic ? range : range * f.r_m;
  return travel > 0 ? int(std::ceil(travel / m.step_m)) : 0;
}

// Samples f at lo + i * (hi - lo) / n, i = 0..n, into `out` (the rotation advances by a
// recurrence: cos/sin of lo and of the step are passed in). Consecutive samples are at
// most m.step_m apart along the path, so every path point is within step/2 of a sample.
void sample_arc(const SweepMotion& m, const ArcFrame& f, double cos_lo, double sin_lo, double cos_step,
                double sin_step, double lo, double step, int n, SampleMarker& out);
// Reference twin: each sample from its own rotation matrix (Eigen::AngleAxis) applied to p.
void reference_sample_arc(const SweepMotion& m, const GridGeometry& g, const Vec3d& p_world, double lo,
                          double hi, int n, SampleMarker& out);

// Interior shortcut. Let A be a solid set of closed model cells and Q a cell of A. If the
// motion by delta (> 0 forwards, < 0 backwards) carries Q into the interior of A, then for
// every angle theta of the stage with theta - delta also in the stage's range, the image
// of Q at theta lies in the interior of the swept set, so it is no part of the swept
// set's boundary. Q then needs sampling only over [d0, d0 + delta] (forwards) or
// [d0 + width - |delta|, d0 + width] (backwards); the boundary of the swept set stays
// covered, and the cavity fill recovers the rest. Test used: the bounding box of the
// moved cube (8 corners through R(delta), exact up to rounding, margin 1e-6 cells) is
// inside the open 3x3x3 block around Q and disjoint from every empty neighbour's closed
// cell.
struct ShortcutStep {
  double delta = 0;             // rad (revolute) or m (prismatic), > 0
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // rotation by +delta (identity if prismatic)
  Vec3d half_fwd = Vec3d::Constant(0.5), half_bwd = Vec3d::Constant(0.5);  // box half-extent of the moved cube, cells
};
ShortcutStep make_shortcut_step(const SweepMotion& m, double delta);

// Bit (ox+1) + 3 (oy+1) + 9 (oz+1) set for each empty cell of the 3x3x3 block around
// (x, y, z) (cells outside the grid count as empty).
uint32_t empty_neighbours_slow(const BitGrid& grid, int x, int y, int z);
inline uint32_t empty_neighbours(const BitGrid& grid, int x, int y, int z) {
  const GridGeometry& g = grid.geometry();
  // Inside the grid: nine loads with the three bits of each row in one word, else nine
  // pairs of words (x - 1 and x + 1 on both sides of a word boundary).
  if (!(x >= 1 && x + 1 < g.nx() && y >= 1 && y + 1 < g.ny() && z >= 1 && z + 1 < g.nz()))
    return empty_neighbours_slow(grid, x, y, z);
  const int64_t wpr = grid.words_per_row(), ys = wpr, zs = wpr * g.ny();
  const uint64_t* r = grid.row(y, z) + ((x - 1) >> 6);
  const int sh = (x - 1) & 63;
  uint32_t set = 0;
  if (sh <= 61) {
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        set |= uint32_t((r[dz * zs + dy * ys] >> sh) & 7u) << (3 * ((dy + 1) + 3 * (dz + 1)));
  } else {
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy) {
        const uint64_t* w = r + dz * zs + dy * ys;
        set |= uint32_t(((w[0] >> sh) | (w[1] << (64 - sh))) & 7u) << (3 * ((dy + 1) + 3 * (dz + 1)));
      }
  }
  return ~set & ((1u << 27) - 1);
}

// The shortcut level j = max(1, ceil(log2(ratio))) for ratio > 1 (finite), from the bits
// of the double, as frexp gives it (reference twin in the tests) (ratio = 1.f 2^(E - 1023): a power of two when f = 0).
inline int shortcut_level(double ratio) {
  const uint64_t b = std::bit_cast<uint64_t>(ratio);
  const int e = int(b >> 52) & 0x7ff;
  const bool pow2 = (b & ((uint64_t(1) << 52) - 1)) == 0;
  return std::max(1, pow2 ? e - 1023 : e - 1022);
}

enum class Shortcut { none, forward, backward };
// The classification in two parts: the moved cube's separation masks for both directions
// (arithmetic only: bit 2a: the moved cube lies above the cell's lower face on axis a, bit
// 2a+1: below its upper face; -1: it leaves the 3x3x3 block), then the test against the
// empty neighbours. classify_shortcut = shortcut_of(shortcut_masks(...), empty27).
struct ShortcutMasks {
  int forward = -1, backward = -1;
};
// The separation mask of the moved cube (box of half-extent `half` around the cell centre
// moved by disp), or -1 when it leaves the open 3x3x3 block.
inline int moved_cube_mask(const Vec3d& disp, const Vec3d& half) {
  constexpr double kMargin = 1e-6;  // cells
  int mask = 0;
  bool inside = true;
  for (int a = 0; a < 3; ++a) {
    const double lo = 0.5 + disp[a] - half[a], hi = 0.5 + disp[a] + half[a];
    inside &= (lo > -1.0 + kMargin) & (hi < 2.0 - kMargin);  // branch-free
    mask |= int(lo > kMargin) << (2 * a);
    mask |= int(hi < 1.0 - kMargin) << (2 * a + 1);
  }
  return inside ? mask : -1;
}

inline ShortcutMasks shortcut_masks(const SweepMotion& m, const ShortcutStep& s, double cell_m, const Vec3d& w_cells) {
  if (m.prismatic) {
    const Vec3d d = m.u * (s.delta / cell_m);
    return {moved_cube_mask(d, s.half_fwd), moved_cube_mask(-d, s.half_bwd)};
  }
  return {moved_cube_mask(s.R * w_cells - w_cells, s.half_fwd),
          moved_cube_mask(s.R.transpose() * w_cells - w_cells, s.half_bwd)};
}

// Whether, for a revolute motion about an axis exactly along the grid's z (u = (0, 0, +-1)),
// shortcut_masks(m, s, c, w) does not depend on w.z: the rotation's z row and column are
// exactly (0, 0, 1), so the moved cube's z range is exactly the cell's ([0, 1], neither
// side separated, inside the block) and x, y get w.z times an exact zero. Then every cell of
// a grid column has the masks of any other (and the same lever arm, so the same level).
inline bool column_masks_z_free(const SweepMotion& m, const ShortcutStep& s) {
  return !m.prismatic && m.u.x() == 0.0 && m.u.y() == 0.0 && std::abs(m.u.z()) == 1.0 && s.R(2, 2) == 1.0 &&
         s.R(2, 0) == 0.0 && s.R(2, 1) == 0.0 && s.R(0, 2) == 0.0 && s.R(1, 2) == 0.0;
}

// For each 6-bit mask of separated sides, the block offsets whose closed cell the moved
// cube may still touch.
constexpr std::array<uint32_t, 64> make_shortcut_blocked() {
  std::array<uint32_t, 64> blocked{};
  for (int mask = 0; mask < 64; ++mask)
    for (int o = 0; o < 27; ++o) {
      const int off[3] = {o % 3 - 1, (o / 3) % 3 - 1, o / 9 - 1};
      bool separated = false;
      for (int a = 0; a < 3; ++a)
        separated |= (off[a] == -1 && (mask >> (2 * a) & 1)) || (off[a] == 1 && (mask >> (2 * a + 1) & 1));
      if (!separated) blocked[size_t(mask)] |= 1u << o;
    }
  return blocked;
}
inline constexpr std::array<uint32_t, 64> kShortcutBlocked = make_shortcut_blocked();
// Branch-free: forward if its moved cube stays inside, else backward if that one does.
inline Shortcut shortcut_of(const ShortcutMasks& k, uint32_t empty27) {
  const bool fwd = (k.forward >= 0) & ((empty27 & kShortcutBlocked[size_t(k.forward & 63)]) == 0);
  const bool bwd = (k.backward >= 0) & ((empty27 & kShortcutBlocked[size_t(k.backward & 63)]) == 0);
  return fwd ? Shortcut::forward : bwd ? Shortcut::backward : Shortcut::none;
}
// w_cells: the cell centre minus the axis point, in cells.
Shortcut classify_shortcut(const SweepMotion& m, const ShortcutStep& s, double cell_m, const Vec3d& w_cells,
                           uint32_t empty27);
// Reference twin: 9^3 points of the cube (corners, edges, faces, inside) moved by exact
// rotations; each must lie at least 1e-7 cells inside the union of the set cells of the
// block. Returns whether `dir` (forward/backward) holds.
bool reference_shortcut_holds(const SweepMotion& m, double delta, const GridGeometry& g, const BitGrid& grid,
                              int x, int y, int z, Shortcut dir);

}  // namespace cellguard::robot_internal
