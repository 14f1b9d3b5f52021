#pragma once
// Forward kinematics into caller-owned per-cycle buffers (RobotData).
#include <array>
#include <span>
#include <vector>

#include "core/bit_grid.hpp"
#include "robot/robot_model.hpp"

namespace cellguard {

// A closed interval of joint positions (rad or m).
struct JointInterval {
  double lo = 0.0;
  double hi = 0.0;
};

// Per-cycle scratch of one robot: allocated once by the constructor, reused by every
// algorithm (FK, posing, sweeps) so that the cycle path allocates nothing.
struct RobotData {
  explicit RobotData(const RobotModel& model);

  std::vector<Pose3d> T_world_link;     // per link, filled by forward_kinematics
  std::vector<double> joint_q;          // per moving joint (mimics resolved)
  std::vector<char> tool_attached;      // per tool; all configured tools start attached

  // Scratch for the sweeps (danger_zone.cpp), sized once for the model. The sweep grids
  // cover the robot's reach (not clipped to the workcell: a link may swing out and back)
  // on the fused grid's lattice, at model resolution (half the fused voxel).
  std::vector<JointInterval> joint_interval;  // per moving joint
  std::vector<double> joint_travel;           // per moving joint: path length bound (stopping_distance)
  GridGeometry model_geometry;                // reach box, model cells
  GridGeometry coarse_geometry;               // reach box, fused voxels
  Vec3i coarse_offset = Vec3i::Zero();        // fused-grid index of coarse voxel (0,0,0)
  std::vector<BitGrid> slots;                 // accumulators of swept children, reused
  std::vector<int> slot_of_link;              // per link: its accumulator slot, -1 if none
  std::vector<std::array<int, 6>> slot_box;   // per slot: dirty cells x0 y0 z0 x1 y1 z1
  BitGrid hits;                               // model res: cells holding a sample
  BitGrid tmp;                                // model res: dilation scratch
  BitGrid coarse;                             // fused res: zone before the cavity fill
  std::array<int, 6> coarse_box{0, 0, 0, -1, -1, -1};  // coarse's dirty voxels (zero outside)
  BitGrid outside;                            // fused res: flood-fill scratch
  std::vector<Eigen::Matrix<float, 3, 4>> sample_T;  // reference sweep, per sample: world -> model cells
  std::vector<std::array<double, 2>> arc_step;       // fast sweep, per step count n: cos, sin of width / n
  std::vector<uint64_t> arc_step_stamp;              // the stage that filled arc_step[n]
  std::vector<int64_t> arc_angles_offset;            // fast sweep, per n: its angle table in arc_angles_*, -1: none
  std::vector<float> arc_angles_c, arc_angles_s;     // fast sweep: this stage's angle tables (float cos, sin)
  size_t arc_angles_used = 0;                        // entries of arc_angles_* in use this stage
  std::vector<uint64_t> column_plane;                // fast sweep: one model-grid layer, zero between uses
  struct ColumnShortcut {                            // fast sweep, axis along z: a column's shortcut level and masks
    uint64_t stage = 0;                              // the stage (arc_step_stage) that wrote it, 0: none
    int16_t level = 0;
    int8_t forward = -1, backward = -1;
  };
  std::vector<ColumnShortcut> column_shortcut;       // per (x, y) of the model grid
  uint64_t arc_step_stage = 0;
  int64_t sweep_outside = 0;                  // samples that fell outside the grid (a bug if > 0)
  int64_t sweep_samples = 0;                  // fast sweep, last zone: samples taken (per cell, also in a column)
  int64_t sweep_boundary_cells = 0;           // fast sweep, last zone: children's boundary cells swept
  int64_t sweep_shortcut_cells = 0;           // ... of which sampled over one step only (interior shortcut)
};

// Fills data.T_world_link (world includes the model's base pose) and data.joint_q.
// q has dof() entries. Allocation-free.
void forward_kinematics(const RobotModel& model, std::span<const double> q, RobotData& data);

// World pose of a named frame after forward_kinematics.
Pose3d frame_pose(const RobotModel& model, const RobotData& data, int frame_index);

// Runtime payload changes: the robot picks a part up or puts it down. No allocation.
void attach_tool(RobotData& data, int tool_index);
void detach_tool(RobotData& data, int tool_index);

}  // namespace cellguard
