#pragma once
// Min / max pyramids over a per-pixel limit image, for the projective integrator's
// conservative footprint tests. Level 0 is the image; level k >= 1 has stride 2^(k-1)
// and a window of 2^k pixels (overlapping cells), so a footprint of w pixels starting at
// pixel i0 always lies inside cell i0 >> (k-1) of level k = bit_width(w - 2) + 1: one
// lookup answers "min (max) over every pixel the voxel could cover".
#include <algorithm>
#include <bit>
#include <cstdint>

#include "fusion/fusion_model.hpp"

namespace cellguard::fusion::internal {

// Level holding any footprint of w x w' pixels (w = max of the two extents, >= 1).
inline int pyramid_level(int w) { return w <= 1 ? 0 : int(std::bit_width(unsigned(w - 2))) + 1; }

struct PyramidView {
  const PyramidLayout* layout = nullptr;
  const float* cells = nullptr;
  // Value of the cell of the lowest level that covers pixels [i0, i1] x [j0, j1]
  // (inside the image).
  float lookup(int i0, int i1, int j0, int j1) const {
    const int k = std::min(pyramid_level(std::max(i1 - i0, j1 - j0) + 1), layout->levels() - 1);
    const int s = std::max(k - 1, 0);
    return cells[layout->offset[size_t(k)] + int64_t(j0 >> s) * layout->width[size_t(k)] + (i0 >> s)];
  }
};

// Builds levels >= 1 from level 0 (already written at cells[0 .. W*H)); Op is min or max.
// Window parts outside the image are skipped (they hold no pixel to constrain anything).
template <class Op>
void build_pyramid(const PyramidLayout& L, float* cells, Op op) {
  for (int k = 1; k < L.levels(); ++k) {
    const float* src = cells + L.offset[size_t(k - 1)];
    float* dst = cells + L.offset[size_t(k)];
    const int sw = L.width[size_t(k - 1)], sh = L.height[size_t(k - 1)];
    const int dw = L.width[size_t(k)], dh = L.height[size_t(k)];
    // Level 1 combines pixels i, i+1; higher levels combine cells 2i and 2i+2.
    const int step = k == 1 ? 1 : 2, reach = k == 1 ? 1 : 2;
    for (int j = 0; j < dh; ++j) {
      const int ja = j * step, jb = ja + reach;
      const float* ra = src + int64_t(ja) * sw;
      const float* rb = jb < sh ? src + int64_t(jb) * sw : nullptr;
      float* out = dst + int64_t(j) * dw;
      for (int i = 0; i < dw; ++i) {
        const int ia = i * step, ib = ia + reach;
        float v = ra[ia];
        if (ib < sw) v = op(v, ra[ib]);
        if (rb) {
          v = op(v, rb[ia]);
          if (ib < sw) v = op(v, rb[ib]);
        }
        out[i] = v;
      }
    }
  }
}

}  // namespace cellguard::fusion::internal
