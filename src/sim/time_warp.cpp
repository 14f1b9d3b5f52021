#include "sim/time_warp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cellguard::sim {

TimeWarp::TimeWarp(double ramp_per_s) : ramp_per_s_(ramp_per_s > 0 ? ramp_per_s : 4.0) {
  // Before any command the robot runs at full speed with tau = t.
  segments_.push_back({0.0, 0.0, 1.0, 1.0});
}

void TimeWarp::eval(const Segment& g, double t, double& tau, double& s) const {
  const double dt = t - g.t0;
  const double t_ramp = std::abs(g.target - g.s0) / ramp_per_s_;
  const double slope = g.target >= g.s0 ? ramp_per_s_ : -ramp_per_s_;
  if (dt <= 0) {  // before the segment (only the first one is evaluated there)
    s = g.s0;
    tau = g.tau0 + g.s0 * dt;
  } else if (dt <= t_ramp) {
    s = g.s0 + slope * dt;
    tau = g.tau0 + g.s0 * dt + 0.5 * slope * dt * dt;
  } else {
    s = g.target;
    tau = g.tau0 + g.s0 * t_ramp + 0.5 * slope * t_ramp * t_ramp + g.target * (dt - t_ramp);
  }
}

const TimeWarp::Segment& TimeWarp::segment_at(double t_s) const {
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t_s,
                             [](double t, const Segment& g) { return t < g.t0; });
  return it == segments_.begin() ? segments_.front() : *(it - 1);
}

void TimeWarp::command(double t_s, double factor) {
  factor = std::clamp(factor, 0.0, 1.0);
  Segment& last = segments_.back();
  if (factor == last.target) return;
  t_s = std::max(t_s, last.t0);
  Segment next;
  next.t0 = t_s;
  eval(last, t_s, next.tau0, next.s0);
  next.target = factor;
  if (t_s == last.t0) {
    last = next;  // replaces a command issued at the same instant
  } else {
    segments_.push_back(next);
  }
}

double TimeWarp::tau(double t_s) const {
  double tau = 0, s = 0;
  eval(segment_at(t_s), t_s, tau, s);
  return tau;
}

double TimeWarp::speed(double t_s) const {
  double tau = 0, s = 0;
  eval(segment_at(t_s), t_s, tau, s);
  return s;
}

}  // namespace cellguard::sim
