#pragma once
// Bit-range helpers on one BitGrid row (a span of 64-bit words, x = bit index).
#include <bit>
#include <cstdint>

namespace cellguard::people {

// Mask of bits [lo, hi] inside one word, 0 <= lo <= hi <= 63.
inline uint64_t bit_span_mask(int lo, int hi) {
  const uint64_t upto_hi = hi == 63 ? ~0ull : (1ull << (hi + 1)) - 1;
  return upto_hi & ~((1ull << lo) - 1);
}

// Number of set bits of row in x range [x0, x1] (inclusive, x0 <= x1).
inline int64_t count_bits(const uint64_t* row, int x0, int x1) {
  const int w0 = x0 >> 6, w1 = x1 >> 6;
  if (w0 == w1) return std::popcount(row[w0] & bit_span_mask(x0 & 63, x1 & 63));
  int64_t n = std::popcount(row[w0] & bit_span_mask(x0 & 63, 63));
  for (int w = w0 + 1; w < w1; ++w) n += std::popcount(row[w]);
  return n + std::popcount(row[w1] & bit_span_mask(0, x1 & 63));
}

// Sets bits [x0, x1] of row (inclusive, x0 <= x1, both inside the row).
inline void set_bits(uint64_t* row, int x0, int x1) {
  const int w0 = x0 >> 6, w1 = x1 >> 6;
  if (w0 == w1) {
    row[w0] |= bit_span_mask(x0 & 63, x1 & 63);
    return;
  }
  row[w0] |= bit_span_mask(x0 & 63, 63);
  for (int w = w0 + 1; w < w1; ++w) row[w] = ~0ull;
  row[w1] |= bit_span_mask(0, x1 & 63);
}

// First set bit of row in [x0, x1], or -1.
inline int first_bit(const uint64_t* row, int x0, int x1) {
  const int w0 = x0 >> 6, w1 = x1 >> 6;
  for (int w = w0; w <= w1; ++w) {
    uint64_t m = row[w];
    if (w == w0) m &= bit_span_mask(x0 & 63, 63);
    if (w == w1) m &= bit_span_mask(0, x1 & 63);
    if (m) return w * 64 + std::countr_zero(m);
  }
  return -1;
}

}  // namespace cellguard::people
