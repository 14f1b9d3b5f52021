#pragma once
// The immutable robot model (Pinocchio style): built once at start-up from a URDF and the
// workcell's RobotConfig, then shared read-only by every cycle. Per-cycle state lives in
// RobotData (kinematics.hpp). Links are rigid bodies: URDF links joined by fixed joints
// are merged into one link; links are stored parents before children.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/grid_geometry.hpp"
#include "core/workcell_config.hpp"
#include "robot/mesh.hpp"
#include "robot/voxel_model.hpp"

namespace cellguard {

enum class JointType { revolute, continuous, prismatic };
std::string_view to_string(JointType t);

// A moving joint. Its frame is its child link's frame; it moves the child relative to
// the parent link by T_parent_child(q) = T_parent_joint * motion(axis, q).
struct Joint {
  std::string name;
  JointType type = JointType::revolute;
  Vec3d axis = Vec3d::UnitZ();      // unit, in the joint (= child link) frame
  double lower = 0.0;               // rad or m; continuous: -inf
  double upper = 0.0;               // rad or m; continuous: +inf
  double max_velocity = 0.0;        // rad/s or m/s (URDF <limit velocity>)
  double max_accel = 0.0;           // rad/s^2 or m/s^2 (RobotConfig::max_accel_rad_s2)
  int q_index = -1;                 // which entry of q drives it
  // Mimic joints follow q[q_index] * mimic_multiplier + mimic_offset; others have 1, 0.
  bool is_mimic = false;
  std::string mimic_of;             // name of the followed joint
  double mimic_multiplier = 1.0;
  double mimic_offset = 0.0;
  int child_link = -1;
  double value(double q_driver) const { return q_driver * mimic_multiplier + mimic_offset; }
  bool bounded() const { return type != JointType::continuous; }
};

struct Link {
  std::string name;                 // the URDF link that owns the frame
  int parent = -1;                  // link index, -1 for the root
  int joint = -1;                   // index into RobotModel::joints(), -1 for the root
  Pose3d T_parent_joint = Pose3d::Identity();  // fixed part of the joint (origin)
  TriangleMesh mesh;                // link frame, fixed-joint children merged
  VoxelModel voxels;                // link frame
  std::vector<std::string> merged;  // URDF links merged into this one (itself first)
  std::vector<int> children;
};

// A named URDF frame (every URDF link, merged or not): link + fixed offset.
struct Frame {
  std::string name;
  int link = -1;
  Pose3d T_link_frame = Pose3d::Identity();
};

// A tool or payload from RobotConfig::tools, voxelized in its link's frame. Whether it is
// attached is per-cycle state (RobotData::tool_attached).
struct Tool {
  std::string id;
  int link = -1;
  Pose3d T_link_tool = Pose3d::Identity();
  TriangleMesh mesh;                // link frame
  VoxelModel voxels;                // link frame
};

class RobotModel {
 public:
  // Loads the URDF (urdfdom) and every mesh, merges fixed joints, voxelizes at half the
  // fused grid's voxel size. Throws ConfigError naming the file and element for a
  // missing or malformed URDF, a cycle, a missing mesh, a mesh without triangles, a
  // moving joint without limits, a bad max_accel list or an unknown tool link.
  static RobotModel load(const RobotConfig& config, const GridGeometry& fused_grid);

  const std::string& id() const { return id_; }
  const std::filesystem::path& urdf() const { return urdf_; }
  const std::string& urdf_name() const { return urdf_name_; }
  const Pose3d& T_world_base() const { return T_world_base_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }  // moving joints, link order
  const std::vector<Frame>& frames() const { return frames_; }
  const std::vector<Tool>& tools() const { return tools_; }
  // Degrees of freedom: moving joints that are not mimics (the length of q and qd).
  int dof() const { return dof_; }
  // The joint driving each entry of q.
  const std::vector<int>& dof_joints() const { return dof_joints_; }
  const GridGeometry& fused_grid() const { return fused_grid_; }
  double model_cell_m() const { return fused_grid_.voxel_size_m() * 0.5; }
  // Bound on the distance of any robot point (tools included) from the base origin.
  double reach_bound_m() const { return reach_bound_m_; }

  int link_index(std::string_view name) const;   // -1 if absent
  int joint_index(std::string_view name) const;  // -1 if absent
  int frame_index(std::string_view name) const;  // -1 if absent (any URDF link name)
  int tool_index(std::string_view id) const;     // -1 if absent

  // Valid configuration: size dof() and each bounded joint within its limits (+tol).
  bool within_limits(const std::vector<double>& q, double tol = 1e-9) const;

 private:
  friend class RobotModelBuilder;
  std::string id_;
  std::filesystem::path urdf_;
  std::string urdf_name_;
  Pose3d T_world_base_ = Pose3d::Identity();
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<Frame> frames_;
  std::vector<Tool> tools_;
  std::vector<int> dof_joints_;
  int dof_ = 0;
  GridGeometry fused_grid_;
  double reach_bound_m_ = 0.0;
};

// The one joint-limit rule of the product: the first bounded joint (mimics at the value
// they follow) whose position under q lies outside its limits widened by slack_m_or_rad;
// nullopt when every joint is within. q must hold dof() values. Used by within_limits,
// check_joint_limits (tools and configuration) and the runtime's joint-state check (with
// encoder slack).
struct JointLimitProblem {
  int q_index = 0;     // the entry of q that drives the joint
  std::string reason;  // names the joint, its value and its limits
};
std::optional<JointLimitProblem> joint_limit_problem(const RobotModel& model, std::span<const double> q,
                                                     double slack_m_or_rad = 0.0);

// Throws ConfigError naming `source` (where q came from, e.g. "--q"), the joint, the URDF
// and the limits when q does not hold dof() values or puts a bounded joint (mimics at the
// value they follow) outside its limits: such a q is no state the robot can be in.
void check_joint_limits(const RobotModel& model, std::span<const double> q, std::string_view source);

// A RobotConfig for a URDF with defaults (identity base, collision geometry, the given
// acceleration for every joint). For the CLI and tests.
RobotConfig robot_config_for(const std::filesystem::path& urdf, double max_accel_rad_s2,
                             std::string id = "robot");

}  // namespace cellguard
