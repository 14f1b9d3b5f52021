// GeodesicGrowth's round with AVX2 (support_kernels.hpp): a row of up to 256 voxels is one
// 256-bit register (rows stored 4 words apart), so the 3 x 3 frontier rows around an output
// row are 9 loads and 8 ORs, the dilation along x is two lane permutes and four shifts, and
// the row needs no branch. Bitwise operations only: the bits are those of the scalar kernel.
// Everything in the target region below has internal linkage and calls no library function
// (see geodesic_round.hpp), so no AVX2 code can be linked into scalar callers.
#include <immintrin.h>

#include <cstddef>
#include <cstdint>

#pragma GCC push_options
#pragma GCC target("avx2")
#include "background/internal/geodesic_round.hpp"

namespace cellguard::background::internal::geodesic {
namespace {

inline __m256i load_row(const uint64_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }

// next = (frontier rows around, dilated by one along x) ∧ rem; rem ∖= next. Word w of the
// register is word w of the row; bits shifted across words come from the neighbouring
// lanes (zero beyond the row's ends).
struct Avx2Row {
  unsigned operator()(const uint64_t* f, ptrdiff_t row_step, ptrdiff_t layer_step, uint64_t* rem,
                      uint64_t* next) const {
    const uint64_t* lo = f - layer_step;
    const uint64_t* hi = f + layer_step;
    __m256i u = _mm256_or_si256(load_row(lo - row_step), load_row(lo));
    u = _mm256_or_si256(u, load_row(lo + row_step));
    u = _mm256_or_si256(u, load_row(f - row_step));
    u = _mm256_or_si256(u, load_row(f));
    u = _mm256_or_si256(u, load_row(f + row_step));
    u = _mm256_or_si256(u, load_row(hi - row_step));
    u = _mm256_or_si256(u, load_row(hi));
    u = _mm256_or_si256(u, load_row(hi + row_step));
    const __m256i zero = _mm256_setzero_si256();
    // below[w] = u[w - 1], above[w] = u[w + 1] (0 past the ends).
    const __m256i below = _mm256_blend_epi32(_mm256_permute4x64_epi64(u, _MM_SHUFFLE(2, 1, 0, 0)), zero, 0x03);
    const __m256i above = _mm256_blend_epi32(_mm256_permute4x64_epi64(u, _MM_SHUFFLE(3, 3, 2, 1)), zero, 0xC0);
    __m256i x = _mm256_or_si256(u, _mm256_slli_epi64(u, 1));
    x = _mm256_or_si256(x, _mm256_srli_epi64(u, 1));
    x = _mm256_or_si256(x, _mm256_srli_epi64(below, 63));
    x = _mm256_or_si256(x, _mm256_slli_epi64(above, 63));
    const __m256i r = load_row(rem);
    const __m256i grown = _mm256_and_si256(x, r);  // padding bits of rem are zero
    const __m256i left = _mm256_andnot_si256(x, r);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(rem), left);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(next), grown);
    return unsigned(!_mm256_testz_si256(grown, grown)) | (unsigned(!_mm256_testz_si256(left, left)) << 1);
  }
};

}  // namespace

void round_layers_avx2(const Round& r, int z0, int z1) { round_layers(r, z0, z1, Avx2Row{}); }

}  // namespace cellguard::background::internal::geodesic
#pragma GCC pop_options
