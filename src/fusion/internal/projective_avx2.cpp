// The per-voxel rule over 8 voxels at a time (AVX2): the window of row_windows and the
// footprint rule of footprint_free (projective_kernel.hpp). Where the footprint's pyramid level, its four
// cells and the summed-area corners are found with a dozen dependent integer steps and eight
// scattered reads per voxel, the scalar rule runs about 12 ns a voxel; here the index
// arithmetic runs in lanes and the reads are gathers. Integer steps and float compares
// only (no FMA: the target is "avx2" alone), so the bits are those of the scalar rule.
#include <immintrin.h>

#include <algorithm>
#include <bit>
#include <cstring>

#include "fusion/internal/band_avx2.hpp"
#include "fusion/internal/projective_kernel.hpp"

namespace cellguard::fusion::internal::projective {

namespace {

// Voxels per batch: a block of 8^3; rows of larger blocks are run in several batches.
constexpr int kBatch = 512;

struct Batch {
  alignas(32) float cx[kBatch + 8], cy[kBatch + 8], cz[kBatch + 8];  // camera-frame voxel centres
  alignas(32) int32_t in[kBatch + 8];  // -1: footprint inside the image; 0: not (or padding)
  int8_t free[kBatch + 8];
};

#define CG_AVX2 CELLGUARD_AVX2

CG_AVX2 inline __m256i load_i(const int32_t* p) { return _mm256_load_si256(reinterpret_cast<const __m256i*>(p)); }

// table[level] per lane, for level in [0, levels): two in-register permutes for up to 16
// levels (a 512 px wide image has 10), a gather beyond.
CG_AVX2 inline __m256i level_lookup(const int32_t* table, int levels, __m256i level) {
  if (levels > 16) return _mm256_i32gather_epi32(table, level, 4);
  const __m256i lo = _mm256_permutevar8x32_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(table)), level);
  const __m256i hi =
      _mm256_permutevar8x32_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(table + 8)), level);
  return _mm256_blendv_epi8(lo, hi, _mm256_cmpgt_epi32(level, _mm256_set1_epi32(7)));
}

// Bit l of the result: voxel at + l is free (footprint_free and inside the image).
template <bool kShareRule>
CG_AVX2 int footprint_mask8(const Kernel& k, const float* cells, const Batch& b, int at) {
  const __m256i zero = _mm256_setzero_si256(), one = _mm256_set1_epi32(1);
  const __m256i on = load_i(b.in + at);
  // row_windows' arithmetic, operation for operation (lanes outside the image may divide by
  // zero: they are masked below).
  const __m256 cx = _mm256_load_ps(b.cx + at), cy = _mm256_load_ps(b.cy + at), cz = _mm256_load_ps(b.cz + at);
  const __m256 hx = _mm256_set1_ps(k.voxel_half.x()), hy = _mm256_set1_ps(k.voxel_half.y());
  const __m256 hz = _mm256_set1_ps(k.voxel_half.z()), half = _mm256_set1_ps(0.5f);
  const __m256 fx = _mm256_set1_ps(k.fx), fy = _mm256_set1_ps(k.fy);
  const __m256 abs_mask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  const __m256 inv_z = _mm256_div_ps(_mm256_set1_ps(1.0f), cz);
  const __m256 inv_n = _mm256_div_ps(_mm256_set1_ps(1.0f), _mm256_sub_ps(cz, hz));
  const __m256 xz = _mm256_mul_ps(cx, inv_z), yz = _mm256_mul_ps(cy, inv_z);
  const __m256 u = _mm256_add_ps(_mm256_mul_ps(fx, xz), _mm256_set1_ps(k.cx));
  const __m256 v = _mm256_add_ps(_mm256_mul_ps(fy, yz), _mm256_set1_ps(k.cy));
  const __m256 du =
      _mm256_mul_ps(_mm256_mul_ps(fx, _mm256_add_ps(hx, _mm256_mul_ps(_mm256_and_ps(xz, abs_mask), hz))), inv_n);
  const __m256 dv =
      _mm256_mul_ps(_mm256_mul_ps(fy, _mm256_add_ps(hy, _mm256_mul_ps(_mm256_and_ps(yz, abs_mask), hz))), inv_n);
  const __m256 zfar = _mm256_add_ps(cz, hz);
  // Lanes outside the image read pixel 0, as in the scalar pass.
  const __m256i x0 = _mm256_and_si256(on, _mm256_cvttps_epi32(_mm256_add_ps(_mm256_sub_ps(u, du), half)));
  const __m256i x1 = _mm256_and_si256(on, _mm256_cvttps_epi32(_mm256_add_ps(_mm256_add_ps(u, du), half)));
  const __m256i y0 = _mm256_and_si256(on, _mm256_cvttps_epi32(_mm256_add_ps(_mm256_sub_ps(v, dv), half)));
  const __m256i y1 = _mm256_and_si256(on, _mm256_cvttps_epi32(_mm256_add_ps(_mm256_add_ps(v, dv), half)));
  const __m256i dx = _mm256_sub_epi32(x1, x0), dy = _mm256_sub_epi32(y1, y0);
  // bit_width(m) for 0 <= m < 2^24: the exponent of float(m) plus one (m = 0 gives -126,
  // and s0 is 0 either way).
  const __m256i m = _mm256_max_epi32(dx, dy);
  const __m256i width =
      _mm256_sub_epi32(_mm256_srli_epi32(_mm256_castps_si256(_mm256_cvtepi32_ps(m)), 23), _mm256_set1_epi32(126));
  const __m256i s0 = _mm256_max_epi32(zero, _mm256_sub_epi32(width, _mm256_set1_epi32(2)));
  const __m256i three = _mm256_set1_epi32(3);
  const __m256i wide =
      _mm256_or_si256(_mm256_cmpgt_epi32(_mm256_sub_epi32(_mm256_srlv_epi32(x1, s0), _mm256_srlv_epi32(x0, s0)), three),
                      _mm256_cmpgt_epi32(_mm256_sub_epi32(_mm256_srlv_epi32(y1, s0), _mm256_srlv_epi32(y0, s0)), three));
  const __m256i s1 = _mm256_sub_epi32(s0, wide);  // wide is -1 where the footprint spans > 3 cells
  const __m256i one_pixel = _mm256_and_si256(_mm256_cmpeq_epi32(x0, x1), _mm256_cmpeq_epi32(y0, y1));
  const __m256i level = _mm256_andnot_si256(
      one_pixel, _mm256_min_epi32(_mm256_add_epi32(s1, one), _mm256_set1_epi32(k.levels - 1)));
  const __m256i s = _mm256_max_epi32(_mm256_sub_epi32(level, one), zero);
  const __m256i w = level_lookup(k.level_width32.data(), k.levels, level);
  const __m256i off = level_lookup(k.level_offset32.data(), k.levels, level);
  const __m256i ia = _mm256_srlv_epi32(x0, s);
  const __m256i ib = _mm256_max_epi32(ia, _mm256_sub_epi32(_mm256_srlv_epi32(x1, s), one));
  const __m256i ja = _mm256_srlv_epi32(y0, s);
  const __m256i jb = _mm256_max_epi32(ja, _mm256_sub_epi32(_mm256_srlv_epi32(y1, s), one));
  const __m256i ra = _mm256_add_epi32(off, _mm256_mullo_epi32(ja, w));
  const __m256i rb = _mm256_add_epi32(off, _mm256_mullo_epi32(jb, w));
  const __m256 lim = _mm256_min_ps(_mm256_min_ps(_mm256_i32gather_ps(cells, _mm256_add_epi32(ra, ia), 4),
                                                 _mm256_i32gather_ps(cells, _mm256_add_epi32(ra, ib), 4)),
                                   _mm256_min_ps(_mm256_i32gather_ps(cells, _mm256_add_epi32(rb, ia), 4),
                                                 _mm256_i32gather_ps(cells, _mm256_add_epi32(rb, ib), 4)));
  __m256 ok = _mm256_and_ps(_mm256_castsi256_ps(on), _mm256_cmp_ps(zfar, lim, _CMP_LT_OQ));
  // Most undecided voxels lie behind a surface: skip the return counts when none is free.
  if (_mm256_testz_ps(ok, ok)) return 0;
  if constexpr (kShareRule) {
    // returns_in over [x0, x1] x [y0, y1] from the summed-area table (W + 1 columns).
    const __m256i W1 = _mm256_set1_epi32(k.W + 1);
    const __m256i top = _mm256_mullo_epi32(y0, W1), bottom = _mm256_mullo_epi32(_mm256_add_epi32(y1, one), W1);
    const __m256i right = _mm256_add_epi32(x1, one);
    const int* sat = k.returns_sat;
    const __m256i returns = _mm256_add_epi32(
        _mm256_sub_epi32(_mm256_sub_epi32(_mm256_i32gather_epi32(sat, _mm256_add_epi32(bottom, right), 4),
                                          _mm256_i32gather_epi32(sat, _mm256_add_epi32(top, right), 4)),
                         _mm256_i32gather_epi32(sat, _mm256_add_epi32(bottom, x0), 4)),
        _mm256_i32gather_epi32(sat, _mm256_add_epi32(top, x0), 4));
    const __m256i pixels = _mm256_mullo_epi32(_mm256_add_epi32(dx, one), _mm256_add_epi32(dy, one));
    const __m256 enough = _mm256_cmp_ps(_mm256_cvtepi32_ps(returns),
                                        _mm256_mul_ps(_mm256_set1_ps(k.min_share), _mm256_cvtepi32_ps(pixels)),
                                        _CMP_GE_OQ);
    ok = _mm256_and_ps(ok, _mm256_and_ps(enough, _mm256_castsi256_ps(_mm256_cmpgt_epi32(returns, zero))));
  }
  return _mm256_movemask_ps(ok);
}

// Decides the batch's voxels and writes its rows.
struct Row {
  int8_t* voxels;
  int at;
};

template <bool kShareRule>
CG_AVX2 void flush(const Kernel& k, Batch& b, int count, const Row* rows, int n_rows, int n, int8_t free_units) {
  const float* cells = kShareRule ? k.free_returns_pyr.cells : k.free_pyr.cells;
  // Padding lanes up to the next multiple of 8: outside, pixel 0 (the arrays hold 8 more).
  const __m256 zero = _mm256_setzero_ps();
  for (float* a : {b.cx, b.cy, b.cz}) _mm256_storeu_ps(a + count, zero);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.in + count), _mm256_setzero_si256());
  for (int at = 0; at < count; at += 8) {
    const int mask = footprint_mask8<kShareRule>(k, cells, b, at);
    for (int l = 0; l < 8; ++l) b.free[at + l] = int8_t((mask >> l) & 1);
  }
  for (int r = 0; r < n_rows; ++r)
    for (int i = 0; i < n; ++i) rows[r].voxels[i] = int8_t(free_units & -b.free[rows[r].at + i]);
}

}  // namespace

template <bool kShareRule>
CG_AVX2 void per_voxel_block_avx2(const GridGeometry& g, const Kernel& k, const BitGrid& inside, const BlockSpan& s,
                                  int8_t free_units, int8_t* ev) {
  Batch b;
  Row rows[kBatch];
  int count = 0, n_rows = 0;
  const int n = s.hi.x() - s.lo.x();
  for (int z = s.lo.z(); z < s.hi.z(); ++z)
    for (int y = s.lo.y(); y < s.hi.y(); ++y) {
      int8_t* row = ev + g.index(s.lo.x(), y, z);
      const uint64_t bits = row_inside_bits(inside, s, y, z);
      if (!bits) {
        std::memset(row, 0, size_t(n));
        continue;
      }
      if (count + n > kBatch) {
        flush<kShareRule>(k, b, count, rows, n_rows, n, free_units);
        count = n_rows = 0;
      }
      const int len = 64 - std::countl_zero(bits);  // voxels [0, len) need their centre
      Vec3f c = row_start(k, s.lo.x(), y, z);  // stepped as row_windows steps it
      for (int i = 0; i < len; ++i, c += k.ex) b.cx[count + i] = c.x(), b.cy[count + i] = c.y(), b.cz[count + i] = c.z();
      for (int i = len; i < n; ++i) b.cx[count + i] = b.cy[count + i] = b.cz[count + i] = 0.0f;
      for (int i = 0; i < n; ++i) b.in[count + i] = -int32_t((bits >> i) & 1);
      rows[n_rows++] = {row, count};
      count += n;
    }
  if (n_rows) flush<kShareRule>(k, b, count, rows, n_rows, n, free_units);
}

// splat_setup (projective_kernel.hpp) 8 pixels at a time: the band table read by a gather,
// the ray, its norm (ray_norm), the sample count and spacing with the scalar set-up's
// operations in the same order, so the same floats; with a square root and a division per
// pixel, the scalar set-up was about half of the splat. Lanes past the row's end get count 0.
CG_AVX2 void splat_setup_avx2(const SplatRow& row, int u0, SplatChunk& c) {
  const SensorFusionModel& s = row.s;
  c.pixels = std::min(SplatChunk::kPixels, s.width - u0);
  const float* depth = row.depth + u0;
  const __m256 zero = _mm256_setzero_ps(), two = _mm256_set1_ps(2.0f);
  const __m256i one = _mm256_set1_epi32(1), two_i = _mm256_set1_epi32(2);
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256 bx = _mm256_set1_ps(row.row_base.x()), by = _mm256_set1_ps(row.row_base.y()),
               bz = _mm256_set1_ps(row.row_base.z());
  const __m256 dx = _mm256_set1_ps(row.du.x()), dy = _mm256_set1_ps(row.du.y()), dz = _mm256_set1_ps(row.du.z());
  for (int k = 0; k < c.pixels; k += 8) {
    const __m256i live = _mm256_cmpgt_epi32(_mm256_set1_epi32(c.pixels - k), lane);
    const __m256 d = _mm256_maskload_ps(depth + k, live);
    const __m256 hit = _mm256_cmp_ps(d, zero, _CMP_GT_OQ);
    const __m256 b = band_lookup8(s.band, d, hit);
    const __m256 col = _mm256_sub_ps(_mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(u0 + k), lane)),
                                     _mm256_set1_ps(s.cx));
    const __m256 rx = _mm256_add_ps(bx, _mm256_mul_ps(dx, col));
    const __m256 ry = _mm256_add_ps(by, _mm256_mul_ps(dy, col));
    const __m256 rz = _mm256_add_ps(bz, _mm256_mul_ps(dz, col));
    const __m256 norm = _mm256_sqrt_ps(
        _mm256_add_ps(_mm256_mul_ps(rx, rx), _mm256_add_ps(_mm256_mul_ps(ry, ry), _mm256_mul_ps(rz, rz))));
    const __m256 width = _mm256_mul_ps(two, b);
    const __m256i n = _mm256_add_epi32(_mm256_cvttps_epi32(_mm256_mul_ps(width, norm)), two_i);
    _mm256_store_ps(c.band + k, b);
    _mm256_store_ps(c.rx + k, rx);
    _mm256_store_ps(c.ry + k, ry);
    _mm256_store_ps(c.rz + k, rz);
    _mm256_store_ps(c.t0 + k, _mm256_sub_ps(d, b));
    _mm256_store_ps(c.dz + k, _mm256_div_ps(width, _mm256_cvtepi32_ps(_mm256_sub_epi32(n, one))));
    _mm256_store_si256(reinterpret_cast<__m256i*>(c.count + k), _mm256_and_si256(_mm256_castps_si256(hit), n));
  }
}

CG_AVX2 void splat_row_avx2(const FusionModel& m, int sensor, int v, SensorBuffers& buf) {
  const SplatRow row(m, sensor, v, buf);
  const GridGeometry& g = row.g;
  const __m256i minus_one = _mm256_set1_epi32(-1);
  const __m256i nx = _mm256_set1_epi32(g.nx()), ny = _mm256_set1_epi32(g.ny()), nz = _mm256_set1_epi32(g.nz());
  const __m256i bdx = _mm256_set1_epi32(int32_t(row.bdx)), bdy = _mm256_set1_epi32(int32_t(row.bdy));
  const __m128i shift = _mm_cvtsi32_si128(row.shift);
  const __m256 eye_x = _mm256_set1_ps(row.eye_g.x()), eye_y = _mm256_set1_ps(row.eye_g.y()),
               eye_z = _mm256_set1_ps(row.eye_g.z());
  const int8_t occupied = row.s.occupied_units;
  alignas(32) int32_t voxel[8], block[8];
  SplatChunk c;
  for (int u0 = 0; u0 < row.s.width; u0 += SplatChunk::kPixels) {
    splat_setup_avx2(row, u0, c);  // kPixels is a multiple of 8
    for (int k = 0; k < c.pixels; k += 8) {
      const __m256i count = load_i(c.count + k);
      int most = 0;
      for (int l = 0; l < 8; ++l) most = std::max(most, c.count[k + l]);
      const __m256 rx = _mm256_load_ps(c.rx + k), ry = _mm256_load_ps(c.ry + k), rz = _mm256_load_ps(c.rz + k);
      const __m256 t0 = _mm256_load_ps(c.t0 + k), dz = _mm256_load_ps(c.dz + k);
      for (int i = 0; i < most; ++i) {
        // mark_sample's arithmetic: p = eye_g + r * (t0 + dz * i), floored.
        const __m256 t = _mm256_add_ps(t0, _mm256_mul_ps(dz, _mm256_set1_ps(float(i))));
        const __m256i x = _mm256_cvttps_epi32(_mm256_floor_ps(_mm256_add_ps(eye_x, _mm256_mul_ps(rx, t))));
        const __m256i y = _mm256_cvttps_epi32(_mm256_floor_ps(_mm256_add_ps(eye_y, _mm256_mul_ps(ry, t))));
        const __m256i z = _mm256_cvttps_epi32(_mm256_floor_ps(_mm256_add_ps(eye_z, _mm256_mul_ps(rz, t))));
        const __m256i in_x = _mm256_and_si256(_mm256_cmpgt_epi32(x, minus_one), _mm256_cmpgt_epi32(nx, x));
        const __m256i in_y = _mm256_and_si256(_mm256_cmpgt_epi32(y, minus_one), _mm256_cmpgt_epi32(ny, y));
        const __m256i in_z = _mm256_and_si256(_mm256_cmpgt_epi32(z, minus_one), _mm256_cmpgt_epi32(nz, z));
        const __m256i live = _mm256_cmpgt_epi32(count, _mm256_set1_epi32(i));
        unsigned mask = unsigned(_mm256_movemask_ps(
            _mm256_castsi256_ps(_mm256_and_si256(_mm256_and_si256(in_x, in_y), _mm256_and_si256(in_z, live)))));
        if (!mask) continue;
        _mm256_store_si256(reinterpret_cast<__m256i*>(voxel),
                           _mm256_add_epi32(x, _mm256_mullo_epi32(nx, _mm256_add_epi32(y, _mm256_mullo_epi32(ny, z)))));
        const __m256i bx = _mm256_srl_epi32(x, shift), by = _mm256_srl_epi32(y, shift), bz = _mm256_srl_epi32(z, shift);
        _mm256_store_si256(reinterpret_cast<__m256i*>(block),
                           _mm256_add_epi32(bx, _mm256_mullo_epi32(bdx, _mm256_add_epi32(by, _mm256_mullo_epi32(bdy, bz)))));
        for (; mask; mask &= mask - 1) {
          const int l = std::countr_zero(mask);
          std::atomic_ref<int8_t>(row.ev[voxel[l]]).store(occupied, std::memory_order_relaxed);
          std::atomic_ref<uint8_t>(row.states[block[l]]).store(uint8_t(BlockState::mixed), std::memory_order_relaxed);
        }
      }
    }
  }
}

template void per_voxel_block_avx2<true>(const GridGeometry&, const Kernel&, const BitGrid&, const BlockSpan&, int8_t,
                                         int8_t*);
template void per_voxel_block_avx2<false>(const GridGeometry&, const Kernel&, const BitGrid&, const BlockSpan&, int8_t,
                                          int8_t*);

}  // namespace cellguard::fusion::internal::projective
