#pragma once
// An articulated human: seventeen body parts (capsules for the limbs, neck and shoulder girdle, ellipsoids for
// head, torso, pelvis and hands, boxes for the feet) with anthropometric proportions scaled
// from the body height (segment lengths as fractions of stature after Drillis & Contini),
// posed by the paper's actions (§IV-A). The same primitives are ray traced by the scene and
// voxelized for ground truth, so what the sensors see and what the evaluation counts agree.
#include <array>
#include <cstdint>
#include <string_view>

#include "core/bit_grid.hpp"
#include "core/geometry.hpp"

namespace cellguard::sim {

enum class Action : uint8_t {
  stand, walk, run, crouch, jumping_jacks, bend, reach, lie_down,
};
std::string_view to_string(Action a);
// Parses "stand", "walk", ...; returns false for anything else.
bool parse_action(std::string_view s, Action& out);
inline constexpr std::array<std::string_view, 8> kActionNames = {
    "stand", "walk", "run", "crouch", "jumping_jacks", "bend", "reach", "lie_down"};

enum class BodyPart : uint8_t {
  head, neck, torso, shoulders, pelvis,
  upper_arm_l, upper_arm_r, lower_arm_l, lower_arm_r, hand_l, hand_r,
  upper_leg_l, upper_leg_r, lower_leg_l, lower_leg_r, foot_l, foot_r,
};
inline constexpr int kBodyPartCount = 17;
std::string_view to_string(BodyPart p);

// Which clothing region a part wears (see Clothing).
enum class BodyRegion : uint8_t { skin, top, pants, shoes };
BodyRegion region_of(BodyPart p);

enum class Shape : uint8_t { capsule, ellipsoid, box };

struct BodyPrimitive {
  Shape shape = Shape::capsule;
  // capsule: segment a_m -> b_m with radius_m. ellipsoid / box: half_extent_m along the axes
  // of T_world_part. Every part also has T_world_part (rigid), the frame its texture lives in.
  Vec3d a_m = Vec3d::Zero();
  Vec3d b_m = Vec3d::Zero();
  double radius_m = 0.0;
  Vec3d half_extent_m = Vec3d::Zero();
  Pose3d T_world_part = Pose3d::Identity();
};

struct BodyPose {
  std::array<BodyPrimitive, kBodyPartCount> parts;
  const BodyPrimitive& operator[](BodyPart p) const { return parts[size_t(p)]; }
  BodyPrimitive& operator[](BodyPart p) { return parts[size_t(p)]; }
};

// Segment sizes from stature (metres).
struct HumanDims {
  double height_m = 1.75;
  explicit HumanDims(double h = 1.75) : height_m(h) {}
  double s() const { return height_m / 1.75; }  // scale relative to the reference body
};

// Where and how a person is: ground position, facing yaw (body +x, about world z), the
// action and how long it has been performed (periodic actions cycle), and the gait phase
// driver for walk/run (distance walked along the path).
struct PersonState {
  bool present = false;
  Vec2d position_m = Vec2d::Zero();
  double yaw_rad = 0.0;
  Action action = Action::stand;
  double action_time_s = 0.0;
  double distance_m = 0.0;
  double speed_m_s = 0.0;
};

// Poses the body in the world (feet on z = floor_z_m).
void pose_body(const HumanDims& dims, const PersonState& state, BodyPose& out, double floor_z_m = 0.0);

// Signed-distance-like inside test of one primitive inflated by margin_m (> 0 grows it).
bool primitive_contains(const BodyPrimitive& p, const Vec3d& x_m, double margin_m = 0.0);
// World bounding box of a primitive.
Aabb primitive_bounds(const BodyPrimitive& p);

// Conservative voxelization: sets every voxel whose circumscribed sphere meets the body
// (centre inside the body inflated by half the voxel diagonal). Does not clear `out`.
void voxelize_body(const BodyPose& pose, BitGrid& out);

}  // namespace cellguard::sim
