#pragma once
// Danger and warning zones (paper §III-E and its ref. [3]): the voxels the robot could
// occupy at any time within a horizon, given the current joint positions and velocities
// and per-joint acceleration, velocity and position limits.
#include <span>

#include "core/bit_grid.hpp"
#include "robot/kinematics.hpp"

namespace cellguard {

// Closed form: the set of positions q(t), t in [0, horizon_s], over all trajectories with
// q(0) = q0, q'(0) = qd0, |q''| <= max_accel, |q'| <= max_velocity and q within
// [lower, upper]. It is an interval. A measured |qd0| above max_velocity is honoured
// (the bound becomes |qd0|) and a q0 outside the limits widens them to include it.
JointInterval reachable_interval(double q0, double qd0, double max_velocity, double max_accel,
                                 double lower, double upper, double horizon_s);

// The interval of every moving joint (mimics map their driver's interval) into
// data.joint_interval. q, qd: dof() entries.
void joint_intervals(const RobotModel& model, std::span<const double> q,
                     std::span<const double> qd, double horizon_s, RobotData& data);

// Chain sweep from the free ends to the base: each link's cloud (plus attached tools plus
// its children's swept cells) is swept through its joint's interval into a model-res grid
// (samples dense enough that no point moves more than a quarter model cell between
// samples, each sample dilated by the exact error bound), converted back to points for
// the parent, and so on to the root; the result is coarsened to the fused grid and its
// enclosed cavities filled. Boundary cells of the children's solid that the motion carries
// into the solid's interior are sampled over one step only (their later path lies inside
// the swept set, whose boundary stays covered; the cavity fill recovers the inside). Clears and writes `out` (fused grid geometry). Conservative:
// the posed occupancy of every admissible trajectory stays inside. Allocation-free.
void swept_zone(const RobotModel& model, std::span<const double> q, std::span<const double> qd,
                double horizon_s, RobotData& data, BitGrid& out);

// Reference twin of swept_zone (the previous, simpler sweep): one rotation per stage
// sample shared by all points, each point using every k-th sample by its lever arm, every
// shell / boundary cell sampled over the whole range. Same conservative guarantee, slower.
void reference_swept_zone(const RobotModel& model, std::span<const double> q, std::span<const double> qd,
                          double horizon_s, RobotData& data, BitGrid& out);

// Danger zone: horizon timing.danger_horizon_s(); warning zone: timing.warning_horizon_s().
void danger_zone(const RobotModel& model, const TimingConfig& timing, std::span<const double> q,
                 std::span<const double> qd, RobotData& data, BitGrid& out);
void warning_zone(const RobotModel& model, const TimingConfig& timing, std::span<const double> q,
                  std::span<const double> qd, RobotData& data, BitGrid& out);

// ISO/TS 15066 view of a robot state: how far the robot's fastest point can travel before
// it is at rest. S_r covers the reaction time (sensor period + processing latency), S_s
// the stopping time; both are upper bounds on the path length of any robot point (joint
// travel within the horizon times lever arm, summed over the chain).
struct StoppingDistance {
  double fastest_point_speed_m_s = 0.0;  // current Cartesian speed of the fastest point
  int fastest_link = -1;
  double reaction_distance_m = 0.0;      // S_r
  double stopping_distance_m = 0.0;      // S_s
  double total_m() const { return reaction_distance_m + stopping_distance_m; }
};
StoppingDistance stopping_distance(const RobotModel& model, const TimingConfig& timing,
                                   std::span<const double> q, std::span<const double> qd,
                                   RobotData& data);

}  // namespace cellguard
