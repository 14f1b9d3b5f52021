#include <gtest/gtest.h>

#include <random>

#include "robot/danger_zone.hpp"
#include "robot/occupancy.hpp"
#include "robot/zone_property.hpp"
#include "robot_test_util.hpp"

namespace cellguard {
namespace {

using test::cached_model;

TEST(DangerZone, PropertyPosedOccupancyStaysInsideTheZoneForAllSixRobots) {
  int64_t cases = 0;
  for (const auto& name : test::robot_names()) {
    const RobotModel& m = cached_model(name);
    ZonePropertyOptions o;
    // Zones are the expensive part: few states, many profiles each (a case = state + profile).
    o.states = 6;
    o.profiles_per_state = 28;
    o.time_samples = 10;
    o.horizon_s = 0.4;
    o.seed = 1234;
    const ZonePropertyResult r = check_zone_property(m, o);
    EXPECT_EQ(r.escaped_voxels, 0) << name << ": " << r.escaping_cases << " escaping cases";
    EXPECT_GT(r.zone_voxels, 0);
    cases += r.cases;
    std::printf("%s: %lld cases, zone %lld voxels, covered by samples %lld (%.0f%%)\n", name.c_str(),
                (long long)r.cases, (long long)r.zone_voxels, (long long)r.covered_voxels,
                100.0 * double(r.covered_voxels) / double(r.zone_voxels));
  }
  EXPECT_GE(cases, 1000);
}

}  // namespace
}  // namespace cellguard

namespace cellguard {
namespace {

// Brute force: many random admissible profiles integrated finely must stay inside the
// closed-form interval, and the extremal ones must reach its ends.
TEST(JointInterval, ClosedFormMatchesBruteForceIntegration) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0, 1);
  for (int c = 0; c < 400; ++c) {
    Joint j;
    j.max_velocity = 0.5 + 3 * u(rng);
    j.max_accel = 1 + 10 * u(rng);
    j.lower = -1 - 3 * u(rng);
    j.upper = 1 + 3 * u(rng);
    const double T = 0.05 + u(rng);
    const double qd0 = (2 * u(rng) - 1) * j.max_velocity;
    const double brake = qd0 * qd0 / (2 * j.max_accel);
    double q0 = j.lower + (j.upper - j.lower) * u(rng);
    q0 = std::clamp(q0, qd0 < 0 ? j.lower + brake : j.lower, qd0 > 0 ? j.upper - brake : j.upper);
    const JointInterval iv = reachable_interval(q0, qd0, j.max_velocity, j.max_accel, j.lower, j.upper, T);
    ASSERT_LE(iv.lo, q0);
    ASSERT_GE(iv.hi, q0);
    double seen_lo = q0, seen_hi = q0;
    for (int p = 0; p < 60; ++p) {
      // Random piecewise-constant acceleration in 1..8 pieces, integrated in 400 steps.
      const int pieces = 1 + int(rng() % 8);
      std::vector<double> acc(static_cast<size_t>(pieces));
      for (double& a : acc) a = p < 2 ? (p == 0 ? j.max_accel : -j.max_accel) : (2 * u(rng) - 1) * j.max_accel;
      double q = q0, v = qd0;
      bool admissible = true;
      const int steps = 400;
      std::vector<double> qs;
      for (int s = 0; s < steps && admissible; ++s) {
        const double dt = T / steps, a = acc[size_t(s * pieces / steps)];
        const double v1 = std::clamp(v + a * dt, -j.max_velocity, j.max_velocity);
        q += 0.5 * (v + v1) * dt;  // exact for the clamped piece up to O(dt^2) at the knee
        v = v1;
        admissible = q >= j.lower && q <= j.upper;
        qs.push_back(q);
      }
      if (!admissible) continue;
      for (double x : qs) {
        EXPECT_GE(x, iv.lo - 1e-6) << c;
        EXPECT_LE(x, iv.hi + 1e-6) << c;
        seen_lo = std::min(seen_lo, x), seen_hi = std::max(seen_hi, x);
      }
    }
    // Tight: the full-acceleration profiles reach the ends unless a limit cuts them.
    if (iv.hi < j.upper) {
      EXPECT_NEAR(seen_hi, iv.hi, 1e-3 * (1 + iv.hi - iv.lo)) << c;
    }
    if (iv.lo > j.lower) {
      EXPECT_NEAR(seen_lo, iv.lo, 1e-3 * (1 + iv.hi - iv.lo)) << c;
    }
  }
}

TEST(JointInterval, KnownValues) {
  // At rest, a = 4, T = 0.5, no velocity limit reached: +-0.5 a T^2 = +-0.5.
  JointInterval iv = reachable_interval(0.0, 0.0, 10.0, 4.0, -5, 5, 0.5);
  EXPECT_NEAR(iv.lo, -0.5, 1e-12);
  EXPECT_NEAR(iv.hi, 0.5, 1e-12);
  // Cruising at v_max = 1: +1 * T forwards; backwards it brakes 0.25 s then reverses.
  iv = reachable_interval(0.0, 1.0, 1.0, 4.0, -5, 5, 0.5);
  EXPECT_NEAR(iv.hi, 0.5, 1e-12);
  EXPECT_NEAR(iv.lo, 0.0, 1e-12);  // 1*0.5 - 0.5*4*0.25 = 0: never behind the start
  // Position limits clip, and a start outside the limits is kept.
  iv = reachable_interval(0.9, 1.0, 1.0, 4.0, -1, 1, 0.5);
  EXPECT_NEAR(iv.hi, 1.0, 1e-12);
  iv = reachable_interval(1.2, 0.0, 1.0, 4.0, -1, 1, 0.1);
  EXPECT_NEAR(iv.hi, 1.2, 1e-12);
  EXPECT_NEAR(iv.lo, 1.2 - 0.02, 1e-12);
}

TEST(DangerZone, ContainsThePoseAndGrowsWithTheHorizon) {
  const RobotModel& m = test::cached_model("ur10e");
  RobotData d(m);
  BitGrid posed(m.fused_grid()), z0(m.fused_grid()), z1(m.fused_grid()), z2(m.fused_grid());
  const std::vector<double> q = {0.3, -1.2, 1.3, -1.5, -1.57, 0.2}, qd(6, 0.3);
  posed_occupancy(m, q, d, posed);
  swept_zone(m, q, qd, 0.0, d, z0);
  swept_zone(m, q, qd, 0.15, d, z1);
  swept_zone(m, q, qd, 0.3, d, z2);
  EXPECT_EQ(d.sweep_outside, 0);
  EXPECT_EQ(posed.count_and(z0), posed.count());
  EXPECT_EQ(z0.count_and(z1), z0.count());
  EXPECT_EQ(z1.count_and(z2), z1.count());
  EXPECT_LT(z0.count(), z1.count());
  EXPECT_LT(z1.count(), z2.count());
  // The warning zone contains the danger zone.
  const TimingConfig timing;
  danger_zone(m, timing, q, qd, d, z1);
  warning_zone(m, timing, q, qd, d, z2);
  EXPECT_EQ(z1.count_and(z2), z1.count());
  EXPECT_GT(z2.count(), z1.count());
}

// Paper: "the danger zone will extend further in the direction that it is currently moving".
TEST(DangerZone, ExtendsFurtherInTheDirectionOfMotion) {
  const RobotModel& m = test::cached_model("ur10e");
  RobotData d(m);
  BitGrid zone(m.fused_grid());
  const std::vector<double> q = {0.0, -0.3, 0.3, -1.5, -1.57, 0.0};
  for (double sign : {1.0, -1.0}) {
    std::vector<double> qd(6, 0.0);
    qd[0] = sign * m.joints()[0].max_velocity;  // base turning at full speed
    swept_zone(m, q, qd, 0.4, d, zone);
    // Count zone voxels on each side of the arm's vertical plane (the arm points along
    // the base frame's x axis, rotated by the base yaw).
    const Pose3d& T = m.T_world_base();
    const Vec3d side = T.linear() * Vec3d::UnitY();
    int64_t ahead = 0, behind = 0;
    zone.for_each_set([&](int x, int y, int z) {
      const double s = (m.fused_grid().center_of({x, y, z}) - T.translation()).dot(side);
      (s * sign > 0.1 ? ahead : (s * sign < -0.1 ? behind : ahead)) += std::abs(s) > 0.1;
    });
    EXPECT_GT(ahead, 2 * behind) << "sign " << sign << ": ahead " << ahead << " behind " << behind;
  }
}

TEST(DangerZone, AttachedPayloadEnlargesTheZoneAndDetachingRestoresIt) {
  RobotConfig c = test::test_config("ur10e");
  ToolConfig box;
  box.id = "part";
  box.link = "tool0";
  box.box_size_m = Vec3d(0.3, 0.3, 0.3);
  box.T_link_tool = pose_from_xyz_rpy({0, 0, 0.2}, {0, 0, 0});
  c.tools.push_back(box);
  const RobotModel m = RobotModel::load(c, test::test_grid(0.05));
  ASSERT_EQ(m.tools().size(), 1u);
  RobotData d(m);
  BitGrid with(m.fused_grid()), without(m.fused_grid()), posed(m.fused_grid());
  const std::vector<double> q = {0.3, -1.2, 1.3, -1.5, -1.57, 0.2}, qd = {0.5, -0.4, 0.3, 0.8, 0.2, 0.1};
  swept_zone(m, q, qd, 0.4, d, with);
  posed_occupancy(m, q, d, posed);
  const int64_t posed_with = posed.count();
  detach_tool(d, 0);
  swept_zone(m, q, qd, 0.4, d, without);
  posed_occupancy(m, q, d, posed);
  EXPECT_LT(posed.count(), posed_with);
  EXPECT_EQ(without.count_and(with), without.count());
  EXPECT_GT(with.count(), without.count() + 50);
  attach_tool(d, 0);
  BitGrid again(m.fused_grid());
  swept_zone(m, q, qd, 0.4, d, again);
  EXPECT_TRUE(again == with);  // deterministic, same buffers
  // The payload's own motion stays inside the zone.
  ZonePropertyOptions o;
  o.states = 2;
  o.profiles_per_state = 10;
  const ZonePropertyResult r = check_zone_property(m, o);
  EXPECT_EQ(r.escaped_voxels, 0);
}

TEST(StoppingDistance, FastestPointAndSeparationTerms) {
  const RobotModel& m = test::cached_model("ur10e");
  RobotData d(m);
  const TimingConfig timing;
  const std::vector<double> q = {0.0, -0.3, 0.3, -1.5, -1.57, 0.0};
  std::vector<double> qd(6, 0.0);
  StoppingDistance s = stopping_distance(m, timing, q, qd, d);
  EXPECT_EQ(s.fastest_point_speed_m_s, 0.0);
  EXPECT_GT(s.total_m(), 0.0);  // it can still accelerate before it stops
  qd[0] = 1.0;
  s = stopping_distance(m, timing, q, qd, d);
  // Base at 1 rad/s: the farthest point (about 1.2-1.5 m out) moves about that fast.
  EXPECT_GT(s.fastest_point_speed_m_s, 1.0);
  EXPECT_LT(s.fastest_point_speed_m_s, 1.8);
  EXPECT_GT(s.reaction_distance_m, s.fastest_point_speed_m_s * (timing.sensor_period_s + timing.processing_latency_s) * 0.99);
  EXPECT_GT(s.stopping_distance_m, 0.0);
  // An upper bound: every sampled trajectory point moves less than it.
  const double bound = s.total_m();
  RobotData d2(m);
  forward_kinematics(m, q, d2);
  const Vec3d tool0 = frame_pose(m, d2, m.frame_index("tool0")).translation();
  std::vector<double> q2 = q;
  q2[0] += 1.0 * timing.danger_horizon_s();
  forward_kinematics(m, q2, d2);
  EXPECT_LT((frame_pose(m, d2, m.frame_index("tool0")).translation() - tool0).norm(), bound);
}

}  // namespace
}  // namespace cellguard
