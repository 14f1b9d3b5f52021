#pragma once
// Min / max pyramids over a per-pixel limit image, for the projective integrator's
// conservative footprint tests. Level 0 is the image; level k >= 1 has stride 2^(k-1)
// and a window of 2^k pixels (overlapping cells), so four reads answer "min (max) over
// every pixel a voxel could cover" with little slack.
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>

#include "fusion/fusion_model.hpp"

namespace cellguard::fusion::internal {

struct PyramidView {
  const PyramidLayout* layout = nullptr;
  const float* cells = nullptr;
  // Op (min or max) over cells covering pixels [i0, i1] x [j0, j1] (inside the image):
  // one pixel reads level 0; otherwise the finest level k = s + 1 (stride 2^s, window
  // 2^(s+1)) on which the footprint starts and ends at most 3 cells apart, where the two
  // cells a = i0 >> s and b = max(a, (i1 >> s) - 1) per axis (2 x 2 reads) cover it with
  // less than one stride of slack on each side.
  template <class Op>
  float reduce(int i0, int i1, int j0, int j1, Op op) const {
    if (i0 == i1 && j0 == j1) return cells[int64_t(j0) * layout->width[0] + i0];
    int s = 0;
    while ((i1 >> s) - (i0 >> s) > 3 || (j1 >> s) - (j0 >> s) > 3) ++s;
    const size_t k = size_t(std::min(s + 1, layout->levels() - 1));
    s = int(k) - 1;
    const float* level = cells + layout->offset[k];
    const int64_t w = layout->width[k];
    const int ia = i0 >> s, ib = std::max(ia, (i1 >> s) - 1);
    const int ja = j0 >> s, jb = std::max(ja, (j1 >> s) - 1);
    return op(op(level[ja * w + ia], level[ja * w + ib]), op(level[jb * w + ia], level[jb * w + ib]));
  }
  // The four cells reduce() reads, as offsets into `cells`, in its order ([ja][ia],
  // [ja][ib], [jb][ia], [jb][ib]); one pixel gives its level-0 cell four times. The level
  // search starts where the footprint surely spans more than 3 cells on every finer level
  // (a - b >= 4 * 2^s there), so it reaches the same level as reduce()'s loop.
  static std::array<int32_t, 4> footprint_cells(const PyramidLayout& L, int i0, int i1, int j0, int j1) {
    if (i0 == i1 && j0 == j1) {
      const int32_t c = int32_t(int64_t(j0) * L.width[0] + i0);
      return {c, c, c, c};
    }
    int s = std::max(0, int(std::bit_width(unsigned(std::max(i1 - i0, j1 - j0)))) - 2);
    while ((i1 >> s) - (i0 >> s) > 3 || (j1 >> s) - (j0 >> s) > 3) ++s;
    const size_t k = size_t(std::min(s + 1, L.levels() - 1));
    s = int(k) - 1;
    const int64_t base = L.offset[k], w = L.width[k];
    const int ia = i0 >> s, ib = std::max(ia, (i1 >> s) - 1);
    const int ja = j0 >> s, jb = std::max(ja, (j1 >> s) - 1);
    return {int32_t(base + ja * w + ia), int32_t(base + ja * w + ib), int32_t(base + jb * w + ia),
            int32_t(base + jb * w + ib)};
  }
  float min(int i0, int i1, int j0, int j1) const {
    return reduce(i0, i1, j0, j1, [](float a, float b) { return std::min(a, b); });
  }
  float max(int i0, int i1, int j0, int j1) const {
    return reduce(i0, i1, j0, j1, [](float a, float b) { return std::max(a, b); });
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

// The same levels as build_pyramid, with the cells that have both neighbours (all but the
// last one or two columns and rows) in a loop without branches that the compiler
// vectorises; the order of the four operands is build_pyramid's, so the bits are the same
// (test FastKernels.PyramidMatchesTheReference).
template <class Op>
void build_pyramid_fast(const PyramidLayout& L, float* cells, Op op) {
  for (int k = 1; k < L.levels(); ++k) {
    const float* src = cells + L.offset[size_t(k - 1)];
    float* dst = cells + L.offset[size_t(k)];
    const int sw = L.width[size_t(k - 1)], sh = L.height[size_t(k - 1)];
    const int dw = L.width[size_t(k)], dh = L.height[size_t(k)];
    const int step = k == 1 ? 1 : 2, reach = k == 1 ? 1 : 2;
    // Columns i < full have ib = i * step + reach < sw.
    const int full = std::clamp((sw - reach + step - 1) / step, 0, dw);
    for (int j = 0; j < dh; ++j) {
      const int ja = j * step, jb = ja + reach;
      const float* ra = src + int64_t(ja) * sw;
      float* out = dst + int64_t(j) * dw;
      if (jb < sh) {
        const float* rb = src + int64_t(jb) * sw;
        if (step == 1) {
          for (int i = 0; i < full; ++i) out[i] = op(op(op(ra[i], ra[i + 1]), rb[i]), rb[i + 1]);
        } else {
          for (int i = 0; i < full; ++i) out[i] = op(op(op(ra[2 * i], ra[2 * i + 2]), rb[2 * i]), rb[2 * i + 2]);
        }
        for (int i = full; i < dw; ++i) out[i] = op(ra[i * step], rb[i * step]);
      } else {
        for (int i = 0; i < full; ++i) out[i] = op(ra[i * step], ra[i * step + reach]);
        for (int i = full; i < dw; ++i) out[i] = ra[i * step];
      }
    }
  }
}

}  // namespace cellguard::fusion::internal
