#include "core/geometry.hpp"

#include <stdexcept>

namespace cellguard {

Mat3d rotation_from_rpy(const Vec3d& rpy_rad) {
  return (Eigen::AngleAxisd(rpy_rad.z(), Vec3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_rad.y(), Vec3d::UnitY()) *
          Eigen::AngleAxisd(rpy_rad.x(), Vec3d::UnitX()))
      .toRotationMatrix();
}

Pose3d pose_from_xyz_rpy(const Vec3d& xyz_m, const Vec3d& rpy_rad) {
  Pose3d T = Pose3d::Identity();
  T.linear() = rotation_from_rpy(rpy_rad);
  T.translation() = xyz_m;
  return T;
}

Pose3d look_at(const Vec3d& eye_m, const Vec3d& target_m, const Vec3d& up_world) {
  const Vec3d forward = target_m - eye_m;
  if (forward.norm() < 1e-9) throw std::invalid_argument("look_at: eye and target coincide");
  const Vec3d z = forward.normalized();
  Vec3d x = z.cross(up_world);  // image right
  if (x.norm() < 1e-9) throw std::invalid_argument("look_at: viewing axis is parallel to up");
  x.normalize();
  const Vec3d y = z.cross(x);  // image down
  Pose3d T = Pose3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye_m;
  return T;
}

bool is_rigid_transform(const Mat4d& m, double tol) {
  const Mat3d R = m.topLeftCorner<3, 3>();
  if (!m.allFinite()) return false;
  if (!(R.transpose() * R).isApprox(Mat3d::Identity(), tol) &&
      ((R.transpose() * R) - Mat3d::Identity()).cwiseAbs().maxCoeff() > tol)
    return false;
  if (std::abs(R.determinant() - 1.0) > tol) return false;
  const Eigen::RowVector4d last = m.row(3);
  return (last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() <= tol;
}

}  // namespace cellguard
