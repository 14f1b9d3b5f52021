// Trapezoidal joint profiles: synchronised, within velocity and acceleration limits, exact
// waypoints, and minimal (the binding joint saturates its limit).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sim/robot_program.hpp"

namespace cellguard::sim {
namespace {

TEST(Trapezoid, RandomMovesRespectLimitsReachTheTargetAndAreTight) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0, 1);
  for (int c = 0; c < 2000; ++c) {
    const int dof = 1 + c % 7;
    const size_t n = static_cast<size_t>(dof);
    std::vector<double> d(n), v(n), a(n);
    for (int j = 0; j < dof; ++j) {
      d[size_t(j)] = (U(rng) - 0.5) * (c % 5 == 0 ? 0.05 : 6.0);
      v[size_t(j)] = 0.2 + 3 * U(rng);
      a[size_t(j)] = 0.5 + 10 * U(rng);
    }
    const Trapezoid t = Trapezoid::fit(d, v, a);
    ASSERT_GT(t.duration_s, 0);
    ASSERT_LE(t.accel_s, 0.5 * t.duration_s + 1e-12);
    double s_prev = 0, sd_prev = 0, max_v_ratio = 0, max_a_ratio = 0;
    const int steps = 2000;
    const double dt = t.duration_s / steps;
    for (int k = 0; k <= steps; ++k) {
      double s, sd;
      t.eval(k * dt, s, sd);
      ASSERT_GE(s, s_prev - 1e-12);
      ASSERT_LE(s, 1.0 + 1e-12);
      if (k > 0) {
        for (int j = 0; j < dof; ++j) {
          const double qd = std::abs(d[size_t(j)]) * sd;
          const double qdd = std::abs(d[size_t(j)]) * std::abs(sd - sd_prev) / dt;
          EXPECT_LE(qd, v[size_t(j)] * (1 + 1e-9));
          EXPECT_LE(qdd, a[size_t(j)] * (1 + 1e-6));
          max_v_ratio = std::max(max_v_ratio, qd / v[size_t(j)]);
          max_a_ratio = std::max(max_a_ratio, qdd / a[size_t(j)]);
        }
      }
      s_prev = s;
      sd_prev = sd;
    }
    EXPECT_NEAR(s_prev, 1.0, 1e-12);
    // Minimal time: either some joint reaches its velocity limit or (triangular profile)
    // some joint uses its full acceleration.
    EXPECT_GT(std::max(max_v_ratio, max_a_ratio), 0.99);
  }
}

TEST(JointTrajectory, CyclesThroughWaypointsWithDwellAndReportsVelocity) {
  RobotProgram p;
  p.waypoints_rad = {{0.0, 0.0}, {1.0, -0.5}, {0.5, 0.5}};
  p.speed_fraction = 0.5;
  p.dwell_s = 0.25;
  p.start_s = 1.0;
  const JointTrajectory tr(p, {2.0, 2.0}, {4.0, 4.0});
  std::vector<double> q(2), qd(2);
  tr.at(0.5, q, qd);
  EXPECT_EQ(q[0], 0.0);
  EXPECT_EQ(qd[0], 0.0);
  tr.at(1.0 + 0.1, q, qd);  // dwelling at the first waypoint
  EXPECT_EQ(q[0], 0.0);
  // Numeric derivative agrees with the reported velocity; speeds within the scaled limit.
  for (double t = 1.0; t < 1.0 + 2 * tr.cycle_s(); t += 0.013) {
    std::vector<double> q1(2), q2(2), tmp(2);
    tr.at(t, q, qd);
    tr.at(t - 1e-5, q1, tmp);
    tr.at(t + 1e-5, q2, tmp);
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR((q2[size_t(j)] - q1[size_t(j)]) / 2e-5, qd[size_t(j)], 1e-3);
      EXPECT_LE(std::abs(qd[size_t(j)]), 1.0 + 1e-9);
    }
  }
  // The cycle is periodic.
  std::vector<double> qa(2), qb(2), tmp(2);
  tr.at(1.0 + 0.7, qa, tmp);
  tr.at(1.0 + 0.7 + tr.cycle_s(), qb, tmp);
  EXPECT_NEAR(qa[0], qb[0], 1e-9);
  EXPECT_NEAR(qa[1], qb[1], 1e-9);
}

TEST(JointTrajectory, RestsAtHomeThenMovesOnceToTheFirstWaypointAndCycles) {
  RobotProgram p;
  p.waypoints_rad = {{0.0, 0.0}, {1.0, -0.5}};
  p.home_rad = {0.4, 1.2};
  p.dwell_s = 0.2;
  p.start_s = 1.0;
  const JointTrajectory tr(p, {2.0, 2.0}, {4.0, 4.0});
  std::vector<double> q(2), qd(2), q1(2), q2(2), tmp(2);
  tr.at(0.3, q, qd);
  EXPECT_EQ(q[0], 0.4);
  EXPECT_EQ(q[1], 1.2);
  EXPECT_EQ(qd[1], 0.0);
  ASSERT_GT(tr.cycle_start_s(), 1.0);
  tr.at(tr.cycle_start_s(), q, qd);  // arrived, about to dwell
  EXPECT_NEAR(q[0], 0.0, 1e-12);
  EXPECT_NEAR(q[1], 0.0, 1e-12);
  EXPECT_NEAR(qd[1], 0.0, 1e-12);
  for (double t = 1.0; t < tr.cycle_start_s() + 2 * tr.cycle_s(); t += 0.011) {  // continuous, within limits
    tr.at(t, q, qd);
    tr.at(t - 1e-5, q1, tmp);
    tr.at(t + 1e-5, q2, tmp);
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR((q2[size_t(j)] - q1[size_t(j)]) / 2e-5, qd[size_t(j)], 1e-3) << t;
      EXPECT_LE(std::abs(qd[size_t(j)]), 2.0 + 1e-9);
    }
  }
  tr.at(tr.cycle_start_s() + 0.3, q1, tmp);  // the home pose is never visited again
  tr.at(tr.cycle_start_s() + 0.3 + 3 * tr.cycle_s(), q2, tmp);
  EXPECT_NEAR(q1[0], q2[0], 1e-9);
  EXPECT_NEAR(q1[1], q2[1], 1e-9);
}

}  // namespace
}  // namespace cellguard::sim
