// Eight samples per step: the angle-table kernels' in-grid paths with AVX2. The 4-lane
// kernels spend about half their time on the position arithmetic, the byte index and the
// bit (three coordinates of four lanes, two pmulld); here one instruction does eight
// lanes, and the stores (one byte OR per sample) stay scalar as before. The lanes are the
// 4-lane kernels' operations in the same order, ((F0 + c E1) + s E2) in float, truncation,
// 32-bit index arithmetic (no FMA: the target is "avx2" alone), so the bits are the same.
#include "robot/internal/arc_sweep_avx2.hpp"

#include <immintrin.h>

#include <algorithm>

namespace cellguard::robot_internal {

namespace {

#define CG_AVX2 CELLGUARD_AVX2

// Byte ORs of eight cells: index and bit (low byte of each lane) through the stack, where
// the scalar loads are forwarded from the two vector stores.
CG_AVX2 inline void set_bits8(uint8_t* bytes, __m256i bidx, __m256i x) {
  const __m256i table = _mm256_setr_epi8(1, 2, 4, 8, 16, 32, 64, -128, 1, 2, 4, 8, 16, 32, 64, -128, 1, 2, 4, 8, 16,
                                         32, 64, -128, 1, 2, 4, 8, 16, 32, 64, -128);
  const __m256i bit = _mm256_shuffle_epi8(table, _mm256_and_si256(x, _mm256_set1_epi32(7)));
  alignas(32) uint32_t i[8], b[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(i), bidx);
  _mm256_store_si256(reinterpret_cast<__m256i*>(b), bit);
  for (int k = 0; k < 8; ++k) bytes[i[k]] |= uint8_t(b[k]);
}

CG_AVX2 inline int hmin8(__m256i v) {
  __m128i m = _mm_min_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
  m = _mm_min_epi32(m, _mm_shuffle_epi32(m, 0x4e));
  m = _mm_min_epi32(m, _mm_shuffle_epi32(m, 0xb1));
  return _mm_cvtsi128_si32(m);
}
CG_AVX2 inline int hmax8(__m256i v) {
  __m128i m = _mm_max_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
  m = _mm_max_epi32(m, _mm_shuffle_epi32(m, 0x4e));
  m = _mm_max_epi32(m, _mm_shuffle_epi32(m, 0xb1));
  return _mm_cvtsi128_si32(m);
}

// One coordinate of eight lanes: (F0 + c E1) + s E2, truncated.
CG_AVX2 inline __m256i coord8(__m256 F0, __m256 E1, __m256 E2, __m256 c, __m256 s) {
  return _mm256_cvttps_epi32(_mm256_add_ps(_mm256_add_ps(F0, _mm256_mul_ps(c, E1)), _mm256_mul_ps(s, E2)));
}

// Loads entries i .. i + 7 of a table of `size` entries (a multiple of 4); a missing upper
// group repeats the lower one (its cells are set twice: the same bits).
CG_AVX2 inline __m256 load8(const float* p, int i, int size) {
  if (i + 8 <= size) return _mm256_loadu_ps(p + i);
  const __m128 lo = _mm_loadu_ps(p + i);
  return _mm256_set_m128(lo, lo);
}

}  // namespace

CG_AVX2 void mark_rotation_inside_avx2(const ArcFrame& f, const ArcAngles& a, uint8_t* bytes, int wpr8, int nyw8,
                                       LaneBox& box) {
  const __m256 F0x = _mm256_set1_ps(float(f.F0.x())), F0y = _mm256_set1_ps(float(f.F0.y()));
  const __m256 F0z = _mm256_set1_ps(float(f.F0.z()));
  const __m256 E1x = _mm256_set1_ps(float(f.E1.x())), E1y = _mm256_set1_ps(float(f.E1.y()));
  const __m256 E1z = _mm256_set1_ps(float(f.E1.z()));
  const __m256 E2x = _mm256_set1_ps(float(f.E2.x())), E2y = _mm256_set1_ps(float(f.E2.y()));
  const __m256 E2z = _mm256_set1_ps(float(f.E2.z()));
  const __m256i vw = _mm256_set1_epi32(wpr8), vz = _mm256_set1_epi32(nyw8);
  __m256i lx = _mm256_set1_epi32(box.lo[0]), ly = _mm256_set1_epi32(box.lo[1]), lz = _mm256_set1_epi32(box.lo[2]);
  __m256i hx = _mm256_set1_epi32(box.hi[0]), hy = _mm256_set1_epi32(box.hi[1]), hz = _mm256_set1_epi32(box.hi[2]);
  const int size = arc_angles_size(a.n);
  for (int i = 0; i < size; i += 8) {
    const __m256 c = load8(a.c, i, size), s = load8(a.s, i, size);
    const __m256i x = coord8(F0x, E1x, E2x, c, s), y = coord8(F0y, E1y, E2y, c, s), z = coord8(F0z, E1z, E2z, c, s);
    const __m256i bidx = _mm256_add_epi32(_mm256_add_epi32(_mm256_mullo_epi32(y, vw), _mm256_mullo_epi32(z, vz)),
                                          _mm256_srai_epi32(x, 3));
    set_bits8(bytes, bidx, x);
    lx = _mm256_min_epi32(lx, x), ly = _mm256_min_epi32(ly, y), lz = _mm256_min_epi32(lz, z);
    hx = _mm256_max_epi32(hx, x), hy = _mm256_max_epi32(hy, y), hz = _mm256_max_epi32(hz, z);
  }
  box.lo = {hmin8(lx), hmin8(ly), hmin8(lz)};
  box.hi = {hmax8(hx), hmax8(hy), hmax8(hz)};
}

CG_AVX2 void mark_plane_inside_avx2(const ArcFrame& f, const ArcAngles& a, uint8_t* bytes, int wpr8, LaneBox& box) {
  const __m256 F0x = _mm256_set1_ps(float(f.F0.x())), F0y = _mm256_set1_ps(float(f.F0.y()));
  const __m256 E1x = _mm256_set1_ps(float(f.E1.x())), E1y = _mm256_set1_ps(float(f.E1.y()));
  const __m256 E2x = _mm256_set1_ps(float(f.E2.x())), E2y = _mm256_set1_ps(float(f.E2.y()));
  const __m256i vw = _mm256_set1_epi32(wpr8);
  __m256i lx = _mm256_set1_epi32(box.lo[0]), ly = _mm256_set1_epi32(box.lo[1]);
  __m256i hx = _mm256_set1_epi32(box.hi[0]), hy = _mm256_set1_epi32(box.hi[1]);
  const int size = arc_angles_size(a.n);
  for (int i = 0; i < size; i += 8) {
    const __m256 c = load8(a.c, i, size), s = load8(a.s, i, size);
    const __m256i x = coord8(F0x, E1x, E2x, c, s), y = coord8(F0y, E1y, E2y, c, s);
    set_bits8(bytes, _mm256_add_epi32(_mm256_mullo_epi32(y, vw), _mm256_srai_epi32(x, 3)), x);
    lx = _mm256_min_epi32(lx, x), ly = _mm256_min_epi32(ly, y);
    hx = _mm256_max_epi32(hx, x), hy = _mm256_max_epi32(hy, y);
  }
  box.lo[0] = hmin8(lx), box.lo[1] = hmin8(ly);
  box.hi[0] = hmax8(hx), box.hi[1] = hmax8(hy);
}

}  // namespace cellguard::robot_internal
