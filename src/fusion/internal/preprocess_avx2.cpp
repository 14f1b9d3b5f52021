// The per-pixel loops of preprocess in AVX2 (preprocess_avx2.hpp). With the default cell's
// 14 stereo cameras (2.3 M pixels a cycle) the scalar loops, a branchy range test and a
// table lookup per pixel, were most of the per-sensor preparation.
#include "fusion/internal/preprocess_avx2.hpp"

#include <immintrin.h>

#include <bit>
#include <limits>

#include "fusion/internal/band_avx2.hpp"

namespace cellguard::fusion::internal {

#define CG_AVX2 CELLGUARD_AVX2

CG_AVX2 int64_t rectify_avx2(const int32_t* map, const float* in, float* out, int64_t n) {
  const __m256i minus_one = _mm256_set1_epi32(-1);
  const int64_t n8 = n & ~int64_t(7);
  for (int64_t i = 0; i < n8; i += 8) {
    const __m256i m = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(map + i));
    const __m256 mapped = _mm256_castsi256_ps(_mm256_cmpgt_epi32(m, minus_one));
    _mm256_storeu_ps(out + i, _mm256_mask_i32gather_ps(_mm256_setzero_ps(), in, m, mapped, 4));
  }
  return n8;
}

CG_AVX2 int64_t pixel_limits_avx2(const SensorFusionModel& s, const float* in, float* depth, float* free0,
                                  float* occ0, float* fr, int64_t n, int64_t& valid) {
  const BandTable& band = s.band;
  const __m256 zero = _mm256_setzero_ps(), inf = _mm256_set1_ps(std::numeric_limits<float>::infinity());
  const __m256 lo = _mm256_set1_ps(s.range.min_m), hi = _mm256_set1_ps(s.range.max_m);
  const int64_t n8 = n & ~int64_t(7);
  for (int64_t i = 0; i < n8; i += 8) {
    const __m256 d = _mm256_loadu_ps(in + i);
    // DepthRange::valid: ordered compares, so NaN has no return.
    const __m256 ok = _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(d, lo, _CMP_GE_OQ), _mm256_cmp_ps(d, hi, _CMP_LE_OQ)),
                                    _mm256_cmp_ps(d, zero, _CMP_GT_OQ));
    const __m256 b = band_lookup8(band, d, ok);
    const __m256 lim_free = _mm256_and_ps(ok, _mm256_sub_ps(d, b));
    _mm256_storeu_ps(depth + i, _mm256_and_ps(ok, d));
    _mm256_storeu_ps(free0 + i, lim_free);
    _mm256_storeu_ps(occ0 + i, _mm256_and_ps(ok, _mm256_add_ps(d, b)));
    if (fr) _mm256_storeu_ps(fr + i, _mm256_blendv_ps(inf, lim_free, ok));
    valid += std::popcount(unsigned(_mm256_movemask_ps(ok)));
  }
  return n8;
}

}  // namespace cellguard::fusion::internal
