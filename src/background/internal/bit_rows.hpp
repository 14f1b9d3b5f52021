#pragma once
// Word-level helpers on one x-row of a BitGrid (words_per_row 64-bit words, bit i of
// word w is voxel x = 64 w + i, padding bits zero). Not part of the module's API.
#include <algorithm>
#include <cstdint>

namespace cellguard::background::internal {

// Bits of p reachable from g (g must be a subset of p) by moving towards higher bits
// through set bits of p: Kogge-Stone occluded fill, 6 steps for 64 bits.
inline uint64_t fill_up(uint64_t g, uint64_t p) {
  g |= p & (g << 1);  p &= p << 1;
  g |= p & (g << 2);  p &= p << 2;
  g |= p & (g << 4);  p &= p << 4;
  g |= p & (g << 8);  p &= p << 8;
  g |= p & (g << 16); p &= p << 16;
  g |= p & (g << 32);
  return g;
}

// Same towards lower bits.
inline uint64_t fill_down(uint64_t g, uint64_t p) {
  g |= p & (g >> 1);  p &= p >> 1;
  g |= p & (g >> 2);  p &= p >> 2;
  g |= p & (g >> 4);  p &= p >> 4;
  g |= p & (g >> 8);  p &= p >> 8;
  g |= p & (g >> 16); p &= p >> 16;
  g |= p & (g >> 32);
  return g;
}

// In place: row g (a subset of passable row p) grows to every bit of p that a run of p
// connects to a bit of g, across word boundaries. Two passes over the words: upwards
// with the carry out of bit 63, then downwards with the carry out of bit 0.
inline void fill_row(uint64_t* g, const uint64_t* p, int words) {
  uint64_t carry = 0;
  for (int w = 0; w < words; ++w) {
    const uint64_t v = fill_up(g[w] | (carry & p[w]), p[w]);
    carry = v >> 63;
    g[w] = v;
  }
  carry = 0;
  for (int w = words - 1; w >= 0; --w) {
    const uint64_t v = fill_down(g[w] | ((carry << 63) & p[w]), p[w]);
    carry = v & 1u;
    g[w] = v;
  }
}

// out |= src shifted by s bits towards higher x (s >= 1), dropping bits past the row end;
// last_mask clears the padding of the last word.
inline void or_shifted_up(uint64_t* out, const uint64_t* src, int words, int s, uint64_t last_mask) {
  const int ws = s >> 6, bs = s & 63;
  for (int w = words - 1; w >= ws; --w) {
    uint64_t v = src[w - ws] << bs;
    if (bs != 0 && w - ws - 1 >= 0) v |= src[w - ws - 1] >> (64 - bs);
    out[w] |= v;
  }
  out[words - 1] &= last_mask;
}

// out |= src shifted by s bits towards lower x (s >= 1).
inline void or_shifted_down(uint64_t* out, const uint64_t* src, int words, int s) {
  const int ws = s >> 6, bs = s & 63;
  for (int w = 0; w + ws < words; ++w) {
    uint64_t v = src[w + ws] >> bs;
    if (bs != 0 && w + ws + 1 < words) v |= src[w + ws + 1] << (64 - bs);
    out[w] |= v;
  }
}

// Dilating by k along one axis as a few steps "x | x shifted by +-s": each step widens the
// window [-A, A] to [-A-s, A+s], so about log2(k) + 1 steps instead of k. s <= A + 1 keeps it
// exact at the grid's ends, where what a step shifts out is lost: a point p within A + s of
// a source x is then within A of p - s (or p itself), which lies between x and p, inside the
// grid. Calls f(s) for each step's shift; the shifts add up to k.
template <class F>
inline void for_each_dilation_step(int k, F&& f) {
  for (int a = 0; a < k;) {
    const int s = std::min(a + 1, k - a);
    f(s);
    a += s;
  }
}

// out = src dilated by k voxels along x (both directions). out must not alias src.
inline void dilate_row_x(uint64_t* out, const uint64_t* src, int words, int k, uint64_t last_mask) {
  for (int w = 0; w < words; ++w) out[w] = src[w];
  constexpr int kStackWords = 64;  // rows up to 4096 voxels: doubling steps on a stack copy
  if (k <= 2 || words > kStackWords) {
    for (int s = 1; s <= k; ++s) {
      or_shifted_up(out, src, words, s, last_mask);
      or_shifted_down(out, src, words, s);
    }
    return;
  }
  uint64_t prev[kStackWords];
  for_each_dilation_step(k, [&](int s) {
    for (int w = 0; w < words; ++w) prev[w] = out[w];
    or_shifted_up(out, prev, words, s, last_mask);
    or_shifted_down(out, prev, words, s);
  });
}

inline bool row_any(const uint64_t* r, int words) {
  uint64_t acc = 0;
  for (int w = 0; w < words; ++w) acc |= r[w];
  return acc != 0;
}

}  // namespace cellguard::background::internal
