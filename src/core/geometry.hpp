#pragma once
// Geometry vocabulary. Poses carry their frames in their names: T_world_sensor maps
// points expressed in the sensor frame into the world frame (p_world = T_world_sensor * p_sensor).
// Camera frames follow the OpenCV convention: x right, y down, z forward (optical axis).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cellguard {

using Vec3d = Eigen::Vector3d;
using Vec3f = Eigen::Vector3f;
using Vec3i = Eigen::Vector3i;
using Vec2d = Eigen::Vector2d;
using Mat3d = Eigen::Matrix3d;
using Mat4d = Eigen::Matrix4d;
using Pose3d = Eigen::Isometry3d;

// Roll-pitch-yaw as in URDF: R = Rz(yaw) * Ry(pitch) * Rx(roll).
Mat3d rotation_from_rpy(const Vec3d& rpy_rad);
Pose3d pose_from_xyz_rpy(const Vec3d& xyz_m, const Vec3d& rpy_rad);

// A camera pose at eye_m whose optical axis (+z) points at target_m, with image "up"
// (-y) as close as possible to up_world. Throws std::invalid_argument if eye == target
// or the axis is parallel to up_world.
Pose3d look_at(const Vec3d& eye_m, const Vec3d& target_m, const Vec3d& up_world = Vec3d::UnitZ());

// True if the 4x4 matrix is a rigid transform: orthonormal rotation with det +1 and
// last row (0 0 0 1), each within tol.
bool is_rigid_transform(const Mat4d& m, double tol = 1e-6);

struct Aabb {
  Vec3d min_m = Vec3d::Zero();
  Vec3d max_m = Vec3d::Zero();
  bool contains(const Vec3d& p) const {
    return (p.array() >= min_m.array()).all() && (p.array() <= max_m.array()).all();
  }
  Vec3d size_m() const { return max_m - min_m; }
};

}  // namespace cellguard
