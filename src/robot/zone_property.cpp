#include "robot/zone_property.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "robot/danger_zone.hpp"
#include "robot/occupancy.hpp"

namespace cellguard {
namespace {

// Advances (q, v) by dt under acceleration a with |v| saturating at v_max.
void advance(double& q, double& v, double a, double dt, double v_max) {
  if (a == 0.0 || (a > 0 && v >= v_max) || (a < 0 && v <= -v_max)) {
    q += v * dt;
    return;
  }
  const double target = a > 0 ? v_max : -v_max;
  const double ts = (target - v) / a;
  if (ts < dt) {
    q += v * ts + 0.5 * a * ts * ts + target * (dt - ts);
    v = target;
  } else {
    q += v * dt + 0.5 * a * dt * dt;
    v += a * dt;
  }
}

}  // namespace

double JointProfile::position(double t) const {
  double q = q0, v = qd0, now = 0.0;
  for (size_t s = 0; s < accel.size() && now < t; ++s) {
    const double end = s + 1 < switch_s.size() ? std::min(switch_s[s + 1], t) : t;
    advance(q, v, accel[s], end - now, v_max);
    now = end;
  }
  // Admissible profiles stay within the limits; this only removes rounding overshoot.
  return std::clamp(q, lower, upper);
}

bool JointProfile::admissible(double horizon_s, int steps) const {
  const double slack = 1e-9;
  for (int i = 0; i <= steps; ++i) {
    double q = q0, v = qd0, now = 0.0;
    const double t = horizon_s * i / steps;
    for (size_t s = 0; s < accel.size() && now < t; ++s) {
      const double end = s + 1 < switch_s.size() ? std::min(switch_s[s + 1], t) : t;
      advance(q, v, accel[s], end - now, v_max);
      now = end;
    }
    if (q < lower - slack || q > upper + slack) return false;
  }
  return true;
}

namespace {

JointProfile random_profile_base(double q0, double qd0, const Joint& j) {
  JointProfile p;
  p.q0 = q0, p.qd0 = qd0, p.v_max = j.max_velocity, p.a_max = j.max_accel;
  p.lower = j.bounded() ? j.lower : -1e300;
  p.upper = j.bounded() ? j.upper : 1e300;
  return p;
}

JointProfile random_profile(std::mt19937& rng, double q0, double qd0, const Joint& j, double horizon) {
  JointProfile p = random_profile_base(q0, qd0, j);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int kind = int(rng() % 3);
  p.switch_s.push_back(0.0);
  if (kind == 0) {  // bang-bang: full acceleration one way, maybe switching once
    const double sign = (rng() & 1) ? 1.0 : -1.0;
    p.accel.push_back(sign * j.max_accel);
    if (rng() & 1) {
      p.switch_s.push_back(u01(rng) * horizon);
      p.accel.push_back(-sign * j.max_accel);
    }
  } else if (kind == 1) {  // extremal: straight to the interval end
    p.accel.push_back(((rng() & 1) ? 1.0 : -1.0) * j.max_accel);
  } else {  // random piecewise constant
    const int segments = 1 + int(rng() % 6);
    for (int s = 0; s < segments; ++s) {
      if (s > 0) p.switch_s.push_back(horizon * s / segments);
      p.accel.push_back((2.0 * u01(rng) - 1.0) * j.max_accel);
    }
  }
  return p;
}

}  // namespace

// Brakes at full deceleration, then holds: admissible whenever the state is.
JointProfile braking_profile(double q0, double qd0, const Joint& j, double horizon) {
  JointProfile p = random_profile_base(q0, qd0, j);
  p.switch_s = {0.0};
  p.accel = {qd0 > 0 ? -j.max_accel : j.max_accel};
  const double t_stop = std::abs(qd0) / j.max_accel;
  if (t_stop < horizon) {
    p.switch_s.push_back(t_stop);
    p.accel.push_back(0.0);
  }
  return p;
}

// Moves q0 away from a limit the joint could not brake before (an inadmissible state).
double feasible_position(double q0, double qd0, const Joint& j) {
  if (!j.bounded()) return q0;
  const double brake = qd0 * qd0 / (2.0 * j.max_accel);
  const double lo = qd0 < 0 ? j.lower + brake : j.lower, hi = qd0 > 0 ? j.upper - brake : j.upper;
  return lo <= hi ? std::clamp(q0, lo, hi) : 0.5 * (j.lower + j.upper);
}

ZonePropertyResult check_zone_property(const RobotModel& model, const ZonePropertyOptions& o) {
  ZonePropertyResult r;
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  RobotData data(model);
  BitGrid zone(model.fused_grid()), posed(model.fused_grid()), covered(model.fused_grid());
  const int dof = model.dof();
  const size_t n = static_cast<size_t>(dof);
  std::vector<double> q(n), qd(n), qt(n);
  std::vector<JointProfile> prof(n);
  for (int s = 0; s < o.states; ++s) {
    const bool full_speed = u01(rng) < o.max_speed_fraction;
    for (int d = 0; d < dof; ++d) {
      const Joint& j = model.joints()[size_t(model.dof_joints()[size_t(d)])];
      const double lo = j.bounded() ? j.lower : -M_PI, hi = j.bounded() ? j.upper : M_PI;
      q[size_t(d)] = lo + (hi - lo) * u01(rng);
      qd[size_t(d)] = full_speed ? ((rng() & 1) ? 1.0 : -1.0) * j.max_velocity
                                 : (2.0 * u01(rng) - 1.0) * j.max_velocity;
      q[size_t(d)] = feasible_position(q[size_t(d)], qd[size_t(d)], j);
    }
    swept_zone(model, q, qd, o.horizon_s, data, zone);
    r.zone_voxels += zone.count();
    covered.clear();
    for (int p = 0; p < o.profiles_per_state; ++p) {
      for (int d = 0; d < dof; ++d) {
        const Joint& j = model.joints()[size_t(model.dof_joints()[size_t(d)])];
        // Profiles that would run through a limit are not admissible: draw again, and
        // brake when nothing else fits.
        int tries = 0;
        do prof[size_t(d)] = random_profile(rng, q[size_t(d)], qd[size_t(d)], j, o.horizon_s);
        while (!prof[size_t(d)].admissible(o.horizon_s, 64) && ++tries < 20);
        if (tries == 20) prof[size_t(d)] = braking_profile(q[size_t(d)], qd[size_t(d)], j, o.horizon_s);
      }
      bool escaped = false;
      for (int k = 0; k < o.time_samples; ++k) {
        // Evenly spread times with a random offset, both ends included.
        const double t = k == o.time_samples - 1 ? o.horizon_s
                                                 : o.horizon_s * (k + u01(rng)) / (o.time_samples - 1);
        for (int d = 0; d < dof; ++d) qt[size_t(d)] = prof[size_t(d)].position(k == 0 ? 0.0 : t);
        posed_occupancy(model, qt, data, posed);
        covered |= posed;
        const int64_t out = posed.count() - posed.count_and(zone);
        r.escaped_voxels += out;
        escaped |= out > 0;
        ++r.checks;
      }
      r.escaping_cases += escaped;
      ++r.cases;
    }
    r.covered_voxels += covered.count_and(zone);
  }
  return r;
}

}  // namespace cellguard
