#pragma once
// BandTable's lookup for 8 depths at a time (AVX2), shared by the preparation's and the
// splat's AVX2 kernels; include it only from files whose callers check cpu_has_avx2().
#include <immintrin.h>

#include "core/cpu_features.hpp"
#include "fusion/fusion_model.hpp"

namespace cellguard::fusion::internal {

// BandTable::operator() per lane: entry int(f) + 1 below the last, else the last, with
// f = depth / step; read only where `where` is set (0 elsewhere, where f may be anything).
CELLGUARD_AVX2 inline __m256 band_lookup8(const BandTable& t, __m256 depth_m, __m256 where) {
  const __m256 f = _mm256_mul_ps(depth_m, _mm256_set1_ps(t.inv_step()));
  const __m256i last = _mm256_set1_epi32(t.last());
  const __m256i idx = _mm256_blendv_epi8(last, _mm256_add_epi32(_mm256_cvttps_epi32(f), _mm256_set1_epi32(1)),
                                         _mm256_castps_si256(_mm256_cmp_ps(f, _mm256_set1_ps(float(t.last())), _CMP_LT_OQ)));
  return _mm256_mask_i32gather_ps(_mm256_setzero_ps(), t.data(), idx, where, 4);
}

}  // namespace cellguard::fusion::internal
