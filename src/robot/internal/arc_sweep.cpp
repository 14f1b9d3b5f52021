#include "robot/internal/arc_sweep.hpp"

#include <cmath>

#include "robot/internal/arc_sweep_avx2.hpp"

#include <immintrin.h>

namespace cellguard::robot_internal {

SampleMarker::SampleMarker(BitGrid& grid)
    : words_(grid.words()), wpr_(grid.words_per_row()), ny_i_(grid.geometry().ny()),
      nx_(grid.geometry().nx()), ny_(grid.geometry().ny()), nz_(grid.geometry().nz()),
      bytes_ok_(grid.word_count() < (int64_t(1) << 28)), avx2_(cpu_has_avx2()) {}

void SampleMarker::set_avx2(bool on) { avx2_ = on && cpu_has_avx2(); }

void sample_arc(const SweepMotion& m, const ArcFrame& f, double cos_lo, double sin_lo, double cos_step,
                double sin_step, double lo, double step, int n, SampleMarker& out) {
  const double F0x = f.F0.x(), F0y = f.F0.y(), F0z = f.F0.z();
  const double E1x = f.E1.x(), E1y = f.E1.y(), E1z = f.E1.z();
  if (m.prismatic) {
    out.mark_path(n, [&](int i) {
      const double t = lo + step * i;
      return std::array<double, 3>{F0x + t * E1x, F0y + t * E1y, F0z + t * E1z};
    });
    return;
  }
  out.mark_rotation(f, cos_lo, sin_lo, cos_step, sin_step, n);
}

namespace {
using v4f = float __attribute__((vector_size(16)));
using v4i = int __attribute__((vector_size(16)));
constexpr int kBranchlessLayers = 4;

// The grid cell of sample p (cell units), with the box and outside count in registers for a
// whole call: mark_rotation and mark_two_list mark each sample so (mark_two, their inline
// twin in the header, does the same operations on the marker's state).
struct CellMarker {
  uint64_t* words;
  int64_t wpr, ny;
  v4f dims;
  v4i lo, hi;
  int64_t outside = 0;
  void operator()(const v4f& p) {
    const v4f zero = {0.f, 0.f, 0.f, 0.f};
    const v4i in = (p >= zero) & (p < dims);
    if (!(in[0] & in[1] & in[2])) {
      ++outside;  // cannot happen: the sweep grid holds the robot's reach (tests check)
      return;
    }
    const v4i v = __builtin_convertvector(p, v4i);  // truncation == floor for p >= 0
    words[(int64_t(v[1]) + ny * v[2]) * wpr + (v[0] >> 6)] |= 1ull << (v[0] & 63);
    lo = lo < v ? lo : v;
    hi = hi > v ? hi : v;
  }
};
}  // namespace

// Calls mark(cos, sin) for the angles lo + i step, i = 0..n, by two interleaved recurrences
// (even and odd samples, each advancing by two steps), which halve the loop-carried latency.
// mark_rotation and mark_rotation_column share it, so their angles are bit-identical.
template <class Mark>
inline void for_each_rotation(double cos_lo, double sin_lo, double cos_step, double sin_step, int n, Mark&& mark) {
  const double cos2 = cos_step * cos_step - sin_step * sin_step, sin2 = 2.0 * sin_step * cos_step;
  double C0 = cos_lo, S0 = sin_lo;
  double C1 = C0 * cos_step - S0 * sin_step, S1 = S0 * cos_step + C0 * sin_step;
  int i = 0;
  for (; i + 1 <= n; i += 2) {
    mark(C0, S0);
    mark(C1, S1);
    const double C0n = C0 * cos2 - S0 * sin2, C1n = C1 * cos2 - S1 * sin2;
    S0 = S0 * cos2 + C0 * sin2, S1 = S1 * cos2 + C1 * sin2;
    C0 = C0n, C1 = C1n;
  }
  if (i == n) mark(C0, S0);
}

void SampleMarker::mark_rotation(const ArcFrame& f, double cos_lo, double sin_lo, double cos_step, double sin_step,
                                 int n) {
  const v4f F0 = {float(f.F0.x()), float(f.F0.y()), float(f.F0.z()), 0.f};
  const v4f E1 = {float(f.E1.x()), float(f.E1.y()), float(f.E1.z()), 0.f};
  const v4f E2 = {float(f.E2.x()), float(f.E2.y()), float(f.E2.z()), 0.f};
  CellMarker cm{words_, wpr_, ny_i_, {float(nx_), float(ny_), float(nz_), 1.f},
                {state_.lo[0], state_.lo[1], state_.lo[2], 0}, {state_.hi[0], state_.hi[1], state_.hi[2], 0}};
  auto mark = [&](double c, double s) { cm(F0 + float(c) * E1 + float(s) * E2); };
  for_each_rotation(cos_lo, sin_lo, cos_step, sin_step, n, mark);
  state_.samples += n + 1;
  state_.outside += cm.outside;
  for (int a = 0; a < 3; ++a) state_.lo[size_t(a)] = cm.lo[a], state_.hi[size_t(a)] = cm.hi[a];
  state_.last_word = -1;
}

void SampleMarker::mark_rotation_column(const ArcFrame& f, double cos_lo, double sin_lo, double cos_step,
                                        double sin_step, int n, const int* zs, int nzs) {
  if (nzs <= 0) return;
  const float F0x = float(f.F0.x()), F0y = float(f.F0.y()), E1x = float(f.E1.x()), E1y = float(f.E1.y());
  const float E2x = float(f.E2.x()), E2y = float(f.E2.y());
  const float nx = float(nx_), ny = float(ny_);
  uint64_t* const words = words_;
  const int64_t wpr = wpr_, nyi = ny_i_;
  int64_t outside = 0;
  int lx = state_.lo[0], ly = state_.lo[1], hx = state_.hi[0], hy = state_.hi[1];
  // The sample's cell (x, y), with the same single-precision expression as mark_rotation's x
  // and y lanes; false (counted) outside the sweep grid, which holds the robot's reach, so
  // that cannot happen (tests check).
  auto cell = [&](double c, double s, int& x, int& y) {
    const float fx = F0x + float(c) * E1x + float(s) * E2x, fy = F0y + float(c) * E1y + float(s) * E2y;
    if (!(fx >= 0.f && fy >= 0.f && fx < nx && fy < ny)) {
      outside += nzs;
      return false;
    }
    x = int(fx), y = int(fy);
    lx = std::min(lx, x), ly = std::min(ly, y), hx = std::max(hx, x), hy = std::max(hy, y);
    return true;
  };
  if (nzs <= kBranchlessLayers) {
    // Few layers (the common case: 2.6 on average for the Panda): every sample sets its
    // cell in every layer, without the same-cell test, whose branch mispredicts.
    std::array<int64_t, kBranchlessLayers> off;
    for (int k = 0; k < nzs; ++k) off[size_t(k)] = nyi * zs[k] * wpr;
    auto mark_all = [&](double c, double s) {
      int x, y;
      if (!cell(c, s, x, y)) return;
      const uint64_t bit = 1ull << (x & 63);
      uint64_t* const w = words + int64_t(y) * wpr + (x >> 6);
      for (int k = 0; k < nzs; ++k) w[off[size_t(k)]] |= bit;
    };
    for_each_rotation(cos_lo, sin_lo, cos_step, sin_step, n, mark_all);
  } else {
    int px = -1, py = -1;
    auto mark = [&](double c, double s) {
      int x, y;
      if (!cell(c, s, x, y) || (x == px && y == py)) return;
      px = x, py = y;
      const uint64_t bit = 1ull << (x & 63);
      for (int k = 0; k < nzs; ++k) words[(int64_t(y) + nyi * zs[k]) * wpr + (x >> 6)] |= bit;
    };
    for_each_rotation(cos_lo, sin_lo, cos_step, sin_step, n, mark);  // the same angles as mark_rotation
  }
  state_.samples += int64_t(n + 1) * nzs;
  state_.outside += outside;
  if (hx >= lx) {
    state_.lo = {lx, ly, std::min(state_.lo[2], zs[0])};
    state_.hi = {hx, hy, std::max(state_.hi[2], zs[nzs - 1])};
  }
  state_.last_word = -1;
}

void SampleMarker::mark_two_list(const TwoSamples* list, int count) {
  CellMarker cm{words_, wpr_, ny_i_, {float(nx_), float(ny_), float(nz_), 1.f},
                {state_.lo[0], state_.lo[1], state_.lo[2], 0}, {state_.hi[0], state_.hi[1], state_.hi[2], 0}};
  for (int i = 0; i < count; ++i) {
    const ArcFrame& f = *list[i].f;
    const float* c = list[i].c;
    const float* s = list[i].s;
    // mark_two's lane operations.
    const v4f F0 = {float(f.F0.x()), float(f.F0.y()), float(f.F0.z()), 0.f};
    const v4f E1 = {float(f.E1.x()), float(f.E1.y()), float(f.E1.z()), 0.f};
    const v4f E2 = {float(f.E2.x()), float(f.E2.y()), float(f.E2.z()), 0.f};
    for (int k = 0; k < 2; ++k) cm(F0 + c[k] * E1 + s[k] * E2);
  }
  state_.samples += 2 * int64_t(count);
  state_.outside += cm.outside;
  for (int a = 0; a < 3; ++a) state_.lo[size_t(a)] = cm.lo[a], state_.hi[size_t(a)] = cm.hi[a];
  state_.last_word = -1;
}

void fill_arc_angles(double cos_lo, double sin_lo, double cos_step, double sin_step, int n, float* c, float* s) {
  // Sample i goes to lane i / m of group i % m (m groups of four).
  const int m = arc_angles_size(n) / 4;
  int g = 0, lane = 0, last = 0;  // sample i: group i % m, lane i / m
  auto next = [&] {
    if (++g == m) g = 0, ++lane;
  };
  for_each_rotation(cos_lo, sin_lo, cos_step, sin_step, n, [&](double cc, double ss) {
    last = 4 * g + lane;
    c[last] = float(cc), s[last] = float(ss);
    next();
  });
  for (; lane < 4; next()) c[4 * g + lane] = c[last], s[4 * g + lane] = s[last];
}

namespace {
inline v4f splat(float v) { return v4f{v, v, v, v}; }
inline v4i splat(int v) { return v4i{v, v, v, v}; }
inline v4i vmin(v4i a, v4i b) { return a < b ? a : b; }
inline v4i vmax(v4i a, v4i b) { return a > b ? a : b; }
inline int hmin(v4i a) { return std::min(std::min(a[0], a[1]), std::min(a[2], a[3])); }
inline int hmax(v4i a) { return std::max(std::max(a[0], a[1]), std::max(a[2], a[3])); }
// Whether the whole circle F0 + cos E1 + sin E2 lies inside [0, dims) on the first `axes`
// axes with a margin of 0.01 cells (far above the float positions' rounding, < 1e-4
// cells): then every sample of it is inside the grid.
inline bool circle_inside(const ArcFrame& f, double nx, double ny, double nz, int axes) {
  const double dims[3] = {nx, ny, nz};
  bool inside = true;
  for (int k = 0; k < axes; ++k) {
    const double r = std::sqrt(f.E1[k] * f.E1[k] + f.E2[k] * f.E2[k]) + 0.01;
    inside &= f.F0[k] - r >= 0.0 && f.F0[k] + r < dims[k];
  }
  return inside;
}
inline v4f load4(const float* p) {
  v4f v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
// Sets the four cells of a group through bytes: cell x of row word w is bit x & 7 of byte
// 8 w + ((x & 63) >> 3) (little endian), so with bidx = 8 (row offset in words) + (x >> 3)
// the byte index and the bit come from vector lanes and each cell costs two extracts and
// one byte OR (instead of scalar index arithmetic, a shift and a word OR): the same bits.
inline void set_bits4(uint8_t* bytes, v4i bidx, v4i x) {
  const __m128i table = _mm_setr_epi8(1, 2, 4, 8, 16, 32, 64, -128, 1, 2, 4, 8, 16, 32, 64, -128);
  const __m128i b = _mm_shuffle_epi8(table, __m128i(x & splat(7)));  // low byte of each lane: 1 << (x & 7)
  const __m128i i = __m128i(bidx);
  bytes[uint32_t(_mm_cvtsi128_si32(i))] |= uint8_t(_mm_cvtsi128_si32(b));
  bytes[uint32_t(_mm_extract_epi32(i, 1))] |= uint8_t(_mm_extract_epi8(b, 4));
  bytes[uint32_t(_mm_extract_epi32(i, 2))] |= uint8_t(_mm_extract_epi8(b, 8));
  bytes[uint32_t(_mm_extract_epi32(i, 3))] |= uint8_t(_mm_extract_epi8(b, 12));
}
}  // namespace

// Lane k of group i is sample i + k; each coordinate is (F0 + c E1) + s E2 in float, the
// operations of mark_rotation's lanes, so the positions are bit-identical.
void SampleMarker::mark_rotation(const ArcFrame& f, const ArcAngles& angles) {
  // Locals: the byte stores may alias anything in memory, which would reload members.
  const ArcAngles a = angles;
  const bool bytes_ok = bytes_ok_;
  const v4f F0x = splat(float(f.F0.x())), F0y = splat(float(f.F0.y())), F0z = splat(float(f.F0.z()));
  const v4f E1x = splat(float(f.E1.x())), E1y = splat(float(f.E1.y())), E1z = splat(float(f.E1.z()));
  const v4f E2x = splat(float(f.E2.x())), E2y = splat(float(f.E2.y())), E2z = splat(float(f.E2.z()));
  const v4f nx = splat(float(nx_)), ny = splat(float(ny_)), nz = splat(float(nz_)), zero = splat(0.f);
  v4i lx = splat(state_.lo[0]), ly = splat(state_.lo[1]), lz = splat(state_.lo[2]);
  v4i hx = splat(state_.hi[0]), hy = splat(state_.hi[1]), hz = splat(state_.hi[2]);
  uint64_t* const words = words_;
  uint8_t* const bytes = reinterpret_cast<uint8_t*>(words_);
  const int64_t wpr = wpr_, nyw = int64_t(ny_i_) * wpr_;
  const v4i wpr8 = splat(int(8 * wpr)), nyw8 = splat(int(8 * nyw));
  int64_t outside = 0;
  const int n = a.n;
  const bool fast = circle_inside(f, nx_, ny_, nz_, 3);
  if (fast && bytes_ok && avx2_) {
    LaneBox b{state_.lo, state_.hi};
    mark_rotation_inside_avx2(f, a, bytes, int(8 * wpr), int(8 * nyw), b);
    state_.samples += n + 1;
    state_.lo = b.lo, state_.hi = b.hi;
    state_.last_word = -1;
    return;
  }
  if (fast) {
    // The whole circle lies inside the grid: no sample needs the bounds test.
    for (int i = 0; i <= n; i += 4) {
      const v4f c = load4(a.c + i), s = load4(a.s + i);
      const v4f X = (F0x + c * E1x) + s * E2x, Y = (F0y + c * E1y) + s * E2y, Z = (F0z + c * E1z) + s * E2z;
      const v4i x = __builtin_convertvector(X, v4i), y = __builtin_convertvector(Y, v4i),
                z = __builtin_convertvector(Z, v4i);
      if (bytes_ok) set_bits4(bytes, y * wpr8 + z * nyw8 + (x >> 3), x);
      else
        for (int k = 0; k < 4; ++k) words[int64_t(y[k]) * wpr + int64_t(z[k]) * nyw + (x[k] >> 6)] |= 1ull << (x[k] & 63);
      lx = vmin(lx, x), ly = vmin(ly, y), lz = vmin(lz, z);
      hx = vmax(hx, x), hy = vmax(hy, y), hz = vmax(hz, z);
    }
  }
  for (int i = fast ? n + 1 : 0; i <= n; i += 4) {
    const v4f c = load4(a.c + i), s = load4(a.s + i);
    const v4f X = (F0x + c * E1x) + s * E2x, Y = (F0y + c * E1y) + s * E2y, Z = (F0z + c * E1z) + s * E2z;
    const v4i in = (X >= zero) & (X < nx) & (Y >= zero) & (Y < ny) & (Z >= zero) & (Z < nz);
    const v4i x = __builtin_convertvector(X, v4i), y = __builtin_convertvector(Y, v4i),
              z = __builtin_convertvector(Z, v4i);  // truncation == floor for p >= 0
    if (__builtin_expect((in[0] & in[1] & in[2] & in[3]) != 0, 1)) {
      for (int k = 0; k < 4; ++k) words[int64_t(y[k]) * wpr + int64_t(z[k]) * nyw + (x[k] >> 6)] |= 1ull << (x[k] & 63);
      lx = vmin(lx, x), ly = vmin(ly, y), lz = vmin(lz, z);
      hx = vmax(hx, x), hy = vmax(hy, y), hz = vmax(hz, z);
      continue;
    }
    for (int k = 0; k < 4; ++k) {
      if (!in[k]) {
        outside += arc_lane_valid(i, k, n);  // cannot happen: the sweep grid holds the robot's reach (tests check)
        continue;
      }
      words[int64_t(y[k]) * wpr + int64_t(z[k]) * nyw + (x[k] >> 6)] |= 1ull << (x[k] & 63);
      const v4i xk = splat(x[k]), yk = splat(y[k]), zk = splat(z[k]);
      lx = vmin(lx, xk), ly = vmin(ly, yk), lz = vmin(lz, zk);
      hx = vmax(hx, xk), hy = vmax(hy, yk), hz = vmax(hz, zk);
    }
  }
  state_.samples += n + 1;
  state_.outside += outside;
  state_.lo = {hmin(lx), hmin(ly), hmin(lz)};
  state_.hi = {hmax(hx), hmax(hy), hmax(hz)};
  state_.last_word = -1;
}

void SampleMarker::mark_rotation_column(const ArcFrame& f, const ArcAngles& angles, const int* zs, int nzs) {
  const ArcAngles a = angles;  // a local (stores to the grid would reload a member)
  if (nzs <= 0) return;
  const v4f F0x = splat(float(f.F0.x())), F0y = splat(float(f.F0.y()));
  const v4f E1x = splat(float(f.E1.x())), E1y = splat(float(f.E1.y()));
  const v4f E2x = splat(float(f.E2.x())), E2y = splat(float(f.E2.y()));
  const v4f nx = splat(float(nx_)), ny = splat(float(ny_)), zero = splat(0.f);
  v4i lx = splat(state_.lo[0]), ly = splat(state_.lo[1]), hx = splat(state_.hi[0]), hy = splat(state_.hi[1]);
  uint64_t* const words = words_;
  const int64_t wpr = wpr_, nyi = ny_i_;
  int64_t outside = 0;
  const int n = a.n;
  std::array<int64_t, kBranchlessLayers> off{};
  const bool few = nzs <= kBranchlessLayers;
  if (few)
    for (int k = 0; k < nzs; ++k) off[size_t(k)] = nyi * zs[k] * wpr;
  int px = -1, py = -1;
  const bool fast = circle_inside(f, nx_, ny_, 0, 2);
  // Sets (x, y) in every listed layer: with few layers at every sample (branch-free), else
  // once per run of samples in the same cell (as the recurrence kernel).
  auto set = [&](int x, int y) {
    const uint64_t bit = 1ull << (x & 63);
    if (few) {
      uint64_t* const w = words + int64_t(y) * wpr + (x >> 6);
      for (int k = 0; k < nzs; ++k) w[off[size_t(k)]] |= bit;
      return;
    }
    if (x == px && y == py) return;
    px = x, py = y;
    for (int k = 0; k < nzs; ++k) words[(int64_t(y) + nyi * zs[k]) * wpr + (x >> 6)] |= bit;
  };
  if (fast) {
    // The whole circle lies inside the grid: no sample needs the bounds test.
    for (int i = 0; i <= n; i += 4) {
      const v4f c = load4(a.c + i), s = load4(a.s + i);
      const v4f X = (F0x + c * E1x) + s * E2x, Y = (F0y + c * E1y) + s * E2y;
      const v4i x = __builtin_convertvector(X, v4i), y = __builtin_convertvector(Y, v4i);
      for (int k = 0; k < 4; ++k) set(x[k], y[k]);
      lx = vmin(lx, x), ly = vmin(ly, y), hx = vmax(hx, x), hy = vmax(hy, y);
    }
  }
  for (int i = fast ? n + 1 : 0; i <= n; i += 4) {
    const v4f c = load4(a.c + i), s = load4(a.s + i);
    const v4f X = (F0x + c * E1x) + s * E2x, Y = (F0y + c * E1y) + s * E2y;
    const v4i in = (X >= zero) & (X < nx) & (Y >= zero) & (Y < ny);
    const v4i x = __builtin_convertvector(X, v4i), y = __builtin_convertvector(Y, v4i);
    if (__builtin_expect((in[0] & in[1] & in[2] & in[3]) != 0, 1)) {
      for (int k = 0; k < 4; ++k) set(x[k], y[k]);
      lx = vmin(lx, x), ly = vmin(ly, y), hx = vmax(hx, x), hy = vmax(hy, y);
      continue;
    }
    for (int k = 0; k < 4; ++k) {
      if (!in[k]) {
        outside += arc_lane_valid(i, k, n) ? nzs : 0;  // cannot happen (tests check)
        continue;
      }
      set(x[k], y[k]);
      const v4i xk = splat(x[k]), yk = splat(y[k]);
      lx = vmin(lx, xk), ly = vmin(ly, yk), hx = vmax(hx, xk), hy = vmax(hy, yk);
    }
  }
  state_.samples += int64_t(n + 1) * nzs;
  state_.outside += outside;
  const int lxs = hmin(lx), lys = hmin(ly), hxs = hmax(hx), hys = hmax(hy);
  if (hxs >= lxs) {
    state_.lo = {lxs, lys, std::min(state_.lo[2], zs[0])};
    state_.hi = {hxs, hys, std::max(state_.hi[2], zs[nzs - 1])};
  }
  state_.last_word = -1;
}

void SampleMarker::mark_plane(const ArcFrame& f, const ArcAngles& angles, int nzs, uint64_t* plane, PlaneBox& pb) {
  // Locals: the byte stores may alias anything in memory, which would reload members.
  const ArcAngles a = angles;
  const bool bytes_ok = bytes_ok_;
  if (nzs <= 0) return;
  const v4f F0x = splat(float(f.F0.x())), F0y = splat(float(f.F0.y()));
  const v4f E1x = splat(float(f.E1.x())), E1y = splat(float(f.E1.y()));
  const v4f E2x = splat(float(f.E2.x())), E2y = splat(float(f.E2.y()));
  const v4f nx = splat(float(nx_)), ny = splat(float(ny_)), zero = splat(0.f);
  v4i lx = splat(pb[0]), ly = splat(pb[1]), hx = splat(pb[2]), hy = splat(pb[3]);
  const int64_t wpr = wpr_;
  uint8_t* const pbytes = reinterpret_cast<uint8_t*>(plane);
  const v4i wpr8 = splat(int(8 * wpr));
  int64_t outside = 0;
  const int n = a.n;
  const bool fast = circle_inside(f, nx_, ny_, 0, 2);
  if (fast && bytes_ok && avx2_) {
    LaneBox b{{pb[0], pb[1], 0}, {pb[2], pb[3], 0}};
    mark_plane_inside_avx2(f, a, pbytes, int(8 * wpr), b);
    state_.samples += int64_t(n + 1) * nzs;
    pb = {b.lo[0], b.lo[1], b.hi[0], b.hi[1]};
    return;
  }
  if (fast) {
    // The whole circle lies inside the grid: no sample needs the bounds test.
    for (int i = 0; i <= n; i += 4) {
      const v4f c = load4(a.c + i), s = load4(a.s + i);
      const v4f X = (F0x + c * E1x) + s * E2x, Y = (F0y + c * E1y) + s * E2y;
      const v4i x = __builtin_convertvector(X, v4i), y = __builtin_convertvector(Y, v4i);
      if (bytes_ok) set_bits4(pbytes, y * wpr8 + (x >> 3), x);
      else
        for (int k = 0; k < 4; ++k) plane[int64_t(y[k]) * wpr + (x[k] >> 6)] |= 1ull << (x[k] & 63);
      lx = vmin(lx, x), ly = vmin(ly, y), hx = vmax(hx, x), hy = vmax(hy, y);
    }
  }
  for (int i = fast ? n + 1 : 0; i <= n; i += 4) {
    const v4f c = load4(a.c + i), s = load4(a.s + i);
    const v4f X = (F0x + c * E1x) + s * E2x, Y = (F0y + c * E1y) + s * E2y;
    const v4i in = (X >= zero) & (X < nx) & (Y >= zero) & (Y < ny);
    const v4i x = __builtin_convertvector(X, v4i), y = __builtin_convertvector(Y, v4i);
    for (int k = 0; k < 4; ++k) {
      if (!in[k]) {
        outside += arc_lane_valid(i, k, n) ? nzs : 0;  // cannot happen (tests check)
        continue;
      }
      plane[int64_t(y[k]) * wpr + (x[k] >> 6)] |= 1ull << (x[k] & 63);
      const v4i xk = splat(x[k]), yk = splat(y[k]);
      lx = vmin(lx, xk), ly = vmin(ly, yk), hx = vmax(hx, xk), hy = vmax(hy, yk);
    }
  }
  state_.samples += int64_t(n + 1) * nzs;
  state_.outside += outside;
  pb = {hmin(lx), hmin(ly), hmax(hx), hmax(hy)};
}

void SampleMarker::flush_plane(uint64_t* plane, PlaneBox& pb, const int* zs, int nzs) {
  if (nzs <= 0) return;
  if (pb[2] >= pb[0]) {
    const int64_t wpr = wpr_, nyw = int64_t(ny_i_) * wpr_;
    const int w0 = pb[0] >> 6, w1 = pb[2] >> 6;
    uint64_t* const words = words_;
    for (int y = pb[1]; y <= pb[3]; ++y)
      for (int w = w0; w <= w1; ++w) {
        const int64_t i = int64_t(y) * wpr + w;
        const uint64_t v = plane[i];
        if (!v) continue;
        plane[i] = 0;
        for (int k = 0; k < nzs; ++k) words[int64_t(zs[k]) * nyw + i] |= v;
      }
    state_.lo[0] = std::min(state_.lo[0], pb[0]), state_.lo[1] = std::min(state_.lo[1], pb[1]);
    state_.hi[0] = std::max(state_.hi[0], pb[2]), state_.hi[1] = std::max(state_.hi[1], pb[3]);
  }
  // As mark_rotation_column: the layers join the box once it holds any cell.
  if (state_.hi[0] >= state_.lo[0]) {
    state_.lo[2] = std::min(state_.lo[2], zs[0]);
    state_.hi[2] = std::max(state_.hi[2], zs[nzs - 1]);
  }
  pb = empty_plane_box();
  state_.last_word = -1;
}

void reference_sample_arc(const SweepMotion& m, const GridGeometry& g, const Vec3d& p, double lo, double hi, int n,
                          SampleMarker& out) {
  for (int i = 0; i <= n; ++i) {
    const double th = n ? lo + (hi - lo) * i / n : lo;
    Vec3d q = p + m.u * th;
    if (!m.prismatic) q = m.a + Eigen::AngleAxisd(th, m.u) * (p - m.a);
    const Vec3d f = (q - g.origin_m()) / g.voxel_size_m();
    out.mark(f.x(), f.y(), f.z());
  }
}

ShortcutStep make_shortcut_step(const SweepMotion& m, double delta) {
  ShortcutStep s;
  s.delta = delta;
  if (m.prismatic) return s;
  s.R = Eigen::AngleAxisd(delta, m.u).toRotationMatrix();
  for (int a = 0; a < 3; ++a) {
    s.half_fwd[a] = 0.5 * s.R.row(a).cwiseAbs().sum();
    s.half_bwd[a] = 0.5 * s.R.col(a).cwiseAbs().sum();  // rows of R^T
  }
  return s;
}

uint32_t empty_neighbours_slow(const BitGrid& grid, int x, int y, int z) {
  const GridGeometry& g = grid.geometry();
  uint32_t set = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy) {
      const int Y = y + dy, Z = z + dz;
      if (!(unsigned(Y) < unsigned(g.ny()) && unsigned(Z) < unsigned(g.nz()))) continue;
      const uint64_t* r = grid.row(Y, Z);
      const int shift = 3 * ((dy + 1) + 3 * (dz + 1));
      if (x >= 1 && x + 1 < g.nx() && ((x - 1) & 63) <= 61) {  // the three bits share a word
        set |= uint32_t((r[(x - 1) >> 6] >> ((x - 1) & 63)) & 7u) << shift;
        continue;
      }
      for (int dx = -1; dx <= 1; ++dx) {
        const int X = x + dx;
        if (unsigned(X) < unsigned(g.nx()) && ((r[X >> 6] >> (X & 63)) & 1u)) set |= 1u << (shift + dx + 1);
      }
    }
  return ~set & ((1u << 27) - 1);
}

Shortcut classify_shortcut(const SweepMotion& m, const ShortcutStep& s, double cell_m, const Vec3d& w_cells,
                           uint32_t empty27) {
  return shortcut_of(shortcut_masks(m, s, cell_m, w_cells), empty27);
}

bool reference_shortcut_holds(const SweepMotion& m, double delta, const GridGeometry& g, const BitGrid& grid, int x,
                              int y, int z, Shortcut dir) {
  if (dir == Shortcut::none) return true;
  const double c = g.voxel_size_m(), d = dir == Shortcut::forward ? delta : -delta;
  const Vec3d lo = g.min_corner_of({x, y, z});
  constexpr int kN = 9;
  constexpr double kTol = 1e-7;  // cells
  for (int k = 0; k < kN * kN * kN; ++k) {
    const Vec3d t(double(k % kN) / (kN - 1), double((k / kN) % kN) / (kN - 1), double(k / (kN * kN)) / (kN - 1));
    const Vec3d p = lo + c * t;
    const Vec3d q = m.prismatic ? Vec3d(p + m.u * d) : Vec3d(m.a + Eigen::AngleAxisd(d, m.u) * (p - m.a));
    const Vec3d f = (q - lo) / c;  // Q's own cell coordinates
    // Every cell whose closure comes within kTol of f must be set.
    int rng[3][2];
    for (int a = 0; a < 3; ++a) rng[a][0] = int(std::floor(f[a] - kTol)), rng[a][1] = int(std::floor(f[a] + kTol));
    for (int cz = rng[2][0]; cz <= rng[2][1]; ++cz)
      for (int cy = rng[1][0]; cy <= rng[1][1]; ++cy)
        for (int cx = rng[0][0]; cx <= rng[0][1]; ++cx) {
          const Vec3i v(x + cx, y + cy, z + cz);
          if (!grid.geometry().contains(v) || !grid.test(v.x(), v.y(), v.z())) return false;
        }
  }
  return true;
}

}  // namespace cellguard::robot_internal
