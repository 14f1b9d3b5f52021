#pragma once
// Shared helpers for the background tests: random grids, boxes, a tiny BFS labeller.
#include <cstdint>
#include <queue>
#include <random>
#include <vector>

#include "core/bit_grid.hpp"

namespace cellguard::background::testing {

inline BitGrid random_grid(const GridGeometry& g, double density, std::mt19937_64& rng) {
  BitGrid b(g);
  std::bernoulli_distribution on(density);
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x)
        if (on(rng)) b.set(x, y, z);
  return b;
}

// Sets every voxel in [lo, hi] (inclusive, clipped).
inline void set_box(BitGrid& b, Vec3i lo, Vec3i hi, bool on = true) {
  const GridGeometry& g = b.geometry();
  for (int z = std::max(0, lo.z()); z <= std::min(g.nz() - 1, hi.z()); ++z)
    for (int y = std::max(0, lo.y()); y <= std::min(g.ny() - 1, hi.y()); ++y)
      for (int x = std::max(0, lo.x()); x <= std::min(g.nx() - 1, hi.x()); ++x) b.assign(x, y, z, on);
}

// Hollow box shell with walls one voxel thick: [lo, hi] outer bounds.
inline void set_shell(BitGrid& b, Vec3i lo, Vec3i hi) {
  set_box(b, lo, hi, true);
  set_box(b, lo + Vec3i::Ones(), hi - Vec3i::Ones(), false);
}

// Sizes of the connected components (26-connectivity) of b, largest first not guaranteed.
inline std::vector<int64_t> component_sizes(const BitGrid& b) {
  const GridGeometry& g = b.geometry();
  BitGrid seen(g);
  std::vector<int64_t> sizes;
  b.for_each_set([&](int x0, int y0, int z0) {
    if (seen.test(x0, y0, z0)) return;
    int64_t n = 0;
    std::queue<Vec3i> q;
    q.emplace(x0, y0, z0);
    seen.set(x0, y0, z0);
    while (!q.empty()) {
      const Vec3i v = q.front();
      q.pop();
      ++n;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const Vec3i u(v.x() + dx, v.y() + dy, v.z() + dz);
            if (g.contains(u) && b.test(u) && !seen.test(u)) {
              seen.set(u);
              q.push(u);
            }
          }
    }
    sizes.push_back(n);
  });
  return sizes;
}

inline int64_t largest_component(const BitGrid& b) {
  int64_t m = 0;
  for (int64_t s : component_sizes(b)) m = std::max(m, s);
  return m;
}

inline bool padding_clean(const BitGrid& g) {
  const int W = g.words_per_row();
  for (int64_t i = W - 1; i < g.word_count(); i += W)
    if (g.words()[i] & ~g.row_word_mask(W - 1)) return false;
  return true;
}

}  // namespace cellguard::background::testing
