// The closed-loop time warp: program time advances at the commanded speed, with the speed
// changing at a bounded rate, and tau is the exact integral of the speed.
#include <gtest/gtest.h>

#include <random>

#include "sim/time_warp.hpp"

using cellguard::sim::TimeWarp;

TEST(TimeWarp, FullSpeedWithoutCommands) {
  TimeWarp w(4.0);
  for (double t : {-1.0, 0.0, 0.3, 12.5}) {
    EXPECT_DOUBLE_EQ(w.tau(t), t);
    EXPECT_DOUBLE_EQ(w.speed(t), 1.0);
  }
}

TEST(TimeWarp, HaltStopsWithinTheRampAndStays) {
  TimeWarp w(4.0);  // 0.25 s from full speed to rest
  w.command(1.0, 0.0);
  EXPECT_DOUBLE_EQ(w.speed(1.0), 1.0);
  EXPECT_NEAR(w.speed(1.125), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(w.speed(1.25), 0.0);
  EXPECT_NEAR(w.tau(1.25), 1.0 + 0.125, 1e-12);  // area under the ramp
  EXPECT_NEAR(w.tau(5.0), 1.125, 1e-12);
  w.command(6.0, 1.0);
  EXPECT_NEAR(w.tau(6.25), 1.125 + 0.125, 1e-12);
  EXPECT_NEAR(w.tau(7.0), 1.25 + 0.75, 1e-12);
  // the past is unchanged by later commands
  EXPECT_NEAR(w.tau(1.125), 1.0 + 0.125 * (1.0 + 0.5) / 2.0 * 1.0, 1e-12);
}

TEST(TimeWarp, TauIsTheIntegralOfSpeedAndSpeedIsRateLimited) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> gap(0.01, 0.4), factor(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    TimeWarp w(4.0);
    double t = 0;
    for (int k = 0; k < 20; ++k) {
      t += gap(rng);
      const double f = factor(rng);
      w.command(t, f < 0.3 ? 0.0 : f > 0.7 ? 1.0 : f);
    }
    const double h = 1e-4;
    double integral = w.tau(0.0);
    for (double x = 0.0; x < t + 1.0; x += h) {
      const double s0 = w.speed(x), s1 = w.speed(x + h);
      ASSERT_LE(std::abs(s1 - s0), 4.0 * h + 1e-9);
      ASSERT_GE(s0, 0.0);
      ASSERT_LE(s0, 1.0);
      integral += 0.5 * (s0 + s1) * h;
      ASSERT_NEAR(w.tau(x + h), integral, 1e-6);
    }
  }
}
