#pragma once
// Closed-loop robot speed in the simulator: the safety system's command (RUN = 1, SLOW =
// the speed factor, HALT = 0) scales the rate at which the robot advances along its
// program. Program time tau(t) = integral of s(t) dt, where s moves towards the commanded
// factor at a bounded rate (1 / robot_stop_time_s: from full speed to rest in exactly the
// stop time the danger zone assumes), so q(t) = program(tau(t)) and qd = program'(tau) s(t).
// Commands only ever apply at or after the latest command time; any earlier time can still
// be evaluated (motion-blurred exposures sample the recent past).
#include <vector>

namespace cellguard::sim {

class TimeWarp {
 public:
  // ramp_per_s: max |ds/dt| (> 0).
  explicit TimeWarp(double ramp_per_s = 4.0);

  // From t_s on, s moves towards `factor` (clamped to [0, 1]). t_s must not precede the
  // last command's time (earlier commands are applied at the last command time).
  void command(double t_s, double factor);
  // Program time and speed factor at time t (any t, past or future of the commands).
  double tau(double t_s) const;
  double speed(double t_s) const;
  double target() const { return segments_.back().target; }

 private:
  struct Segment {
    double t0 = 0, tau0 = 0, s0 = 1, target = 1;
  };
  // Within a segment: s ramps linearly from s0 to target, then stays.
  void eval(const Segment& g, double t, double& tau, double& s) const;
  const Segment& segment_at(double t_s) const;

  double ramp_per_s_;
  std::vector<Segment> segments_;  // sorted by t0; the first (t = 0, s = 1) also covers earlier times
};

}  // namespace cellguard::sim
