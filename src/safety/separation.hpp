#pragma once
// ISO/TS 15066 speed and separation monitoring: the protective separation distance
//   S_p = S_h + S_r + S_s + C + Z_d + Z_r
// and how cellguard's configuration supplies each term:
//   T_r = timing.sensor_period_s + timing.processing_latency_s   (reaction time)
//   T_s = timing.robot_stop_time_s                               (stopping time)
//   S_h = people.max_speed_m_s · (T_r + T_s)   human motion until the robot is at rest
//   S_r = robot motion during the reaction time: given, or v_r · T_r
//   S_s = robot stopping distance: given, or v_r · T_s / 2 (constant deceleration)
//   (robot/danger_zone.hpp's StoppingDistance supplies both as path-length bounds)
//   C   = people.intrusion_allowance_m         intrusion distance (ISO 13855 C)
//   Z_d = people.measurement_uncertainty_m     person position uncertainty
//   Z_r = robot position uncertainty (robot model / voxelisation), given per robot
// Split as cellguard checks it: the person's safety zone radius is S_h + C + Z_d
// (safety_zone.hpp), the robot's danger zone covers where the robot can be within
// T_r + T_s (S_r + S_s + Z_r, from the robot module's reachability sweep). A person whose
// voxels come within the safety radius of the danger zone is inside S_p.
#include "core/workcell_config.hpp"

namespace cellguard::safety {

struct RobotMotionTerms {
  double speed_m_s = 0.0;              // v_r: fastest robot point towards people
  double stop_distance_m = -1.0;       // S_s; negative: v_r · T_s / 2
  double position_uncertainty_m = 0.0; // Z_r
  double reaction_distance_m = -1.0;   // S_r; negative: v_r · T_r
};

struct ProtectiveSeparation {
  double S_h_m = 0.0, S_r_m = 0.0, S_s_m = 0.0, C_m = 0.0, Z_d_m = 0.0, Z_r_m = 0.0;
  double total_m() const { return S_h_m + S_r_m + S_s_m + C_m + Z_d_m + Z_r_m; }
  // The person's share, equal to the safety zone radius.
  double person_part_m() const { return S_h_m + C_m + Z_d_m; }
  // The robot's share, which the danger zone must cover.
  double robot_part_m() const { return S_r_m + S_s_m + Z_r_m; }
};

ProtectiveSeparation protective_separation(const TimingConfig& timing, const PeopleConfig& people,
                                           const RobotMotionTerms& robot);

}  // namespace cellguard::safety
