#pragma once
// The immutable description of evidence-grid fusion for one workcell (paper §III-C):
// grid geometry, per-sensor projection parameters, hit-band tables and thresholds. Built
// once at start-up from the WorkcellConfig; the cycle (fuse.hpp) only reads it.
//
// Per-sensor evidence is stored as int8 in units of 1/32 log-odds ("evidence units"), so
// that summing the grids of several sensors is exact integer arithmetic: the fused grid is
// bit-identical whatever the order or grouping of the sum (the paper's hierarchical,
// parallel fusion). The configured log-odds are rounded to the nearest unit (0.85 -> 27/32
// = 0.84375, -0.4 -> -13/32 = -0.40625).
#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "core/bit_grid.hpp"
#include "core/grid_geometry.hpp"
#include "core/workcell_config.hpp"
#include "sensors/mixed_pixel_filter.hpp"
#include "sensors/point_cloud.hpp"

namespace cellguard::fusion {

inline constexpr float kEvidenceUnitsPerLogOdds = 32.0f;
inline constexpr int kMaxSensors = 64;

// Rounds log-odds to evidence units; throws ConfigError naming `field` when the value is
// zero after rounding or does not fit an int8 (|log-odds| > 127/32).
int8_t to_evidence_units(double log_odds, std::string_view field);

struct FusionModelOptions {
  // Hit band half-width b(d) = max(band_sigmas * depth_sigma_m(d), voxel/2, band_min_m).
  double band_sigmas = 2.0;
  // Edge of the blocks the projective integrator classifies whole (power of two);
  // 0 = automatic (4 voxels).
  int block_voxels = 0;
  MixedPixelFilterParams mixed_pixel;
  double band_table_step_m = 0.002;
};

// Hit-band half-width as a function of measured depth, tabulated from depth_sigma_m
// (sensors/noise_model.hpp, the simulator's own noise model) so that the two never drift
// apart. Each entry holds the largest band of its depth step (conservative).
class BandTable {
 public:
  BandTable() = default;
  BandTable(const SensorConfig& s, double band_sigmas, double min_band_m, double step_m);
  float operator()(float depth_m) const {
    const float f = depth_m * inv_step_;
    const int i = f < float(last_) ? int(f) + 1 : last_;
    return table_[size_t(i)];
  }
  float max_band_m() const { return table_.empty() ? 0.0f : table_.back(); }
  // The lookup's pieces, for the AVX2 kernels that gather from the table.
  float inv_step() const { return inv_step_; }
  int last() const { return last_; }
  const float* data() const { return table_.data(); }

 private:
  float inv_step_ = 1.0f;
  int last_ = 0;
  std::vector<float> table_;
};

// Levels of a depth min/max pyramid over a W x H image (internal/depth_pyramid.hpp).
// Level 0 is the image itself; level k >= 1 has stride 2^(k-1) and window 2^k pixels, so
// any footprint of w pixels lies inside one cell of level bit_width(w - 2) + 1.
struct PyramidLayout {
  std::vector<int> width, height;
  std::vector<int64_t> offset;
  int64_t cells = 0;
  int levels() const { return int(width.size()); }
};

// The projective integrator's static view of the grid from one sensor: sensors do not
// move, so what a block or voxel projects to is computed once, with the model
// (internal/projective.cpp, the same arithmetic the per-cycle reference rule uses).
struct ProjectiveView {
  enum class Reach : uint8_t {
    outside,       // behind the camera or outside the field of view: always unknown
    camera_plane,  // reaches the image plane: always decided voxel by voxel
    in_view,
  };
  struct Block {
    float z_near = 0, z_far = 0;        // camera-frame depth of its near and far side
    std::array<int32_t, 4> cells{};     // pyramid cells covering its footprint (clipped to the image)
    Reach reach = Reach::outside;
    bool inside = false;                // the footprint lies entirely inside the image
  };
  std::vector<Block> blocks;            // per block of the model
  // Voxels whose footprint lies inside the image (and in front of the image plane): the
  // only ones the per-voxel rule can free.
  BitGrid voxel_inside;
};

// Everything the integrators need about one sensor, in float for the kernels.
struct SensorFusionModel {
  SensorConfig config;
  int width = 0, height = 0;
  float fx = 0, fy = 0, cx = 0, cy = 0;
  DepthRange range;
  Eigen::Matrix3f R_sensor_world;   // p_sensor = R_sensor_world * p_world + t_sensor_world
  Vec3f t_sensor_world;
  Eigen::Matrix3f R_world_sensor;
  Vec3f eye_world_m;                // centre of projection
  Vec3f voxel_half_extent;          // half extents of a voxel along the sensor's x, y, z axes
  BandTable band;
  int8_t free_units = 0;            // evidence in front of the hit band
  int8_t occupied_units = 0;        // evidence inside the hit band
  bool filter_mixed_pixels = false;
  MixedPixelFilterParams mixed_pixel;
  // Distortion: nearest-neighbour map from each pixel of an ideal pinhole image (same
  // size and fx fy cx cy) to the raw pixel it shows, -1 outside. Empty: no distortion.
  std::vector<int32_t> rectify_map;
  PyramidLayout pyramid;
  ProjectiveView projective;
};

class FusionModel {
 public:
  // Throws ConfigError for unusable fusion parameters (names the field).
  explicit FusionModel(const WorkcellConfig& cfg, const FusionModelOptions& options = {});

  const GridGeometry& grid() const { return grid_; }
  const FusionConfig& config() const { return config_; }
  const FusionModelOptions& options() const { return options_; }
  int sensor_count() const { return int(sensors_.size()); }
  const SensorFusionModel& sensor(int i) const { return sensors_[size_t(i)]; }

  // Blocks of block_voxels()^3 voxels (partial at the far grid edges), x fastest.
  int block_voxels() const { return block_voxels_; }
  int block_shift() const { return block_shift_; }
  const Vec3i& block_dims() const { return block_dims_; }
  int64_t block_count() const { return int64_t(block_dims_.x()) * block_dims_.y() * block_dims_.z(); }
  Vec3i block_coords(int64_t b) const {
    const int64_t plane = int64_t(block_dims_.x()) * block_dims_.y();
    const int z = int(b / plane);
    const int64_t r = b - plane * z;
    return {int(r % block_dims_.x()), int(r / block_dims_.x()), z};
  }
  // World-frame centre and half extents of block b.
  const Vec3f& block_center_world(int64_t b) const { return block_center_[size_t(b)]; }
  const Vec3f& block_half_extent_world(int64_t b) const { return block_half_[size_t(b)]; }

 private:
  GridGeometry grid_;
  FusionConfig config_;
  FusionModelOptions options_;
  std::vector<SensorFusionModel> sensors_;
  int block_voxels_ = 4;
  int block_shift_ = 2;
  Vec3i block_dims_ = Vec3i::Zero();
  std::vector<Vec3f> block_center_;
  std::vector<Vec3f> block_half_;
};

}  // namespace cellguard::fusion
