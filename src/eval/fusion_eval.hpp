#pragma once
// `cellguard eval fusion` (paper §IV-B, Fig. 10 and 11): a box on a cart pulled along a
// straight track through the default testbed (its four sensors and bounds; no robot, as in
// the paper's fusion experiment). Static: ten positions 30 cm apart, each held for a while;
// moving: the cart at 30 cm/s. Every cycle the four frames are fused and the occupied
// voxels near the box are compared with the ideal voxelized box by the paper's measure
// (eval/accuracy.hpp).
//
// What is compared:
//   model   the box's visible shell: voxels whose centre lies inside the box and that are
//           on a side or the top layer of that voxel set (the bottom rests on the cart and
//           no sensor can see it; sensors see surfaces, so the interior is unknown, never
//           occupied, and a solid model would count it as missed)
//   sensor  fused occupied voxels in the region of interest
//   region  voxels within 3 voxels (chessboard) of the model's voxel box, above the cart
//           top: the rest of the scene (floor, frame, the cart itself) is removed by this
//           region of interest, not by background subtraction
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/workcell_config.hpp"
#include "eval/accuracy.hpp"

namespace cellguard::eval {

struct FusionEvalOptions {
  bool quick = false;
  uint64_t seed = 1;
  int positions = 10;
  int first_position = 0;       // skip the static positions before this one (tests)
  double spacing_m = 0.30;
  double static_s = 0;          // per position; 0: 10 s full, 0.3 s quick (paper: 10 s)
  // Cycles evaluated per static position, spread evenly over static_s (the box does not
  // move: the samples differ only in sensor noise; rendering every cycle of 10 s at ten
  // positions would take this 2-core machine half an hour). 0: 10 full, 2 quick.
  int static_samples = 0;
  int moving_step = 0;          // evaluate every n-th cycle of the moving run; 0: 1 full, 15 quick
  double speed_m_s = 0.30;
  bool moving = true;           // also run the moving experiment
  bool compare_raycast = true;  // also fuse every cycle's frames with the ray-cast integrator
  double voxel_size_m = 0;      // 0: the workcell's
};

struct FusionSample {
  bool moving = false;
  int position = -1;            // static: position index
  double time_s = 0;
  double x_m = 0;               // distance along the track (box centre from the track start)
  FpFn rates;                   // the configured integrator (projective by default)
  FpFn raycast_rates;           // the ray-cast integrator on the same frames (when compared)
  double visible_share = 0;     // model voxels observed by at least one sensor
  // Sensor voxels by squared distance (voxels) to the model: 0, 1, 2, 3, >= 4 (where the
  // false positives sit: score 1, 0.95, 0.81, 0.63, <= 0.44).
  std::array<int64_t, 5> sensor_by_dist2{};
};

struct FusionEvalResult {
  std::vector<FusionSample> samples;
  std::vector<double> position_x_m;  // static positions along the track
  double voxel_size_m = 0;
  Vec3d box_size_m = Vec3d::Zero();
  // Static means (and std) per position.
  struct PositionStats {
    double x_m = 0, fp_mean = 0, fp_std = 0, fn_mean = 0, fn_std = 0, visible = 0;
    int samples = 0;
    double raycast_fp_mean = 0, raycast_fn_mean = 0;
    std::array<int64_t, 5> sensor_by_dist2{};
  };
  std::vector<PositionStats> static_positions() const;
};

// The testbed used: the default workcell without its robot (voxel size overridden when > 0).
WorkcellConfig fusion_testbed(double voxel_size_m);

FusionEvalResult run_fusion_eval(const FusionEvalOptions& options);
std::string write_fusion_eval(const FusionEvalResult& result, const FusionEvalOptions& options,
                              const std::filesystem::path& dir);

}  // namespace cellguard::eval
