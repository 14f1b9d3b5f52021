#pragma once
// The fused evidence grid (the output of a cycle's fusion) and the per-cycle scratch
// buffers fusion writes into. Both are allocated once, at start-up, for one FusionModel;
// fuse() then allocates nothing.
#include <cstdint>
#include <vector>

#include "core/grid.hpp"
#include "core/image.hpp"
#include "fusion/fusion_model.hpp"

namespace cellguard::fusion {

struct FusedGrid {
  FusedGrid() = default;
  explicit FusedGrid(const GridGeometry& g) : log_odds(g, 0.0f), observed_count(g, 0) {}
  explicit FusedGrid(const FusionModel& m) : FusedGrid(m.grid()) {}
  const GridGeometry& geometry() const { return log_odds.geometry(); }

  Grid<float> log_odds;           // clamped sum over sensors; exactly 0 = unknown (p = 0.5)
  Grid<uint8_t> observed_count;   // sensors whose evidence for the voxel was not unknown
};

// What fuse() did with a sensor's input this cycle.
enum class SensorInput : uint8_t {
  fused,         // the frame was integrated
  missing,       // frames[i] was nullptr (or the span was shorter): contributes nothing
  bad_size,      // depth image size differs from the configuration: ignored
  wrong_sensor,  // frame.sensor names another sensor: ignored
};

// The uniform content of a block of a sensor's evidence grid, so unchanged blocks are not
// rewritten every cycle (internal/projective.cpp).
enum class BlockState : uint8_t { unknown = 0, free = 1, mixed = 2 };

struct SensorBuffers {
  Image<float> filtered_m;        // after the mixed-pixel filter (range cameras)
  Image<float> depth_m;           // what was integrated: rectified, 0 = no valid return
  std::vector<float> free_limit;  // pyramid of min(d - band) (0 for no return)
  std::vector<float> occ_limit;   // pyramid of max(d + band) (0 for no return)
  // free_min_return_share < 1 only: pyramid of min(d - band) (+inf for no return) and the
  // summed-area table of pixels with a return ((W + 1) x (H + 1), exact window counts).
  std::vector<float> free_limit_returns;
  std::vector<int32_t> returns_sat;
  Grid<int8_t> evidence;          // per-sensor evidence grid, evidence units (1/32 log-odds)
  std::vector<uint8_t> block_state;  // BlockState per block of `evidence`
  SensorInput input = SensorInput::missing;
  int64_t mixed_pixels_removed = 0;
  int64_t valid_pixels = 0;
};

class FusionBuffers {
 public:
  explicit FusionBuffers(const FusionModel& model);
  int sensor_count() const { return int(sensors.size()); }
  // Sensor i's evidence grid from the last fuse() in which it took part.
  const Grid<int8_t>& evidence(int i) const { return sensors[size_t(i)].evidence; }
  SensorInput input(int i) const { return sensors[size_t(i)].input; }
  int64_t memory_bytes() const;

  std::vector<SensorBuffers> sensors;
};

}  // namespace cellguard::fusion
