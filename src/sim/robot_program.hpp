#pragma once
// A robot program: a cycle of joint-space waypoints, each move a synchronised trapezoidal
// (velocity- and acceleration-limited) profile that respects every joint's limits, with an
// optional dwell at each waypoint. q(t) and qd(t) are closed-form, so any time can be
// evaluated exactly (motion-blurred exposures, ground truth) without integrating.
#include <span>
#include <string>
#include <vector>

namespace cellguard::sim {

struct RobotProgram {
  std::string robot;                              // robot id in the workcell
  std::vector<std::vector<double>> waypoints_rad; // visited in order, then back to the first
  double speed_fraction = 0.5;                    // of each joint's velocity limit
  double accel_fraction = 1.0;                    // of each joint's acceleration limit
  double dwell_s = 0.3;                           // pause at every waypoint
  double start_s = 0.0;                           // before: at rest at the first waypoint
  bool cycle = true;                              // false: stop at the last waypoint
  // Where the robot rests until start_s (empty: the first waypoint); it then moves to the
  // first waypoint once and cycles. The background is learned in this pose, so a pose that
  // hides no static surface from the sensors (the arm upright) gives a sealed background.
  std::vector<double> home_rad;
};

// One move's normalised trapezoid s(t) in [0, 1] over [0, duration].
struct Trapezoid {
  double accel_s = 0;     // duration of the acceleration (= deceleration) phase
  double duration_s = 0;  // total
  // Fastest synchronised profile for displacements delta under per-joint limits.
  static Trapezoid fit(std::span<const double> delta, std::span<const double> v_max,
                       std::span<const double> a_max);
  void eval(double t_s, double& s, double& sd) const;
};

class JointTrajectory {
 public:
  JointTrajectory() = default;
  // v_max, a_max: the model's limits per q entry (already positive).
  JointTrajectory(const RobotProgram& program, std::vector<double> v_max, std::vector<double> a_max);
  int dof() const { return dof_; }
  double cycle_s() const { return cycle_s_; }
  // When the first cycle starts: start_s plus the move from the home pose (if any).
  double cycle_start_s() const { return start_s_ + lead_.duration_s; }
  // q and qd get dof() entries. Allocation-free.
  void at(double t_s, std::span<double> q, std::span<double> qd) const;

 private:
  struct Move {
    double t0_s = 0;  // start within the cycle (after the dwell)
    Trapezoid profile;
    int from = 0, to = 0;
  };
  std::vector<std::vector<double>> waypoints_;
  std::vector<Move> moves_;
  std::vector<double> home_;  // empty: no lead-in
  Trapezoid lead_;            // home -> first waypoint, once, from start_s
  double dwell_s_ = 0, start_s_ = 0, cycle_s_ = 0;
  bool cycle_ = true;
  int dof_ = 0;
};

}  // namespace cellguard::sim
