#include "sim/robot_program.hpp"

#include <algorithm>
#include <cmath>

namespace cellguard::sim {

Trapezoid Trapezoid::fit(std::span<const double> delta, std::span<const double> v_max,
                         std::span<const double> a_max) {
  // With a common shape, joint j needs |d_j| / (T - ta) <= v_j and |d_j| / (ta (T - ta)) <= a_j.
  // Writing c = T - ta: c >= Dv = max |d|/v, ta c >= Da = max |d|/a, ta <= c. T = c + Da / c is
  // increasing for c >= sqrt(Da), so the optimum is c = max(Dv, sqrt(Da)), ta = Da / c.
  double dv = 0, da = 0;
  for (size_t j = 0; j < delta.size(); ++j) {
    dv = std::max(dv, std::abs(delta[j]) / v_max[j]);
    da = std::max(da, std::abs(delta[j]) / a_max[j]);
  }
  Trapezoid t;
  if (da <= 0) return t;
  const double c = std::max(dv, std::sqrt(da));
  t.accel_s = da / c;
  t.duration_s = c + t.accel_s;
  return t;
}

void Trapezoid::eval(double t, double& s, double& sd) const {
  if (duration_s <= 0 || t >= duration_s) {  // no move, or done
    s = 1.0;
    sd = 0;
    return;
  }
  if (t <= 0) {
    s = sd = 0;
    return;
  }
  const double c = duration_s - accel_s;     // start of deceleration
  const double a = 1.0 / (accel_s * c);      // normalised acceleration
  if (t < accel_s) {
    s = 0.5 * a * t * t;
    sd = a * t;
  } else if (t <= c) {
    s = 0.5 * a * accel_s * accel_s + (t - accel_s) / c;
    sd = 1.0 / c;
  } else {
    const double r = duration_s - t;
    s = 1.0 - 0.5 * a * r * r;
    sd = a * r;
  }
}

JointTrajectory::JointTrajectory(const RobotProgram& p, std::vector<double> v_max, std::vector<double> a_max)
    : waypoints_(p.waypoints_rad), home_(p.home_rad), dwell_s_(p.dwell_s), start_s_(p.start_s), cycle_(p.cycle) {
  dof_ = waypoints_.empty() ? int(v_max.size()) : int(waypoints_.front().size());
  for (auto& v : v_max) v *= p.speed_fraction;
  for (auto& a : a_max) a *= p.accel_fraction;
  const int n = int(waypoints_.size());
  const int moves = n < 2 ? 0 : (cycle_ ? n : n - 1);
  std::vector<double> delta(static_cast<size_t>(dof_), 0.0);
  double t = 0;
  for (int m = 0; m < moves; ++m) {
    const int from = m, to = (m + 1) % n;
    for (int j = 0; j < dof_; ++j) delta[size_t(j)] = waypoints_[size_t(to)][size_t(j)] - waypoints_[size_t(from)][size_t(j)];
    t += dwell_s_;
    Move mv;
    mv.t0_s = t;
    mv.profile = Trapezoid::fit(delta, v_max, a_max);
    mv.from = from;
    mv.to = to;
    moves_.push_back(mv);
    t += mv.profile.duration_s;
  }
  cycle_s_ = t;
  if (!home_.empty() && !waypoints_.empty()) {
    for (int j = 0; j < dof_; ++j) delta[size_t(j)] = waypoints_.front()[size_t(j)] - home_[size_t(j)];
    lead_ = Trapezoid::fit(delta, v_max, a_max);
  }
}

void JointTrajectory::at(double t_s, std::span<double> q, std::span<double> qd) const {
  for (int j = 0; j < dof_; ++j) qd[size_t(j)] = 0;
  if (waypoints_.empty()) {
    for (int j = 0; j < dof_; ++j) q[size_t(j)] = 0;
    return;
  }
  double t = t_s - start_s_;
  if (!home_.empty() && t < lead_.duration_s) {  // at home, or on the way to the first waypoint
    double s = 0, sd = 0;
    if (t > 0) lead_.eval(t, s, sd);
    for (int j = 0; j < dof_; ++j) {
      const double d = waypoints_.front()[size_t(j)] - home_[size_t(j)];
      q[size_t(j)] = home_[size_t(j)] + d * s;
      qd[size_t(j)] = d * sd;
    }
    return;
  }
  t -= lead_.duration_s;
  if (moves_.empty() || t <= 0) {
    for (int j = 0; j < dof_; ++j) q[size_t(j)] = waypoints_.front()[size_t(j)];
    return;
  }
  if (cycle_ && cycle_s_ > 0) {
    t = std::fmod(t, cycle_s_);
  } else if (t >= cycle_s_) {
    for (int j = 0; j < dof_; ++j) q[size_t(j)] = waypoints_.back()[size_t(j)];
    return;
  }
  // The move in progress (or the dwell before it).
  const Move* mv = &moves_.front();
  for (const auto& m : moves_)
    if (t >= m.t0_s - dwell_s_) mv = &m;
  double s, sd;
  mv->profile.eval(t - mv->t0_s, s, sd);
  const auto& a = waypoints_[size_t(mv->from)];
  const auto& b = waypoints_[size_t(mv->to)];
  for (int j = 0; j < dof_; ++j) {
    const double d = b[size_t(j)] - a[size_t(j)];
    q[size_t(j)] = a[size_t(j)] + d * s;
    qd[size_t(j)] = d * sd;
  }
}

}  // namespace cellguard::sim
