#pragma once
#include <bit>

namespace cellguard::robot_internal {

template <class F>
void for_each_boundary(const BitGrid& grid, const Box& b, F&& f) {
  if (is_empty(b)) return;
  const GridGeometry& g = grid.geometry();
  const int w0 = b[0] >> 6, w1 = b[3] >> 6, wpr = grid.words_per_row();
  for (int z = b[2]; z <= b[5]; ++z)
    for (int y = b[1]; y <= b[4]; ++y) {
      const uint64_t* r = grid.row(y, z);
      const uint64_t* ym = y > 0 ? grid.row(y - 1, z) : nullptr;
      const uint64_t* yp = y + 1 < g.ny() ? grid.row(y + 1, z) : nullptr;
      const uint64_t* zm = z > 0 ? grid.row(y, z - 1) : nullptr;
      const uint64_t* zp = z + 1 < g.nz() ? grid.row(y, z + 1) : nullptr;
      for (int w = w0; w <= w1; ++w) {
        const uint64_t a = r[w];
        if (!a) continue;
        const uint64_t left = (a << 1) | (w > 0 ? r[w - 1] >> 63 : 0);
        const uint64_t right = (a >> 1) | (w + 1 < wpr ? r[w + 1] << 63 : 0);
        uint64_t inner = a & left & right;
        inner &= ym ? ym[w] : 0;
        inner &= yp ? yp[w] : 0;
        inner &= zm ? zm[w] : 0;
        inner &= zp ? zp[w] : 0;
        uint64_t bits = a & ~inner;
        while (bits) {
          f(w * 64 + std::countr_zero(bits), y, z);
          bits &= bits - 1;
        }
      }
    }
}

}  // namespace cellguard::robot_internal
