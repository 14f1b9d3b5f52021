#include "sim/human.hpp"

#include <algorithm>
#include <cmath>

namespace cellguard::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

std::string_view to_string(Action a) { return kActionNames[size_t(a)]; }

bool parse_action(std::string_view s, Action& out) {
  for (size_t i = 0; i < kActionNames.size(); ++i)
    if (kActionNames[i] == s) {
      out = Action(i);
      return true;
    }
  return false;
}

std::string_view to_string(BodyPart p) {
  static constexpr std::array<std::string_view, kBodyPartCount> names = {
      "head", "neck", "torso", "shoulders", "pelvis", "upper_arm_l", "upper_arm_r",
      "lower_arm_l", "lower_arm_r", "hand_l", "hand_r", "upper_leg_l", "upper_leg_r",
      "lower_leg_l", "lower_leg_r", "foot_l", "foot_r"};
  return names[size_t(p)];
}

BodyRegion region_of(BodyPart p) {
  switch (p) {
    case BodyPart::head: case BodyPart::neck: case BodyPart::hand_l: case BodyPart::hand_r:
      return BodyRegion::skin;
    case BodyPart::torso: case BodyPart::shoulders: case BodyPart::upper_arm_l:
    case BodyPart::upper_arm_r: case BodyPart::lower_arm_l: case BodyPart::lower_arm_r:
      return BodyRegion::top;
    case BodyPart::foot_l: case BodyPart::foot_r:
      return BodyRegion::shoes;
    default:
      return BodyRegion::pants;
  }
}

namespace {

// Joint angles of one pose (radians). Sagittal angles are measured from hanging straight
// down, positive forward; side index 0 = left (+y), 1 = right.
struct Angles {
  double trunk_pitch = 0;        // forward bend of the upper body about the hip axis
  double hip_flex[2] = {0, 0};
  double hip_abd[2] = {0, 0};    // outward
  double knee_flex[2] = {0, 0};  // the shank swings back by this much relative to the thigh
  double shoulder_flex[2] = {0, 0};  // relative to the trunk
  double shoulder_abd[2] = {0.12, 0.12};
  double elbow_flex[2] = {0.2, 0.2};
  double lift_m = 0;             // added height (jumps, flight phase of running)
  bool lying = false;
};

// 0 -> 1 -> 0 over one period, smooth.
double cycle01(double t_s, double period_s) { return 0.5 * (1.0 - std::cos(2 * kPi * t_s / period_s)); }

Angles angles_for(const HumanDims& d, const PersonState& st) {
  Angles a;
  const double t = st.action_time_s;
  switch (st.action) {
    case Action::stand:
      break;
    case Action::walk: {
      const double stride = 0.8 * d.height_m * std::sqrt(std::clamp(st.speed_m_s / 1.4, 0.3, 1.5));
      const double psi = st.speed_m_s > 0.05 ? 2 * kPi * st.distance_m / stride : 2 * kPi * 0.9 * t;
      for (int s = 0; s < 2; ++s) {
        const double p = psi + s * kPi;
        a.hip_flex[s] = 0.05 + 0.42 * std::sin(p);
        a.knee_flex[s] = 0.1 + 0.95 * std::max(0.0, std::cos(p)) * std::max(0.0, std::sin(p + 0.6));
        a.shoulder_flex[s] = -0.35 * std::sin(p);
        a.elbow_flex[s] = 0.3;
      }
      a.lift_m = 0.015 * std::abs(std::cos(psi));
      break;
    }
    case Action::run: {
      const double stride = 1.3 * d.height_m * std::sqrt(std::clamp(st.speed_m_s / 3.5, 0.3, 1.5));
      const double psi = st.speed_m_s > 0.05 ? 2 * kPi * st.distance_m / stride : 2 * kPi * 1.4 * t;
      a.trunk_pitch = 0.15;
      for (int s = 0; s < 2; ++s) {
        const double p = psi + s * kPi;
        a.hip_flex[s] = 0.25 + 0.65 * std::sin(p);
        a.knee_flex[s] = 0.35 + 1.4 * std::max(0.0, std::cos(p));
        a.shoulder_flex[s] = -0.6 * std::sin(p);
        a.elbow_flex[s] = 1.4;
      }
      a.lift_m = 0.06 * std::abs(std::sin(2 * psi));
      break;
    }
    case Action::crouch: {
      const double c = cycle01(t, 4.0);
      a.trunk_pitch = 0.45 * c;
      for (int s = 0; s < 2; ++s) {
        a.hip_flex[s] = 1.7 * c;
        a.knee_flex[s] = 2.3 * c;
        a.shoulder_flex[s] = 0.9 * c;
        a.hip_abd[s] = 0.15 * c;
      }
      break;
    }
    case Action::jumping_jacks: {
      const double c = cycle01(t, 1.0);
      for (int s = 0; s < 2; ++s) {
        a.shoulder_abd[s] = 0.12 + 2.7 * c;
        a.elbow_flex[s] = 0.1;
        a.hip_abd[s] = 0.32 * c;
        a.knee_flex[s] = 0.1;
      }
      a.lift_m = 0.09 * std::abs(std::sin(2 * kPi * t / 1.0));
      break;
    }
    case Action::bend: {
      const double c = cycle01(t, 5.0);
      a.trunk_pitch = 1.75 * c;
      for (int s = 0; s < 2; ++s) {
        a.shoulder_flex[s] = 1.6 * c;  // relative to the pitched trunk: arms hang towards the toes
        a.knee_flex[s] = 0.12 * c;
        a.hip_flex[s] = 0.06 * c;
        a.elbow_flex[s] = 0.05;
      }
      break;
    }
    case Action::reach: {
      const double c = cycle01(t, 3.0);
      a.trunk_pitch = 0.3 * c;
      a.shoulder_flex[1] = 1.5 * c;  // right arm reaches forward
      a.elbow_flex[1] = 0.5 * (1.0 - c) + 0.05;
      a.shoulder_flex[0] = 0.3 * c;
      break;
    }
    case Action::lie_down:
      a.lying = true;
      a.shoulder_abd[0] = a.shoulder_abd[1] = 0.3 + 0.05 * std::sin(2 * kPi * t / 4.0);
      break;
  }
  return a;
}

// Rotation taking (0, 0, -1) to a limb hanging with sagittal angle flex and outward
// abduction abd on side sign (+1 left, -1 right): direction (sin f cos a, s sin a, -cos f cos a).
Vec3d limb_dir(double flex, double abd, double side) {
  return {std::sin(flex) * std::cos(abd), side * std::sin(abd), -std::cos(flex) * std::cos(abd)};
}

// A rigid frame with z along dir and x as close to body-forward as possible.
Pose3d frame_along(const Vec3d& origin, const Vec3d& dir, const Vec3d& forward) {
  const Vec3d z = dir.normalized();
  Vec3d x = forward - forward.dot(z) * z;
  if (x.norm() < 1e-6) x = Vec3d::UnitZ().cross(z);
  if (x.norm() < 1e-6) x = Vec3d::UnitX();
  x.normalize();
  Pose3d T = Pose3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = origin;
  return T;
}

BodyPrimitive capsule(const Vec3d& a, const Vec3d& b, double r, const Vec3d& forward) {
  BodyPrimitive p;
  p.shape = Shape::capsule;
  p.a_m = a;
  p.b_m = b;
  p.radius_m = r;
  p.T_world_part = frame_along(a, b - a, forward);
  return p;
}

BodyPrimitive solid(Shape shape, const Pose3d& T, const Vec3d& half) {
  BodyPrimitive p;
  p.shape = shape;
  p.T_world_part = T;
  p.half_extent_m = half;
  p.a_m = p.b_m = T.translation();
  return p;
}

Mat3d rot_y(double a) { return Eigen::AngleAxisd(a, Vec3d::UnitY()).toRotationMatrix(); }

// Builds the pose in the body frame (x forward, y left, z up, feet near z = 0).
void build_body_frame(const HumanDims& d, const Angles& an, BodyPose& out) {
  const double H = d.height_m, s = d.s();
  const Vec3d fwd = Vec3d::UnitX();
  const double hip_z = 0.530 * H, thigh = 0.245 * H, shank = 0.246 * H;
  const double upper_arm = 0.186 * H, forearm = 0.146 * H, hand = 0.108 * H;
  const Vec3d pivot(0, 0, hip_z);
  // Upper body: pitched forward about the hip axis (a rotation about +y by +pitch tips +z to +x).
  const Mat3d R_trunk = rot_y(an.trunk_pitch);
  const auto trunk = [&](const Vec3d& p) { return Vec3d(pivot + R_trunk * (p - pivot)); };
  const Vec3d trunk_fwd = R_trunk * fwd;

  Pose3d T_torso = Pose3d::Identity();
  T_torso.linear() = R_trunk;
  T_torso.translation() = trunk(Vec3d(0, 0, 0.70 * H));
  out[BodyPart::torso] = solid(Shape::ellipsoid, T_torso, Vec3d(0.115, 0.165, 0.25) * s);
  Pose3d T_pelvis = Pose3d::Identity();
  T_pelvis.linear() = rot_y(an.trunk_pitch * 0.35);
  T_pelvis.translation() = pivot + T_pelvis.linear() * Vec3d(0, 0, 0.035 * H);
  out[BodyPart::pelvis] = solid(Shape::ellipsoid, T_pelvis, Vec3d(0.105, 0.165, 0.115) * s);
  const double sh_z = 0.812 * H, sh_y = 0.19 * s;
  out[BodyPart::shoulders] = capsule(trunk({0, -0.15 * s, sh_z}), trunk({0, 0.15 * s, sh_z}), 0.06 * s, trunk_fwd);
  const Vec3d neck_a = trunk({0, 0, 0.825 * H}), neck_b = trunk({0, 0, 0.875 * H});
  out[BodyPart::neck] = capsule(neck_a, neck_b, 0.055 * s, trunk_fwd);
  Pose3d T_head = Pose3d::Identity();
  T_head.linear() = R_trunk;
  T_head.translation() = trunk({0.01 * s, 0, 0.935 * H});
  out[BodyPart::head] = solid(Shape::ellipsoid, T_head, Vec3d(0.10, 0.08, 0.115) * s);

  for (int side = 0; side < 2; ++side) {
    const double sg = side == 0 ? 1.0 : -1.0;
    const auto P = [&](BodyPart l, BodyPart r) { return side == 0 ? l : r; };
    // Arm: directions relative to the trunk, then pitched with it.
    const Vec3d shoulder = trunk({0, sg * sh_y, sh_z - 0.01 * H});
    const Vec3d d_upper = R_trunk * limb_dir(an.shoulder_flex[side], an.shoulder_abd[side], sg);
    const Vec3d elbow = shoulder + upper_arm * d_upper;
    const Vec3d d_fore = R_trunk * limb_dir(an.shoulder_flex[side] + an.elbow_flex[side], an.shoulder_abd[side], sg);
    const Vec3d wrist = elbow + forearm * d_fore;
    out[P(BodyPart::upper_arm_l, BodyPart::upper_arm_r)] = capsule(shoulder, elbow, 0.045 * s, trunk_fwd);
    out[P(BodyPart::lower_arm_l, BodyPart::lower_arm_r)] = capsule(elbow, wrist, 0.037 * s, trunk_fwd);
    out[P(BodyPart::hand_l, BodyPart::hand_r)] =
        solid(Shape::ellipsoid, frame_along(wrist + 0.5 * hand * d_fore, d_fore, trunk_fwd),
              Vec3d(0.02, 0.042, 0.5 * hand) * s);
    // Leg.
    const Vec3d hip(0, sg * 0.09 * s, hip_z);
    const Vec3d d_thigh = limb_dir(an.hip_flex[side], an.hip_abd[side], sg);
    const Vec3d knee = hip + thigh * d_thigh;
    const double shank_flex = an.hip_flex[side] - an.knee_flex[side];
    const Vec3d d_shank = limb_dir(shank_flex, an.hip_abd[side], sg);
    const Vec3d ankle = knee + shank * d_shank;
    out[P(BodyPart::upper_leg_l, BodyPart::upper_leg_r)] = capsule(hip, knee, 0.075 * s, fwd);
    out[P(BodyPart::lower_leg_l, BodyPart::lower_leg_r)] = capsule(knee, ankle, 0.052 * s, fwd);
    // The foot stays at right angles to the shank (flat when the shank is vertical).
    Pose3d T_foot = Pose3d::Identity();
    T_foot.linear() = rot_y(-shank_flex);
    T_foot.translation() = ankle + T_foot.linear() * Vec3d(0.05 * s, 0, -0.035 * s);
    out[P(BodyPart::foot_l, BodyPart::foot_r)] = solid(Shape::box, T_foot, Vec3d(0.13, 0.045, 0.035) * s);
  }
}

void transform_pose(const Pose3d& T, BodyPose& pose) {
  for (auto& p : pose.parts) {
    p.a_m = T * p.a_m;
    p.b_m = T * p.b_m;
    p.T_world_part = T * p.T_world_part;
  }
}

double min_z(const BodyPose& pose, bool feet_only) {
  double z = 1e9;
  for (int i = 0; i < kBodyPartCount; ++i) {
    const auto part = BodyPart(i);
    if (feet_only && part != BodyPart::foot_l && part != BodyPart::foot_r) continue;
    z = std::min(z, primitive_bounds(pose.parts[size_t(i)]).min_m.z());
  }
  return z;
}

}  // namespace

void pose_body(const HumanDims& dims, const PersonState& state, BodyPose& out, double floor_z_m) {
  const Angles an = angles_for(dims, state);
  build_body_frame(dims, an, out);
  Pose3d T = Pose3d::Identity();
  if (an.lying) {
    // On the back, head towards -x of the facing direction, front up.
    T.linear() = rot_y(-kPi / 2);
    transform_pose(T, out);
    T.setIdentity();
    T.translation().z() = -min_z(out, false);
  } else {
    T.translation().z() = -min_z(out, true) + an.lift_m;
  }
  Pose3d W = Pose3d::Identity();
  W.linear() = Eigen::AngleAxisd(state.yaw_rad, Vec3d::UnitZ()).toRotationMatrix();
  W.translation() = Vec3d(state.position_m.x(), state.position_m.y(), floor_z_m);
  transform_pose(W * T, out);
}

bool primitive_contains(const BodyPrimitive& p, const Vec3d& x, double margin) {
  switch (p.shape) {
    case Shape::capsule: {
      const Vec3d ab = p.b_m - p.a_m;
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0 ? std::clamp((x - p.a_m).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const double r = p.radius_m + margin;
      return (x - (p.a_m + t * ab)).squaredNorm() <= r * r;
    }
    case Shape::ellipsoid: {
      const Vec3d q = p.T_world_part.inverse() * x;
      const Vec3d e = p.half_extent_m + Vec3d::Constant(margin);
      return q.cwiseQuotient(e).squaredNorm() <= 1.0;
    }
    case Shape::box: {
      const Vec3d q = p.T_world_part.inverse() * x;
      return (q.cwiseAbs().array() <= (p.half_extent_m + Vec3d::Constant(margin)).array()).all();
    }
  }
  return false;
}

Aabb primitive_bounds(const BodyPrimitive& p) {
  Aabb b;
  if (p.shape == Shape::capsule) {
    const Vec3d r = Vec3d::Constant(p.radius_m);
    b.min_m = p.a_m.cwiseMin(p.b_m) - r;
    b.max_m = p.a_m.cwiseMax(p.b_m) + r;
    return b;
  }
  // |R| * half extents: the box's world half size.
  const Vec3d half = p.T_world_part.linear().cwiseAbs() * p.half_extent_m;
  b.min_m = p.T_world_part.translation() - half;
  b.max_m = p.T_world_part.translation() + half;
  return b;
}

void voxelize_body(const BodyPose& pose, BitGrid& out) {
  const GridGeometry& g = out.geometry();
  const double margin = 0.5 * std::sqrt(3.0) * g.voxel_size_m();
  for (const auto& p : pose.parts) {
    const Aabb b = primitive_bounds(p);
    const Vec3i lo = g.voxel_of(b.min_m - Vec3d::Constant(margin)).cwiseMax(Vec3i::Zero());
    const Vec3i hi = g.voxel_of(b.max_m + Vec3d::Constant(margin)).cwiseMin(g.dims() - Vec3i::Ones());
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x)
          if (primitive_contains(p, g.center_of({x, y, z}), margin)) out.set(x, y, z);
  }
}

}  // namespace cellguard::sim
