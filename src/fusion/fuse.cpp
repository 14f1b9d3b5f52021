#include "fusion/fuse.hpp"

#include <tbb/parallel_for.h>

#include <immintrin.h>

#include <algorithm>
#include <array>

#include "fusion/internal/integrators.hpp"

namespace cellguard::fusion {

FusionBuffers::FusionBuffers(const FusionModel& m) : sensors(size_t(m.sensor_count())) {
  for (int i = 0; i < m.sensor_count(); ++i) {
    const SensorFusionModel& s = m.sensor(i);
    SensorBuffers& b = sensors[size_t(i)];
    if (s.filter_mixed_pixels) b.filtered_m = Image<float>(s.width, s.height);
    b.depth_m = Image<float>(s.width, s.height);
    b.free_limit.assign(size_t(s.pyramid.cells), 0.0f);
    b.occ_limit.assign(size_t(s.pyramid.cells), 0.0f);
    if (m.config().free_min_return_share < 1.0) {
      b.free_limit_returns.assign(size_t(s.pyramid.cells), 0.0f);
      b.returns_sat.assign(size_t(s.width + 1) * size_t(s.height + 1), 0);
    }
    b.evidence = Grid<int8_t>(m.grid(), 0);
    b.block_state.assign(size_t(m.block_count()), uint8_t(BlockState::unknown));
  }
}

int64_t FusionBuffers::memory_bytes() const {
  int64_t bytes = 0;
  for (const auto& b : sensors)
    bytes += (b.filtered_m.size() + b.depth_m.size()) * int64_t(sizeof(float)) +
             int64_t(b.free_limit.size() + b.occ_limit.size() + b.free_limit_returns.size()) * int64_t(sizeof(float)) +
             int64_t(b.returns_sat.size()) * int64_t(sizeof(int32_t)) +
             b.evidence.size() + int64_t(b.block_state.size());
  return bytes;
}

namespace {

SensorInput check_frame(const SensorFusionModel& s, int index, const DepthFrame* f) {
  if (!f) return SensorInput::missing;
  if (f->sensor >= 0 && f->sensor != index) return SensorInput::wrong_sensor;
  if (f->depth_m.width() != s.width || f->depth_m.height() != s.height) return SensorInput::bad_size;
  return SensorInput::fused;
}

}  // namespace

void fuse(const FusionModel& model, std::span<const DepthFrame* const> frames, FusionBuffers& buffers,
          FusedGrid& out) {
  fuse(model, frames, buffers, out, model.config().integrator);
}

void fuse(const FusionModel& model, std::span<const DepthFrame* const> frames, FusionBuffers& buffers,
          FusedGrid& out, Integrator integrator) {
  std::array<int, kMaxSensors> active_ids{};
  size_t n_active = 0;
  for (int i = 0; i < model.sensor_count(); ++i) {
    const DepthFrame* f = size_t(i) < frames.size() ? frames[size_t(i)] : nullptr;
    SensorBuffers& b = buffers.sensors[size_t(i)];
    b.input = check_frame(model.sensor(i), i, f);
    if (b.input == SensorInput::fused) active_ids[n_active++] = i;
  }
  const std::span<const int> active(active_ids.data(), n_active);
  tbb::parallel_for(size_t(0), n_active, [&](size_t a) {
    const int i = active[a];
    internal::preprocess(model.sensor(i), *frames[size_t(i)], buffers.sensors[size_t(i)]);
  });
  if (integrator == Integrator::raycast)
    internal::integrate_raycast(model, active, buffers);
  else
    internal::integrate_projective(model, active, buffers);
  internal::combine(model, active, buffers, out);
}

namespace {

// Voxels [x0, x0 + n) of one row: bit b set where voxel x0 + b is observed and at or past
// the threshold (the reference rule, one voxel at a time).
void classify_bits(const float* l, const uint8_t* c, int x0, int n, float occ_t, float free_t, uint64_t& ow,
                   uint64_t& fw) {
  ow = fw = 0;
  for (int b = 0; b < n; ++b) {
    const bool seen = c[x0 + b] != 0;
    ow |= uint64_t(seen && l[x0 + b] >= occ_t) << b;
    fw |= uint64_t(seen && l[x0 + b] <= free_t) << b;
  }
}

// The same for 64 voxels with SSE compares and movemasks (x86-64-v2 has SSE4.2): ordered
// compares, so NaN is neither, as in the scalar rule.
void classify_bits64(const float* l, const uint8_t* c, float occ_t, float free_t, uint64_t& ow, uint64_t& fw) {
  const __m128 ot = _mm_set1_ps(occ_t), ft = _mm_set1_ps(free_t);
  uint64_t o = 0, f = 0, unseen = 0;
  for (int q = 0; q < 4; ++q) {
    const __m128i cc = _mm_loadu_si128(reinterpret_cast<const __m128i*>(c + 16 * q));
    unseen |= uint64_t(unsigned(_mm_movemask_epi8(_mm_cmpeq_epi8(cc, _mm_setzero_si128())))) << (16 * q);
  }
  for (int q = 0; q < 16; ++q) {
    const __m128 v = _mm_loadu_ps(l + 4 * q);
    o |= uint64_t(unsigned(_mm_movemask_ps(_mm_cmpge_ps(v, ot)))) << (4 * q);
    f |= uint64_t(unsigned(_mm_movemask_ps(_mm_cmple_ps(v, ft)))) << (4 * q);
  }
  ow = o & ~unseen;
  fw = f & ~unseen;
}

void classify_rows(const FusedGrid& grid, const FusionConfig& config, BitGrid& occupied, BitGrid& free_space,
                   BitGrid& unknown, bool fast) {
  const GridGeometry& g = grid.geometry();
  const float occ_t = float(config.occupied_threshold), free_t = float(config.free_threshold);
  const int nx = g.nx(), words = occupied.words_per_row();
  tbb::parallel_for(0, g.nz(), [&](int z) {
    for (int y = 0; y < g.ny(); ++y) {
      const float* l = grid.log_odds.data() + g.index(0, y, z);
      const uint8_t* c = grid.observed_count.data() + g.index(0, y, z);
      uint64_t* o = occupied.row(y, z);
      uint64_t* f = free_space.row(y, z);
      uint64_t* u = unknown.row(y, z);
      for (int w = 0; w < words; ++w) {
        const int x0 = w * 64, n = std::min(64, nx - x0);
        if (fast && n == 64)
          classify_bits64(l + x0, c + x0, occ_t, free_t, o[w], f[w]);
        else
          classify_bits(l, c, x0, n, occ_t, free_t, o[w], f[w]);
        u[w] = ~(o[w] | f[w]) & unknown.row_word_mask(w);
      }
    }
  });
}

}  // namespace

void classify(const FusedGrid& grid, const FusionConfig& config, BitGrid& occupied, BitGrid& free_space,
              BitGrid& unknown) {
  classify_rows(grid, config, occupied, free_space, unknown, true);
}

void classify_reference(const FusedGrid& grid, const FusionConfig& config, BitGrid& occupied, BitGrid& free_space,
                        BitGrid& unknown) {
  classify_rows(grid, config, occupied, free_space, unknown, false);
}

}  // namespace cellguard::fusion
