#pragma once
// Collision detection (paper §III-G), per robot: a person's safety zone meeting the
// robot's danger zone → HALT level, meeting its warning zone → SLOW level, else clear.
// "Meeting" is decided without building the safety zone: the exact cube-gap separation
// between the person's voxels and the zone's voxels (voxel_set_index.hpp) is compared
// with the safety radius, which is the same predicate materialize_safety_zone() uses,
// so check and volume always agree.
#include <limits>
#include <span>
#include <vector>

#include "core/bit_grid.hpp"
#include "core/workcell_config.hpp"
#include "people/components.hpp"
#include "safety/safety_zone.hpp"
#include "safety/separation.hpp"
#include "safety/voxel_set_index.hpp"

namespace cellguard::safety {

enum class ZoneLevel : uint8_t { clear = 0, warning = 1, danger = 2 };
std::string_view to_string(ZoneLevel level);

// One robot's zones this cycle; the grids are owned by the robot module.
struct RobotZones {
  const BitGrid* danger = nullptr;   // null or empty: nothing to protect this cycle
  const BitGrid* warning = nullptr;  // null: no SLOW level
  RobotMotionTerms motion;           // for the S_p report only
};

inline constexpr double kNoSeparation = std::numeric_limits<double>::infinity();

// One person component against one robot.
struct ZoneContact {
  int component_id = -1;
  int track_id = -1;
  int64_t observed_voxels = 0;
  int64_t unobserved_voxels = 0;
  // Cube-gap distance from the person's voxels to the danger zone's voxels (0 when they
  // touch or overlap); kNoSeparation when the robot has no danger zone.
  double danger_separation_m = kNoSeparation;
  Vec3d person_point_m = Vec3d::Zero();  // centre of the person voxel of that separation
  Vec3d danger_point_m = Vec3d::Zero();  // centre of the danger voxel of that separation:
                                         // a point of safety ∩ danger when in_danger
  bool person_point_observed = false;    // false: the nearest part is unobserved space
  bool in_danger = false;                // safety zone meets danger zone
  bool in_warning = false;               // safety zone meets warning zone
  Vec3d warning_point_m = Vec3d::Zero(); // a point of safety ∩ warning when in_warning
  // danger_separation_m − safety radius: how far inside (< 0) or outside S_p.
  double margin_m = kNoSeparation;

  ZoneLevel level() const {
    return in_danger ? ZoneLevel::danger : in_warning ? ZoneLevel::warning : ZoneLevel::clear;
  }
};

struct RobotCheck {
  ZoneLevel level = ZoneLevel::clear;
  std::vector<ZoneContact> contacts;  // one per component, in component order
  int nearest = -1;                   // index into contacts of the smallest danger separation
  double min_danger_separation_m = kNoSeparation;
  ProtectiveSeparation iso;           // S_p terms for this robot this cycle
};

// Caller-owned per-cycle scratch of CollisionChecker::check().
struct CollisionBuffers {
  BitGrid foreground_boundary;
  BitGrid zone_boundary;
  std::vector<VoxelSetIndex> people;  // one per component
  VoxelSetIndex danger, warning;
  GapQueryScratch query;
};

class CollisionChecker {
 public:
  // Safety radius and S_p terms from the workcell's people and timing sections; the
  // voxel size from the workcell's grid.
  explicit CollisionChecker(const WorkcellConfig& config);
  CollisionChecker(const TimingConfig& timing, const PeopleConfig& people, double voxel_size_m);

  const ZoneRadius& radius() const { return radius_; }
  double safety_radius_m() const { return radius_.radius_m(); }

  // Checks every component of the last find_components() against every robot. out gets
  // one RobotCheck per robot, in robot order. `observed` tells which person voxels were
  // seen. Grids must share the components' geometry (std::invalid_argument otherwise).
  void check(const BitGrid& foreground, const BitGrid& observed, const std::vector<people::Component>& components,
             const people::ComponentBuffers& component_buffers, std::span<const RobotZones> robots,
             CollisionBuffers& buffers, std::vector<RobotCheck>& out) const;

 private:
  void check_robot(const BitGrid& observed, const std::vector<people::Component>& components,
                   const people::ComponentBuffers& cb, const RobotZones& robot, CollisionBuffers& buffers,
                   RobotCheck& out) const;

  TimingConfig timing_;
  PeopleConfig people_;
  ZoneRadius radius_;
};

}  // namespace cellguard::safety
