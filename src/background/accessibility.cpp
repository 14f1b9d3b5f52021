#include "background/accessibility.hpp"

#include <algorithm>
#include <cassert>
#include <deque>
#include <limits>

#include "background/internal/bit_rows.hpp"
#include "background/internal/support_kernels.hpp"

namespace cellguard::background {

using internal::fill_row;

AccessBuffers::AccessBuffers(const GridGeometry& geometry)
    : row(size_t((geometry.nx() + 63) / 64), 0ull) {}

void close_one_voxel_gaps(const BitGrid& walls, BitGrid& out) {
  assert(walls.geometry() == out.geometry() && &walls != &out);
  const GridGeometry& g = walls.geometry();
  const int W = walls.words_per_row();
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y) {
      const uint64_t* r = walls.row(y, z);
      uint64_t* o = out.row(y, z);
      const bool ys = y > 0 && y + 1 < g.ny(), zs = z > 0 && z + 1 < g.nz();
      const uint64_t* ym = ys ? walls.row(y - 1, z) : nullptr;
      const uint64_t* yp = ys ? walls.row(y + 1, z) : nullptr;
      const uint64_t* zm = zs ? walls.row(y, z - 1) : nullptr;
      const uint64_t* zp = zs ? walls.row(y, z + 1) : nullptr;
      for (int w = 0; w < W; ++w) {
        // Neighbour x-1 of bit b is bit b-1 (carried from the previous word), x+1 is b+1.
        const uint64_t left = (r[w] << 1) | (w > 0 ? r[w - 1] >> 63 : 0ull);
        const uint64_t right = (r[w] >> 1) | (w + 1 < W ? r[w + 1] << 63 : 0ull);
        uint64_t gap = left & right;
        if (ys) gap |= ym[w] & yp[w];
        if (zs) gap |= zm[w] & zp[w];
        o[w] = (r[w] | gap) & walls.row_word_mask(w);
      }
    }
}

void close_one_voxel_gaps_reference(const BitGrid& walls, BitGrid& out) {
  const GridGeometry& g = walls.geometry();
  out.clear();
  auto wall = [&](int x, int y, int z) { return g.contains(Vec3i(x, y, z)) && walls.test(x, y, z); };
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x)
        if (wall(x, y, z) || (wall(x - 1, y, z) && wall(x + 1, y, z)) || (wall(x, y - 1, z) && wall(x, y + 1, z)) ||
            (wall(x, y, z - 1) && wall(x, y, z + 1)))
          out.set(x, y, z);
}

bool in_face_layer(const GridGeometry& g, AccessFace f, const Vec3i& v) {
  switch (f) {
    case AccessFace::x_min: return v.x() == 0;
    case AccessFace::x_max: return v.x() == g.nx() - 1;
    case AccessFace::y_min: return v.y() == 0;
    case AccessFace::y_max: return v.y() == g.ny() - 1;
    case AccessFace::z_max: return v.z() == g.nz() - 1;
  }
  return false;
}

void mark_face_layers(std::span<const AccessFace> faces, BitGrid& out) {
  const GridGeometry& g = out.geometry();
  const int W = out.words_per_row();
  const int last_w = (g.nx() - 1) >> 6;
  const uint64_t last_bit = 1ull << ((g.nx() - 1) & 63);
  auto fill_row_all = [&](int y, int z) {
    uint64_t* r = out.row(y, z);
    for (int w = 0; w < W; ++w) r[w] = out.row_word_mask(w);
  };
  for (AccessFace f : faces) {
    for (int z = 0; z < g.nz(); ++z)
      for (int y = 0; y < g.ny(); ++y) {
        switch (f) {
          case AccessFace::x_min: out.row(y, z)[0] |= 1ull; break;
          case AccessFace::x_max: out.row(y, z)[last_w] |= last_bit; break;
          case AccessFace::y_min: if (y == 0) fill_row_all(y, z); break;
          case AccessFace::y_max: if (y == g.ny() - 1) fill_row_all(y, z); break;
          case AccessFace::z_max: if (z == g.nz() - 1) fill_row_all(y, z); break;
        }
      }
  }
}

namespace {

// Grows row (y, z) of `out` from its face neighbours, then fills along x. Returns
// whether the row changed. Rows of `out` are always closed under the x-fill.
bool update_row(const BitGrid& passable, BitGrid& out, int y, int z, uint64_t* scratch) {
  const GridGeometry& g = out.geometry();
  const int W = out.words_per_row();
  const uint64_t* p = passable.row(y, z);
  uint64_t* o = out.row(y, z);
  const int64_t dy = W, dz = int64_t(W) * g.ny();
  const bool has_ym = y > 0, has_yp = y + 1 < g.ny(), has_zm = z > 0, has_zp = z + 1 < g.nz();
  uint64_t fresh = 0;
  for (int w = 0; w < W; ++w) {
    uint64_t n = 0;
    if (has_ym) n |= o[w - dy];
    if (has_yp) n |= o[w + dy];
    if (has_zm) n |= o[w - dz];
    if (has_zp) n |= o[w + dz];
    scratch[w] = (n & p[w]) | o[w];
    fresh |= scratch[w] & ~o[w];
  }
  if (fresh == 0) return false;
  fill_row(scratch, p, W);
  std::copy(scratch, scratch + W, o);
  return true;
}

}  // namespace

void accessible_space(const BitGrid& passable, std::span<const AccessFace> faces, AccessBuffers& buffers,
                      BitGrid& out) {
  assert(out.geometry() == passable.geometry());
  assert(int(buffers.row.size()) >= passable.words_per_row());
  const GridGeometry& g = passable.geometry();
  const int W = passable.words_per_row();
  out.clear();
  mark_face_layers(faces, out);
  out &= passable;
  uint64_t* scratch = buffers.row.data();
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      if (internal::row_any(out.row(y, z), W)) fill_row(out.row(y, z), passable.row(y, z), W);

  buffers.sweeps = 0;
  bool changed = true;
  while (changed) {
    changed = false;
    for (int z = 0; z < g.nz(); ++z)
      for (int y = 0; y < g.ny(); ++y) changed |= update_row(passable, out, y, z, scratch);
    for (int z = g.nz() - 1; z >= 0; --z)
      for (int y = g.ny() - 1; y >= 0; --y) changed |= update_row(passable, out, y, z, scratch);
    ++buffers.sweeps;
  }
}

void accessible_space_reference(const BitGrid& passable, std::span<const AccessFace> faces, BitGrid& out) {
  const GridGeometry& g = passable.geometry();
  out = BitGrid(g);
  BitGrid seeds(g);
  mark_face_layers(faces, seeds);
  std::deque<Vec3i> queue;
  seeds.for_each_set([&](int x, int y, int z) {
    if (passable.test(x, y, z)) {
      out.set(x, y, z);
      queue.emplace_back(x, y, z);
    }
  });
  static const int kSteps[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  while (!queue.empty()) {
    const Vec3i v = queue.front();
    queue.pop_front();
    for (const auto& s : kSteps) {
      const Vec3i n(v.x() + s[0], v.y() + s[1], v.z() + s[2]);
      if (g.contains(n) && passable.test(n) && !out.test(n)) {
        out.set(n);
        queue.push_back(n);
      }
    }
  }
}

void connected_26(const BitGrid& seeds, const BitGrid& passable, BitGrid& out) {
  const GridGeometry& g = passable.geometry();
  BitGrid start(seeds);
  start &= passable;
  BitGrid remaining(passable);
  remaining.and_not(start);
  internal::GeodesicGrowth(g).grow(start, remaining, std::numeric_limits<int>::max());
  out.copy_from(passable);  // reached = seeds' ∪ (passable ∖ seeds' ∖ remaining) = passable ∖ remaining
  out.and_not(remaining);
}

void connected_26_reference(const BitGrid& seeds, const BitGrid& passable, BitGrid& out) {
  const GridGeometry& g = passable.geometry();
  out = BitGrid(g);
  std::deque<Vec3i> queue;
  seeds.for_each_set([&](int x, int y, int z) {
    if (!passable.test(x, y, z)) return;
    out.set(x, y, z);
    queue.push_back(Vec3i(x, y, z));
  });
  while (!queue.empty()) {
    const Vec3i v = queue.front();
    queue.pop_front();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Vec3i w = v + Vec3i(dx, dy, dz);
          if (!g.contains(w) || !passable.test(w) || out.test(w)) continue;
          out.set(w);
          queue.push_back(w);
        }
  }
}

}  // namespace cellguard::background
