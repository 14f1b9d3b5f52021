#pragma once
// One cycle of evidence-grid fusion (paper §III-C): every sensor's depth frame becomes a
// per-sensor evidence grid through a sensor-specific inverse sensor model, and the grids
// are summed in log-odds, hierarchically (pairs, then pairs of pairs) and in parallel.
//
// Inverse sensor model along each viewing ray with measured z-depth d and hit band
// b(d) = max(k * sigma(d), voxel / 2, band_min_m): free in front of d - b, occupied inside
// [d - b, d + b], no change behind. A pixel with no return (0, NaN, out of range, removed
// by the mixed-pixel filter) says nothing: the space along it stays unknown.
// See docs/fusion.md for the two integrators and the conservative projective rule.
#include <span>

#include "core/bit_grid.hpp"
#include "fusion/fused_grid.hpp"
#include "sensors/depth_frame.hpp"

namespace cellguard::fusion {

// frames[i] is sensor i's frame, or nullptr when sensor i must contribute nothing this
// cycle (missing or stale): space only it sees stays unknown. Uses the integrator named by
// model.config().integrator. Never throws; per-sensor outcomes are in buffers.input(i).
void fuse(const FusionModel& model, std::span<const DepthFrame* const> frames,
          FusionBuffers& buffers, FusedGrid& out);
// The same with an explicit integrator (tests and benchmarks compare the two).
void fuse(const FusionModel& model, std::span<const DepthFrame* const> frames,
          FusionBuffers& buffers, FusedGrid& out, Integrator integrator);

// Occupied: log-odds >= occupied_threshold; free: <= free_threshold; everything else,
// and every voxel no sensor observed, unknown. The three grids partition the volume.
void classify(const FusedGrid& grid, const FusionConfig& config, BitGrid& occupied,
              BitGrid& free_space, BitGrid& unknown);
// Its simple twin, one voxel at a time (tests compare the two).
void classify_reference(const FusedGrid& grid, const FusionConfig& config, BitGrid& occupied,
                        BitGrid& free_space, BitGrid& unknown);

}  // namespace cellguard::fusion
