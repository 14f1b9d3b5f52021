#include "robot/internal/bit_ops.hpp"

#include <algorithm>
#include <cassert>
#include <vector>

namespace cellguard::robot_internal {

namespace {
constexpr int kMaxRowWords = 512;  // rows up to 32768 voxels
}  // namespace

void unite(Box& b, const Box& o) {
  if (is_empty(o)) return;
  grow(b, o[0], o[1], o[2]);
  grow(b, o[3], o[4], o[5]);
}

Box expand(const Box& b, int n, const GridGeometry& g) {
  if (is_empty(b)) return b;
  return {std::max(b[0] - n, 0), std::max(b[1] - n, 0), std::max(b[2] - n, 0),
          std::min(b[3] + n, g.nx() - 1), std::min(b[4] + n, g.ny() - 1), std::min(b[5] + n, g.nz() - 1)};
}

void clear_box(BitGrid& grid, const Box& b) {
  if (is_empty(b)) return;
  const int w0 = b[0] >> 6, w1 = b[3] >> 6;
  // Rows of the sweep grids are a few words: plain stores (a memset call per row costs more).
  for (int z = b[2]; z <= b[5]; ++z)
    for (int y = b[1]; y <= b[4]; ++y) {
      uint64_t* r = grid.row(y, z) + w0;
      switch (w1 - w0) {  // (a loop here would be turned back into a memset call)
        case 3: r[3] = 0; [[fallthrough]];
        case 2: r[2] = 0; [[fallthrough]];
        case 1: r[1] = 0; [[fallthrough]];
        case 0: r[0] = 0; break;
        default: std::fill(r, r + (w1 - w0) + 1, 0ull);
      }
    }
}

Box dilate26_or(const BitGrid& src, const Box& sb, BitGrid& tmp, BitGrid& dst) {
  if (is_empty(sb)) return sb;
  const GridGeometry& g = src.geometry();
  const Box ob = expand(sb, 1, g);
  const int w0 = ob[0] >> 6, w1 = ob[3] >> 6, wpr = src.words_per_row(), n = w1 - w0 + 1;
  assert(n <= kMaxRowWords);
  // Separable: along x (src rows of sb into tmp), then along y in place in tmp (rows of
  // ob's y range, sb's z range), then along z into dst (rows of ob).
  for (int z = sb[2]; z <= sb[5]; ++z)
    for (int y = sb[1]; y <= sb[4]; ++y) {
      const uint64_t* s = src.row(y, z);
      uint64_t* t = tmp.row(y, z);
      for (int w = w0; w <= w1; ++w) {
        const uint64_t a = s[w];
        const uint64_t lo = w > 0 ? s[w - 1] : 0, hi = w + 1 < wpr ? s[w + 1] : 0;
        t[w] = (a | (a << 1) | (lo >> 63) | (a >> 1) | (hi << 63)) & tmp.row_word_mask(w);
      }
    }
  uint64_t prev[kMaxRowWords], cur[kMaxRowWords];
  for (int z = sb[2]; z <= sb[5]; ++z) {
    // prev: the x-dilated row y - 1 before this pass (zero below sb), cur: row y.
    for (int i = 0; i < n; ++i) prev[i] = 0;
    for (int i = 0; i < n; ++i) cur[i] = ob[1] >= sb[1] ? tmp.row(ob[1], z)[w0 + i] : 0;
    for (int y = ob[1]; y <= ob[4]; ++y) {
      uint64_t* t = tmp.row(y, z) + w0;
      const uint64_t* next = y + 1 <= sb[4] ? tmp.row(y + 1, z) + w0 : nullptr;
      for (int i = 0; i < n; ++i) {
        const uint64_t nx = next ? next[i] : 0;
        t[i] = prev[i] | cur[i] | nx;
        prev[i] = cur[i], cur[i] = nx;
      }
    }
  }
  for (int z = ob[2]; z <= ob[5]; ++z)
    for (int y = ob[1]; y <= ob[4]; ++y) {
      uint64_t* d = dst.row(y, z) + w0;
      for (int dz = -1; dz <= 1; ++dz) {
        const int Z = z + dz;
        if (Z < sb[2] || Z > sb[5]) continue;
        const uint64_t* t = tmp.row(y, Z) + w0;
        for (int i = 0; i < n; ++i) d[i] |= t[i];
      }
    }
  Box tb = sb;
  tb[0] = ob[0], tb[3] = ob[3], tb[1] = ob[1], tb[4] = ob[4];
  clear_box(tmp, tb);
  return ob;
}

void reference_dilate26_or(const BitGrid& src, BitGrid& dst) {
  const GridGeometry& g = src.geometry();
  src.for_each_set([&](int x, int y, int z) {
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (g.contains(x + dx, y + dy, z + dz)) dst.set(x + dx, y + dy, z + dz);
  });
}

namespace {

// Keeps the even bits of v, packed into the low 32 bits.
uint64_t compact_even(uint64_t v) {
  v &= 0x5555555555555555ull;
  v = (v | (v >> 1)) & 0x3333333333333333ull;
  v = (v | (v >> 2)) & 0x0F0F0F0F0F0F0F0Full;
  v = (v | (v >> 4)) & 0x00FF00FF00FF00FFull;
  v = (v | (v >> 8)) & 0x0000FFFF0000FFFFull;
  v = (v | (v >> 16)) & 0x00000000FFFFFFFFull;
  return v;
}

}  // namespace

Box coarsen_or(const BitGrid& fine, const Box& fb, BitGrid& coarse) {
  if (is_empty(fb)) return fb;
  const Box cb = {fb[0] / 2, fb[1] / 2, fb[2] / 2, fb[3] / 2, fb[4] / 2, fb[5] / 2};
  const int fw = fine.words_per_row();
  const int w0 = cb[0] >> 6, w1 = cb[3] >> 6;
  for (int z = cb[2]; z <= cb[5]; ++z)
    for (int y = cb[1]; y <= cb[4]; ++y) {
      uint64_t* c = coarse.row(y, z);
      for (int w = w0; w <= w1; ++w) {
        uint64_t lo = 0, hi = 0;
        for (int k = 0; k < 4; ++k) {
          const uint64_t* f = fine.row(2 * y + (k & 1), 2 * z + (k >> 1));
          lo |= f[2 * w];
          if (2 * w + 1 < fw) hi |= f[2 * w + 1];
        }
        c[w] |= compact_even(lo | (lo >> 1)) | (compact_even(hi | (hi >> 1)) << 32);
      }
    }
  return cb;
}

void reference_coarsen_or(const BitGrid& fine, BitGrid& coarse) {
  fine.for_each_set([&](int x, int y, int z) { coarse.set(x / 2, y / 2, z / 2); });
}

void or_shifted(const BitGrid& src, const Box& b, const Vec3i& off, BitGrid& dst) {
  if (is_empty(b)) return;
  const GridGeometry& dg = dst.geometry();
  const int w0 = b[0] >> 6, w1 = b[3] >> 6, dw = dst.words_per_row();
  // Source bit 64 w + k lands on destination bit 64 (w + q) + k + s: word w + q (shifted
  // up by s) and, for k + s >= 64, word w + q + 1.
  const int q = off.x() >> 6, s = off.x() & 63;  // floor division (arithmetic shift)
  for (int z = b[2]; z <= b[5]; ++z) {
    if (!(unsigned(z + off.z()) < unsigned(dg.nz()))) continue;
    for (int y = b[1]; y <= b[4]; ++y) {
      if (!(unsigned(y + off.y()) < unsigned(dg.ny()))) continue;
      const uint64_t* r = src.row(y, z);
      uint64_t* d = dst.row(y + off.y(), z + off.z());
      for (int w = w0; w <= w1; ++w) {
        const uint64_t bits = r[w];
        if (!bits) continue;
        const int lo = w + q, hi = lo + 1;
        if (unsigned(lo) < unsigned(dw)) d[lo] |= (bits << s) & dst.row_word_mask(lo);
        if (s && unsigned(hi) < unsigned(dw)) d[hi] |= (bits >> (64 - s)) & dst.row_word_mask(hi);
      }
    }
  }
}

void reference_or_shifted(const BitGrid& src, const Box& b, const Vec3i& off, BitGrid& dst) {
  if (is_empty(b)) return;
  const GridGeometry& og = dst.geometry();
  for (int z = b[2]; z <= b[5]; ++z) {
    if (!(unsigned(z + off.z()) < unsigned(og.nz()))) continue;
    for (int y = b[1]; y <= b[4]; ++y) {
      if (!(unsigned(y + off.y()) < unsigned(og.ny()))) continue;
      const uint64_t* r = src.row(y, z);
      for (int w = b[0] >> 6; w <= b[3] >> 6; ++w) {
        uint64_t bits = r[w];
        while (bits) {
          const int x = w * 64 + std::countr_zero(bits) + off.x();
          bits &= bits - 1;
          if (unsigned(x) < unsigned(og.nx())) dst.set(x, y + off.y(), z + off.z());
        }
      }
    }
  }
}

uint64_t reverse_bits(uint64_t v) {
  v = ((v >> 1) & 0x5555555555555555ull) | ((v & 0x5555555555555555ull) << 1);
  v = ((v >> 2) & 0x3333333333333333ull) | ((v & 0x3333333333333333ull) << 2);
  v = ((v >> 4) & 0x0F0F0F0F0F0F0F0Full) | ((v & 0x0F0F0F0F0F0F0F0Full) << 4);
  return __builtin_bswap64(v);  // the byte order
}

namespace {

// Propagates o towards higher bits through runs of free bits f: one multi-word add
// carries every seed through its run (seeds within a run are restored by the OR).
void spread_up(uint64_t* o, const uint64_t* f, int n) {
  unsigned carry = 0;
  for (int w = 0; w < n; ++w) {
    const uint64_t s = o[w] & f[w];
    uint64_t sum;
    unsigned c1 = __builtin_add_overflow(f[w], s, &sum);
    unsigned c2 = __builtin_add_overflow(sum, uint64_t(carry), &sum);
    carry = c1 | c2;
    o[w] |= (((sum ^ f[w]) & f[w]) | s);
  }
}

// Both directions along x over n words; returns whether o changed.
bool spread_row(uint64_t* o, const uint64_t* f, int n) {
  assert(n <= kMaxRowWords);
  const int w0 = 0, w1 = n - 1;
  uint64_t before[kMaxRowWords], ro[kMaxRowWords], rf[kMaxRowWords];
  // Nothing to spread when no free bit is a seed or every free bit is one already.
  uint64_t seeds = 0, missing = 0;
  for (int i = 0; i < n; ++i) seeds |= o[w0 + i] & f[w0 + i], missing |= f[w0 + i] & ~o[w0 + i];
  if (!seeds || !missing) return false;
  for (int i = 0; i < n; ++i) before[i] = o[w0 + i];
  spread_up(o + w0, f + w0, n);
  missing = 0;
  for (int i = 0; i < n; ++i) missing |= f[w0 + i] & ~o[w0 + i];
  if (!missing) return true;  // the upward spread reached every free bit (it changed o: a seed had a free bit above)
  for (int i = 0; i < n; ++i) {
    ro[i] = reverse_bits(o[w1 - i]);
    rf[i] = reverse_bits(f[w1 - i]);
  }
  spread_up(ro, rf, n);
  bool changed = false;
  for (int i = 0; i < n; ++i) {
    o[w1 - i] = reverse_bits(ro[i]);
    changed |= o[w1 - i] != before[n - 1 - i];
  }
  return changed;
}

}  // namespace

void fill_cavities(BitGrid& grid, const Box& b, BitGrid& outside) {
  if (is_empty(b)) return;
  const int w0 = b[0] >> 6, w1 = b[3] >> 6, n = w1 - w0 + 1;
  assert(n <= kMaxRowWords);
  // Free mask of a row: unset voxels within b's x range.
  uint64_t xmask[kMaxRowWords];
  for (int w = w0; w <= w1; ++w) {
    const int lo = std::max(b[0] - w * 64, 0), hi = std::min(b[3] - w * 64, 63);
    xmask[w - w0] = (hi == 63 ? ~0ull : ((1ull << (hi + 1)) - 1)) & ~((1ull << lo) - 1);
  }
  uint64_t f[kMaxRowWords];
  auto free_row = [&](int y, int z) {
    const uint64_t* r = grid.row(y, z);
    for (int i = 0; i < n; ++i) f[i] = ~r[w0 + i] & xmask[i];
  };
  clear_box(outside, b);
  // Seeds: the free voxels on b's border faces.
  for (int z = b[2]; z <= b[5]; ++z)
    for (int y = b[1]; y <= b[4]; ++y) {
      free_row(y, z);
      uint64_t* o = outside.row(y, z) + w0;
      const bool face = z == b[2] || z == b[5] || y == b[1] || y == b[4];
      for (int i = 0; i < n; ++i) o[i] = face ? f[i] : 0;
      if (!face) {
        const int xs[2] = {b[0], b[3]};
        for (int x : xs)
          if (!grid.test(x, y, z)) outside.set(x, y, z);
      }
    }
  // Alternate forward and backward passes until one changes nothing. A row spread along
  // x stays closed until it gains a seed (the free mask is fixed), so after the first pass
  // only rows that gained one are spread again. After a pass every row holds what its
  // predecessors in that pass's direction give it (they do not change later in the pass),
  // so when the next pass changes nothing the set is closed in all six directions: the
  // least fixed point above the seeds, the same as a pass more would give.
  for (int pass_no = 0;; ++pass_no) {
    const bool first = pass_no == 0;
    bool changed = false;
    {
      const int pass = pass_no & 1;
      const int dir = pass == 0 ? 1 : -1;
      const int zs = pass == 0 ? b[2] : b[5], ze = pass == 0 ? b[5] + 1 : b[2] - 1;
      const int ys = pass == 0 ? b[1] : b[4], ye = pass == 0 ? b[4] + 1 : b[1] - 1;
      for (int z = zs; z != ze; z += dir)
        for (int y = ys; y != ye; y += dir) {
          free_row(y, z);
          uint64_t* o = outside.row(y, z) + w0;
          const int yp = y - dir, zp = z - dir;
          const uint64_t* oy = (yp >= b[1] && yp <= b[4]) ? outside.row(yp, z) + w0 : nullptr;
          const uint64_t* oz = (zp >= b[2] && zp <= b[5]) ? outside.row(y, zp) + w0 : nullptr;
          bool row_changed = false;
          for (int i = 0; i < n; ++i) {
            const uint64_t add = ((oy ? oy[i] : 0) | (oz ? oz[i] : 0)) & f[i] & ~o[i];
            if (add) o[i] |= add, row_changed = true;
          }
          // Spread along x (also after seeds from the other direction of the last pass).
          if (first || row_changed) row_changed |= spread_row(o, f, n);
          changed |= row_changed;
        }
    }
    if (pass_no > 0 && !changed) break;
  }
  // What is free but not outside is enclosed.
  for (int z = b[2]; z <= b[5]; ++z)
    for (int y = b[1]; y <= b[4]; ++y) {
      free_row(y, z);
      uint64_t* r = grid.row(y, z);
      const uint64_t* o = outside.row(y, z);
      for (int i = 0; i < n; ++i) r[w0 + i] |= f[i] & ~o[w0 + i];
    }
}

void reference_fill_cavities(BitGrid& grid, const Box& b) {
  const int nx = b[3] - b[0] + 1, ny = b[4] - b[1] + 1, nz = b[5] - b[2] + 1;
  std::vector<char> out(size_t(nx) * ny * nz, 0);
  auto id = [&](int x, int y, int z) { return size_t(x - b[0]) + size_t(nx) * (size_t(y - b[1]) + size_t(ny) * (z - b[2])); };
  std::vector<std::array<int, 3>> stack;
  for (int z = b[2]; z <= b[5]; ++z)
    for (int y = b[1]; y <= b[4]; ++y)
      for (int x = b[0]; x <= b[3]; ++x) {
        const bool border = x == b[0] || x == b[3] || y == b[1] || y == b[4] || z == b[2] || z == b[5];
        if (border && !grid.test(x, y, z)) out[id(x, y, z)] = 1, stack.push_back({x, y, z});
      }
  while (!stack.empty()) {
    const auto [x, y, z] = stack.back();
    stack.pop_back();
    const int d[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const auto& v : d) {
      const int X = x + v[0], Y = y + v[1], Z = z + v[2];
      if (X < b[0] || X > b[3] || Y < b[1] || Y > b[4] || Z < b[2] || Z > b[5]) continue;
      if (out[id(X, Y, Z)] || grid.test(X, Y, Z)) continue;
      out[id(X, Y, Z)] = 1;
      stack.push_back({X, Y, Z});
    }
  }
  for (int z = b[2]; z <= b[5]; ++z)
    for (int y = b[1]; y <= b[4]; ++y)
      for (int x = b[0]; x <= b[3]; ++x)
        if (!out[id(x, y, z)]) grid.set(x, y, z);
}

}  // namespace cellguard::robot_internal
