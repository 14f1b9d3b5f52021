// The per-pixel loops of preprocess in AVX2 (preprocess_avx2.hpp). With the default cell's
// 14 stereo cameras (2.3 M pixels a cycle) the scalar loops, a branchy range test and a
// table lookup per pixel, were most of the per-sensor preparation.
#include "fusion/internal/preprocess_avx2.hpp"

#include <immintrin.h>

#include <bit>
#include <limits>

#include "core/cpu_features.hpp"

namespace cellguard::fusion::internal {

#define CG_AVX2 CELLGUARD_AVX2

CG_AVX2 void rectify_avx2(const int32_t* map, const float* in, float* out, int64_t n) {
  const __m256i minus_one = _mm256_set1_epi32(-1);
  int64_t i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m256i m = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(map + i));
    const __m256 mapped = _mm256_castsi256_ps(_mm256_cmpgt_epi32(m, minus_one));
    _mm256_storeu_ps(out + i, _mm256_mask_i32gather_ps(_mm256_setzero_ps(), in, m, mapped, 4));
  }
  for (; i < n; ++i) out[i] = map[i] >= 0 ? in[map[i]] : 0.0f;
}

CG_AVX2 int64_t pixel_limits_avx2(const SensorFusionModel& s, const float* in, float* depth, float* free0,
                                  float* occ0, float* fr, int64_t n) {
  const BandTable& band = s.band;
  const __m256 zero = _mm256_setzero_ps(), inf = _mm256_set1_ps(std::numeric_limits<float>::infinity());
  const __m256 lo = _mm256_set1_ps(s.range.min_m), hi = _mm256_set1_ps(s.range.max_m);
  const __m256 inv_step = _mm256_set1_ps(band.inv_step()), last_f = _mm256_set1_ps(float(band.last()));
  const __m256i last = _mm256_set1_epi32(band.last()), one = _mm256_set1_epi32(1);
  int64_t valid = 0, i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m256 d = _mm256_loadu_ps(in + i);
    // DepthRange::valid: ordered compares, so NaN has no return.
    const __m256 ok = _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(d, lo, _CMP_GE_OQ), _mm256_cmp_ps(d, hi, _CMP_LE_OQ)),
                                    _mm256_cmp_ps(d, zero, _CMP_GT_OQ));
    // BandTable::operator(): entry int(f) + 1 below the last, else the last; read only
    // where there is a return (elsewhere f may be anything).
    const __m256 f = _mm256_mul_ps(d, inv_step);
    const __m256i idx = _mm256_blendv_epi8(last, _mm256_add_epi32(_mm256_cvttps_epi32(f), one),
                                           _mm256_castps_si256(_mm256_cmp_ps(f, last_f, _CMP_LT_OQ)));
    const __m256 b = _mm256_mask_i32gather_ps(zero, band.data(), idx, ok, 4);
    const __m256 lim_free = _mm256_and_ps(ok, _mm256_sub_ps(d, b));
    _mm256_storeu_ps(depth + i, _mm256_and_ps(ok, d));
    _mm256_storeu_ps(free0 + i, lim_free);
    _mm256_storeu_ps(occ0 + i, _mm256_and_ps(ok, _mm256_add_ps(d, b)));
    if (fr) _mm256_storeu_ps(fr + i, _mm256_blendv_ps(inf, lim_free, ok));
    valid += std::popcount(unsigned(_mm256_movemask_ps(ok)));
  }
  for (; i < n; ++i) {
    const float d = in[i];
    const bool ok = s.range.valid(d);
    const float b = ok ? band(d) : 0.0f;
    depth[i] = ok ? d : 0.0f;
    free0[i] = ok ? d - b : 0.0f;
    occ0[i] = ok ? d + b : 0.0f;
    if (fr) fr[i] = ok ? free0[i] : std::numeric_limits<float>::infinity();
    valid += ok;
  }
  return valid;
}

}  // namespace cellguard::fusion::internal
