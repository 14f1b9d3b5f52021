#include "safety/decision.hpp"

#include <gtest/gtest.h>

#include "scene.hpp"

namespace cellguard::safety {
namespace {

constexpr double kPeriod = 0.0625;  // exact in binary: no rounding at the hold boundary

RobotCheck check_at(ZoneLevel level, int component = 0, int track = 7, double sep_m = 0.3) {
  RobotCheck c;
  c.level = level;
  if (level != ZoneLevel::clear) {
    ZoneContact k;
    k.component_id = component;
    k.track_id = track;
    k.danger_separation_m = sep_m;
    k.in_danger = level == ZoneLevel::danger;
    k.in_warning = true;
    k.observed_voxels = 120;
    k.unobserved_voxels = 30;
    k.person_point_observed = true;
    k.danger_point_m = Vec3d(0.5, 0.0, 1.0);
    c.contacts.push_back(k);
    c.nearest = 0;
    c.min_danger_separation_m = sep_m;
  }
  return c;
}

SafetyConfig safety_config() {
  SafetyConfig s;
  s.resume_hold_s = 0.5;  // 8 cycles
  s.slow_speed_factor = 0.3;
  return s;
}

// Runs the robot through a sequence of levels, one per cycle, and returns the commands.
std::vector<RobotCommand> run_levels(DecisionMaker& dm, const std::vector<ZoneLevel>& levels, int& cycle) {
  std::vector<RobotCommand> out;
  for (ZoneLevel l : levels) {
    const RobotCheck c = check_at(l);
    out.push_back(dm.update(kPeriod * cycle++, std::span<const RobotCheck>(&c, 1), {})[0].command);
  }
  return out;
}

TEST(DecisionMaker, StartsHaltedUntilTheHoldHasPassed) {
  DecisionMaker dm({"ur10e"}, safety_config());
  int cycle = 0;
  const auto cmds = run_levels(dm, std::vector<ZoneLevel>(10, ZoneLevel::clear), cycle);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(cmds[size_t(i)], RobotCommand::halt) << i;
  EXPECT_EQ(cmds[8], RobotCommand::run);
  DecisionMaker dm2({"ur10e"}, safety_config());
  const RobotCheck c = check_at(ZoneLevel::clear);
  EXPECT_EQ(dm2.update(0.0, std::span<const RobotCheck>(&c, 1), {})[0].cause.kind, CauseKind::startup);
}

TEST(DecisionMaker, HaltsAtOnceAndResumesOnlyAfterTheHold) {
  DecisionMaker dm({"ur10e"}, safety_config());
  int cycle = 0;
  run_levels(dm, std::vector<ZoneLevel>(9, ZoneLevel::clear), cycle);  // past startup
  ASSERT_EQ(dm.decisions()[0].command, RobotCommand::run);
  // Danger for 3 cycles: HALT from the first one.
  auto cmds = run_levels(dm, {ZoneLevel::danger, ZoneLevel::danger, ZoneLevel::danger}, cycle);
  for (RobotCommand c : cmds) EXPECT_EQ(c, RobotCommand::halt);
  const Decision& d = dm.decisions()[0];
  EXPECT_EQ(d.cause.kind, CauseKind::danger_zone);
  ASSERT_EQ(d.cause.contacts.size(), 1u);
  EXPECT_EQ(d.cause.contacts[0].track_id, 7);
  EXPECT_DOUBLE_EQ(d.speed_factor, 0.0);
  // Clear: the first clear cycle starts the hold; 8 clear cycles (0.5 s) later RUN.
  cmds = run_levels(dm, std::vector<ZoneLevel>(10, ZoneLevel::clear), cycle);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(cmds[size_t(i)], RobotCommand::halt) << i;
  EXPECT_EQ(cmds[8], RobotCommand::run);
  EXPECT_EQ(cmds[9], RobotCommand::run);
}

TEST(DecisionMaker, CauseStaysRecordedWhileHolding) {
  DecisionMaker dm({"ur10e"}, safety_config());
  int cycle = 0;
  run_levels(dm, std::vector<ZoneLevel>(9, ZoneLevel::clear), cycle);
  run_levels(dm, {ZoneLevel::danger}, cycle);
  const double cause_time = kPeriod * (cycle - 1);
  run_levels(dm, {ZoneLevel::clear, ZoneLevel::clear}, cycle);
  const Decision& d = dm.decisions()[0];
  EXPECT_EQ(d.command, RobotCommand::halt);
  EXPECT_EQ(d.requested, RobotCommand::run);
  EXPECT_TRUE(d.holding);
  EXPECT_DOUBLE_EQ(d.hold_remaining_s, 0.5 - kPeriod);
  EXPECT_EQ(d.cause.kind, CauseKind::danger_zone);
  EXPECT_DOUBLE_EQ(d.cause.time_s, cause_time);
  EXPECT_EQ(d.cause.contacts[0].component_id, 0);
  EXPECT_EQ(d.cause.contacts[0].unobserved_voxels, 30);
}

TEST(DecisionMaker, FlickerRestartsTheHold) {
  DecisionMaker dm({"ur10e"}, safety_config());
  int cycle = 0;
  run_levels(dm, std::vector<ZoneLevel>(9, ZoneLevel::clear), cycle);
  std::vector<ZoneLevel> seq = {ZoneLevel::danger};
  for (int i = 0; i < 6; ++i) seq.push_back(ZoneLevel::clear);
  seq.push_back(ZoneLevel::danger);  // back before the hold ran out
  for (int i = 0; i < 9; ++i) seq.push_back(ZoneLevel::clear);
  const auto cmds = run_levels(dm, seq, cycle);
  for (size_t i = 0; i < 16; ++i) EXPECT_EQ(cmds[i], RobotCommand::halt) << i;
  EXPECT_EQ(cmds[16], RobotCommand::run);
}

TEST(DecisionMaker, HaltToSlowToRunEachAfterItsHold) {
  DecisionMaker dm({"ur10e"}, safety_config());
  int cycle = 0;
  run_levels(dm, std::vector<ZoneLevel>(9, ZoneLevel::clear), cycle);
  // Warning → SLOW at once; then danger → HALT at once.
  auto cmds = run_levels(dm, {ZoneLevel::warning, ZoneLevel::danger}, cycle);
  EXPECT_EQ(cmds[0], RobotCommand::slow);
  EXPECT_EQ(cmds[1], RobotCommand::halt);
  // The person steps back into the warning zone and stays there 12 cycles.
  cmds = run_levels(dm, std::vector<ZoneLevel>(12, ZoneLevel::warning), cycle);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(cmds[size_t(i)], RobotCommand::halt) << i;
  for (int i = 8; i < 12; ++i) EXPECT_EQ(cmds[size_t(i)], RobotCommand::slow) << i;
  EXPECT_EQ(dm.decisions()[0].cause.kind, CauseKind::warning_zone);
  EXPECT_DOUBLE_EQ(dm.decisions()[0].speed_factor, 0.3);
  // Then leaves: SLOW for the hold, then RUN.
  cmds = run_levels(dm, std::vector<ZoneLevel>(9, ZoneLevel::clear), cycle);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(cmds[size_t(i)], RobotCommand::slow) << i;
  EXPECT_EQ(cmds[8], RobotCommand::run);
  EXPECT_EQ(dm.decisions()[0].cause.kind, CauseKind::none);
}

TEST(DecisionMaker, RobotsAreIndependent) {
  DecisionMaker dm({"left", "right"}, safety_config());
  const RobotCheck clear = check_at(ZoneLevel::clear);
  const RobotCheck danger = check_at(ZoneLevel::danger);
  std::vector<RobotCheck> checks = {clear, clear};
  for (int i = 0; i < 9; ++i) dm.update(kPeriod * i, checks, {});
  checks[1] = danger;
  const auto& d = dm.update(kPeriod * 9, checks, {});
  EXPECT_EQ(d[0].command, RobotCommand::run);
  EXPECT_EQ(d[1].command, RobotCommand::halt);
  EXPECT_EQ(d[0].robot_id, "left");
  EXPECT_EQ(d[1].robot_id, "right");
  EXPECT_TRUE(d[1].changed);
  EXPECT_FALSE(d[0].changed);
}

TEST(DecisionMaker, FaultsHaltTheRobotsTheyConcernAndRecoverThroughTheHold) {
  DecisionMaker dm({"left", "right"}, safety_config());
  const std::vector<RobotCheck> checks = {check_at(ZoneLevel::clear), check_at(ZoneLevel::clear)};
  int cycle = 0;
  for (; cycle < 9; ++cycle) dm.update(kPeriod * cycle, checks, {});
  // A robot-state fault for "right" halts only "right".
  const Fault robot_fault{FaultKind::robot_state, "right", "joint state 0.3 s old"};
  auto d = dm.update(kPeriod * cycle++, checks, std::span<const Fault>(&robot_fault, 1));
  EXPECT_EQ(d[0].command, RobotCommand::run);
  EXPECT_EQ(d[1].command, RobotCommand::halt);
  EXPECT_EQ(d[1].cause.kind, CauseKind::fault);
  EXPECT_EQ(d[1].cause.fault_kind, FaultKind::robot_state);
  EXPECT_EQ(d[1].cause.fault_source, "right");
  EXPECT_EQ(d[1].cause.fault_reason, "joint state 0.3 s old");
  // A sensor fault halts both.
  const Fault sensor_fault{FaultKind::missing_frame, "range_ne", "no frame for 0.2 s"};
  d = dm.update(kPeriod * cycle++, checks, std::span<const Fault>(&sensor_fault, 1));
  EXPECT_EQ(d[0].command, RobotCommand::halt);
  EXPECT_EQ(d[1].command, RobotCommand::halt);
  EXPECT_EQ(d[0].cause.fault_source, "range_ne");
  // Recovery needs the hold, for both.
  for (int i = 0; i < 8; ++i) {
    d = dm.update(kPeriod * cycle++, checks, {});
    EXPECT_EQ(d[0].command, RobotCommand::halt) << i;
    EXPECT_EQ(d[0].cause.kind, CauseKind::fault);
  }
  d = dm.update(kPeriod * cycle++, checks, {});
  EXPECT_EQ(d[0].command, RobotCommand::run);
  EXPECT_EQ(d[1].command, RobotCommand::run);
}

TEST(DecisionMaker, FaultAffectsRobotRule) {
  EXPECT_TRUE(fault_affects_robot({FaultKind::robot_state, "a", ""}, "a"));
  EXPECT_FALSE(fault_affects_robot({FaultKind::robot_state, "a", ""}, "b"));
  EXPECT_TRUE(fault_affects_robot({FaultKind::stale_frame, "cam", ""}, "b"));
  EXPECT_TRUE(fault_affects_robot({FaultKind::overrun, "cycle", ""}, "b"));
}

TEST(DecisionMaker, RejectsMismatchedCheckCount) {
  DecisionMaker dm({"a", "b"}, safety_config());
  const RobotCheck c;
  EXPECT_THROW(dm.update(0.0, std::span<const RobotCheck>(&c, 1), {}), std::invalid_argument);
}

// End to end on voxels: two robots, one person walking towards the right-hand one.
TEST(DecisionMaker, TwoRobotsOnePersonOnlyTheNearerHalts) {
  const WorkcellConfig cfg = testing::default_cell_without_allowance();  // r = 0.69 m
  const GridGeometry g = cfg.grid();
  const CollisionChecker checker(cfg);
  testing::BallRobot a, b;
  a.centre_m = {-1.2, 0.0, 1.0};
  b.centre_m = {1.2, 0.0, 1.0};
  BitGrid da(g), wa(g), db(g), wb(g);
  testing::add_ball(da, a.centre_m, a.danger_radius_m(cfg.timing));
  testing::add_ball(wa, a.centre_m, a.warning_radius_m(cfg.timing));
  testing::add_ball(db, b.centre_m, b.danger_radius_m(cfg.timing));
  testing::add_ball(wb, b.centre_m, b.warning_radius_m(cfg.timing));
  const RobotZones zones[] = {{&da, &wa, {}}, {&db, &wb, {}}};
  DecisionMaker dm(std::vector<std::string>{"a", "b"}, cfg.safety);
  people::Tracker tracker(cfg.people.track_gate_m);
  double t = 0;
  bool b_halted = false;
  for (int k = 0; k < 40; ++k, t += cfg.timing.sensor_period_s) {
    testing::Scene s(g);
    const double x = -0.2 + 0.04 * k;  // walks from x = -0.2 to 1.36 m at 0.8 m/s
    s.add_person_box(Vec3d(x, 0.6, 0.0), Vec3d(x + 0.3, 0.9, 1.7));
    s.run(checker, zones, 10, &tracker, t);
    const auto& d = dm.update(t, s.checks, {});
    if (t < cfg.safety.resume_hold_s) continue;
    EXPECT_NE(d[0].command, RobotCommand::halt) << "robot a halted at step " << k;
    if (d[1].command == RobotCommand::halt && d[1].cause.kind == CauseKind::danger_zone) {
      b_halted = true;
      EXPECT_EQ(d[1].cause.contacts[0].track_id, 0);
      EXPECT_TRUE(d[1].cause.contacts[0].person_point_observed);
    }
  }
  EXPECT_TRUE(b_halted);
}

}  // namespace
}  // namespace cellguard::safety
