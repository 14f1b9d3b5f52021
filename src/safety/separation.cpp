#include "safety/separation.hpp"

namespace cellguard::safety {

ProtectiveSeparation protective_separation(const TimingConfig& timing, const PeopleConfig& people,
                                           const RobotMotionTerms& robot) {
  const double T_r = timing.sensor_period_s + timing.processing_latency_s;
  const double T_s = timing.robot_stop_time_s;
  ProtectiveSeparation s;
  s.S_h_m = people.max_speed_m_s * (T_r + T_s);
  s.S_r_m = robot.reaction_distance_m >= 0.0 ? robot.reaction_distance_m : robot.speed_m_s * T_r;
  s.S_s_m = robot.stop_distance_m >= 0.0 ? robot.stop_distance_m : robot.speed_m_s * T_s / 2.0;
  s.C_m = people.intrusion_allowance_m;
  s.Z_d_m = people.measurement_uncertainty_m;
  s.Z_r_m = robot.position_uncertainty_m;
  return s;
}

}  // namespace cellguard::safety
