// Fusion of the per-sensor evidence grids (paper §III-C): log-odds add, so agreeing
// sensors reinforce and disagreeing ones cancel towards unknown. The sum runs
// hierarchically as the paper describes (pairs of grids, then pairs of pairs, ...) over
// chunks of voxels in parallel. The evidence is integer (1/32 log-odds units), so any
// order or grouping gives the same bits; the clamp is applied once, to the total.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>

#include "fusion/internal/integrators.hpp"

namespace cellguard::fusion::internal {
namespace {

constexpr int64_t kChunk = 512;

void combine_chunk(std::span<const int8_t* const> inputs, int64_t begin, int64_t n, float lo, float hi,
                   float* out, uint8_t* count) {
  // Level 1: pairs of sensor grids into int16 partial sums.
  std::array<std::array<int16_t, kChunk>, (kMaxSensors + 1) / 2> sums;
  std::array<uint8_t, kChunk> seen{};
  const size_t n_in = inputs.size();
  size_t groups = 0;
  for (size_t i = 0; i < n_in; i += 2, ++groups) {
    int16_t* s = sums[groups].data();
    const int8_t* a = inputs[i] + begin;
    if (i + 1 < n_in) {
      const int8_t* b = inputs[i + 1] + begin;
      for (int64_t k = 0; k < n; ++k) {
        s[k] = int16_t(a[k] + b[k]);
        seen[size_t(k)] = uint8_t(seen[size_t(k)] + (a[k] != 0) + (b[k] != 0));
      }
    } else {
      for (int64_t k = 0; k < n; ++k) {
        s[k] = a[k];
        seen[size_t(k)] = uint8_t(seen[size_t(k)] + (a[k] != 0));
      }
    }
  }
  // Higher levels: pairs of groups, in place, until one remains.
  while (groups > 1) {
    size_t next = 0;
    for (size_t i = 0; i < groups; i += 2, ++next) {
      int16_t* dst = sums[next].data();
      const int16_t* a = sums[i].data();
      if (i + 1 < groups) {
        const int16_t* b = sums[i + 1].data();
        for (int64_t k = 0; k < n; ++k) dst[k] = int16_t(a[k] + b[k]);
      } else if (dst != a) {
        std::copy(a, a + n, dst);
      }
    }
    groups = next;
  }
  const float scale = 1.0f / kEvidenceUnitsPerLogOdds;
  for (int64_t k = 0; k < n; ++k) {
    const float l = groups ? float(sums[0][size_t(k)]) * scale : 0.0f;
    out[k] = std::clamp(l, lo, hi);
    count[k] = seen[size_t(k)];
  }
}

}  // namespace

void combine(const FusionModel& m, std::span<const int> active, const FusionBuffers& buffers, FusedGrid& out) {
  std::array<const int8_t*, kMaxSensors> inputs{};
  for (size_t a = 0; a < active.size(); ++a) inputs[a] = buffers.sensors[size_t(active[a])].evidence.data();
  const std::span<const int8_t* const> in(inputs.data(), active.size());
  const float lo = float(m.config().clamp_min), hi = float(m.config().clamp_max);
  const int64_t n = m.grid().voxel_count();
  float* l = out.log_odds.data();
  uint8_t* c = out.observed_count.data();
  tbb::parallel_for(tbb::blocked_range<int64_t>(0, (n + kChunk - 1) / kChunk, 16), [&](const auto& r) {
    for (int64_t ch = r.begin(); ch != r.end(); ++ch) {
      const int64_t b = ch * kChunk;
      const int64_t len = std::min(kChunk, n - b);
      combine_chunk(in, b, len, lo, hi, l + b, c + b);
    }
  });
}

}  // namespace cellguard::fusion::internal
