#pragma once
// Forward kinematics into caller-owned per-cycle buffers (RobotData).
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

  // Scratch for the sweeps (danger_zone.cpp); sized for the model at construction.
  std::vector<JointInterval> joint_interval;  // per moving joint
  std::vector<BitGrid> link_acc;        // per link: union of the swept children (model res)
  std::vector<int> acc_box;             // per link: dirty box x0 y0 z0 x1 y1 z1 (cells)
  BitGrid hits;                         // model res: cells holding a sample
  BitGrid tmp;                          // model res scratch for dilation
  BitGrid coarse;                       // fused-res robot-local grid (zone before fill)
  BitGrid outside;                      // fused-res robot-local flood-fill result
  std::vector<int64_t> queue;           // flood fill queue
  std::vector<Eigen::Matrix<float, 3, 4>> sample_T;  // per sample affine (world)
  std::vector<Vec3f> points;            // stage input points (world)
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
