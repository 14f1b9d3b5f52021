// Ground-truth bookkeeping of summary.json: episodes, late halts, misses, false halts.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "runtime/summary.hpp"

using namespace cellguard;
using namespace cellguard::runtime;

namespace {

CycleReport cycle(int k, Command c) {
  CycleReport r;
  r.cycle = k;
  r.time_s = 0.05 * k;
  r.robots.resize(1);
  r.robots[0].command = c;
  return r;
}

}  // namespace

TEST(Summary, HaltWithinOneCycleIsNotLateAndMissesCount) {
  const WorkcellConfig cfg = testbed_workcell();
  SummaryBuilder s(cfg, "t");
  // cycles 0-1 clear, 2-5 violation; HALT from cycle 3 (one cycle late: allowed); person
  // inside the danger zone at cycle 2 while still running -> one missed violation.
  const Command cmd[] = {Command::run, Command::run, Command::run, Command::halt, Command::halt, Command::halt,
                         Command::halt, Command::run};
  for (int k = 0; k < 8; ++k) {
    std::vector<RobotTruth> t(1);
    t[0].violation = k >= 2 && k <= 5;
    t[0].inside = k == 2;
    s.add(cycle(k, cmd[k]), &t);
  }
  const auto j = nlohmann::json::parse(s.json());
  EXPECT_EQ(j["ground_truth"]["true_violations"], 4);
  EXPECT_EQ(j["ground_truth"]["late_halts"], 0);
  EXPECT_EQ(j["ground_truth"]["max_halt_delay_cycles"], 1);
  EXPECT_EQ(j["ground_truth"]["missed_violations"], 1);
  EXPECT_NEAR(j["ground_truth"]["halted_without_true_violation_s"].get<double>(), 0.05, 1e-9);
  EXPECT_EQ(j["robots"]["ur10e"]["halts"], 1);
  EXPECT_NEAR(j["robots"]["ur10e"]["halted_s"].get<double>(), 0.2, 1e-9);
}

TEST(Summary, EpisodeNeverHaltedIsLate) {
  const WorkcellConfig cfg = testbed_workcell();
  SummaryBuilder s(cfg, "t");
  for (int k = 0; k < 6; ++k) {
    std::vector<RobotTruth> t(1);
    t[0].violation = k >= 1 && k <= 3;
    s.add(cycle(k, k == 3 ? Command::halt : Command::slow), &t);
  }
  const auto j = nlohmann::json::parse(s.json());
  EXPECT_EQ(j["ground_truth"]["late_halts"], 1);
  EXPECT_EQ(j["ground_truth"]["max_halt_delay_cycles"], 2);
  EXPECT_EQ(j["robots"]["ur10e"]["slows"], 2);  // slow, then slow again after the halt
}

TEST(Summary, WithoutTruthGroundTruthIsNull) {
  const WorkcellConfig cfg = testbed_workcell();
  SummaryBuilder s(cfg, "t");
  s.add(cycle(0, Command::run), nullptr);
  const auto j = nlohmann::json::parse(s.json());
  EXPECT_TRUE(j["ground_truth"].is_null());
  EXPECT_TRUE(j["latency_ms"].contains("total"));
}

TEST(Summary, StartUpHoldIsNeitherAHaltNorAFalseHalt) {
  const WorkcellConfig cfg = testbed_workcell();
  SummaryBuilder s(cfg, "t");
  // cycles 0-2 learning, 3-4 held after learning, 5 released, 6 a halt with nobody near, 7 run
  const Command cmd[] = {Command::halt, Command::halt, Command::halt, Command::halt,
                         Command::halt, Command::run,  Command::halt, Command::run};
  for (int k = 0; k < 8; ++k) {
    CycleReport r = cycle(k, cmd[k]);
    r.learning = k < 3;
    std::vector<RobotTruth> t(1);
    s.add(r, &t);
  }
  const auto j = nlohmann::json::parse(s.json());
  EXPECT_NEAR(j["robots"]["ur10e"]["startup_hold_s"].get<double>(), 0.25, 1e-9);
  EXPECT_NEAR(j["robots"]["ur10e"]["halted_s"].get<double>(), 0.05, 1e-9);
  EXPECT_EQ(j["robots"]["ur10e"]["halts"], 1);
  EXPECT_NEAR(j["ground_truth"]["halted_without_true_violation_s"].get<double>(), 0.05, 1e-9);
}

TEST(Summary, ARobotNeverReleasedIsHaltedAfterTheResumeHold) {
  const WorkcellConfig cfg = testbed_workcell();  // safety.resume_hold_s 0.5
  SummaryBuilder s(cfg, "t");
  for (int k = 0; k < 23; ++k) {  // 3 learning cycles, then 20 held ones (1 s)
    CycleReport r = cycle(k, Command::halt);
    r.learning = k < 3;
    std::vector<RobotTruth> t(1);
    s.add(r, &t);
  }
  const auto j = nlohmann::json::parse(s.json());
  // learning 0.15 s, then the hold and the cycle in which the release would come (0.55 s)
  EXPECT_NEAR(j["robots"]["ur10e"]["startup_hold_s"].get<double>(), 0.15 + 0.55, 1e-9);
  EXPECT_NEAR(j["robots"]["ur10e"]["halted_s"].get<double>(), 0.45, 1e-9);
  EXPECT_EQ(j["robots"]["ur10e"]["halts"], 1);
  EXPECT_NEAR(j["ground_truth"]["halted_without_true_violation_s"].get<double>(), 0.45, 1e-9);
}
