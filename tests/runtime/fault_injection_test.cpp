// Fail-safe behaviour of the whole cycle: every kind of fault drives the affected robots to
// HALT within one cycle, emits a fault event with its reason, and the system recovers when
// healthy again. Runs on the simulator with the testbed workcell's sensors at reduced
// resolution (fast), the testbed scenario's scene and robot program, and nobody in the cell.
// (The testbed may hold the robot for its unobserved space as well; each test checks what
// the fault itself causes.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "runtime/run.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

using namespace cellguard;
using namespace cellguard::runtime;

namespace {

WorkcellConfig small_workcell() {
  WorkcellConfig cfg = sim::testbed_scenario().workcell;
  for (auto& s : cfg.sensors) {  // quarter resolution: the same geometry, 16x fewer rays
    s.width_px /= 4;
    s.height_px /= 4;
    s.intrinsics.fx /= 4;
    s.intrinsics.fy /= 4;
    s.intrinsics.cx = (s.intrinsics.cx + 0.5) / 4 - 0.5;
    s.intrinsics.cy = (s.intrinsics.cy + 0.5) / 4 - 0.5;
  }
  set_voxel_size(cfg, 0.10);  // coarse voxels: the cycle's logic is the same, sanitizer builds 8x faster
  cfg.timing.cycle_deadline_s = 60.0;  // sanitizer builds are slow; the overrun test sets its own
  cfg.background.learn_frames = 3;     // armed from cycle 3 on: shorter runs
  return cfg;
}

struct FaultRun {
  RunResult result;
  std::vector<nlohmann::json> events;
};

// Runs `cycles` cycles of an empty cell; faults are injected in cycles [from, to).
FaultRun run_with(const std::string& name, int cycles, int from, int to, std::function<void(CycleInput&)> input_hook,
                  StageHook stage_hook = {}, double deadline_s = 60.0,
                  std::function<void(WorkcellConfig&)> config_hook = {}) {
  WorkcellConfig cfg = small_workcell();
  cfg.timing.cycle_deadline_s = deadline_s;
  if (config_hook) config_hook(cfg);
  // The testbed scenario's cell (closed pedestal, bins, screen, box) and robot program,
  // with nobody inside and the sensors at quarter resolution.
  sim::Scenario scenario = sim::testbed_scenario();
  scenario.workcell = cfg;
  scenario.people.clear();
  scenario.duration_s = cycles * cfg.timing.sensor_period_s;
  Pipeline pipeline(scenario.workcell);
  sim::Simulator sim(std::move(scenario));
  RunOptions o;
  o.out_dir = std::filesystem::temp_directory_path() / ("cg_fault_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(o.out_dir);
  o.quiet = true;
  o.pictures = std::getenv("CG_PICS") != nullptr;
  o.max_cycles = cycles;
  int k = 0;
  o.input_hook = [&, input_hook](CycleInput& in) {
    k = in.cycle;
    if (input_hook && in.cycle >= from && in.cycle < to) input_hook(in);
  };
  if (stage_hook)
    o.stage_hook = [&, stage_hook](Stage s) {
      if (k >= from && k < to) stage_hook(s);
    };
  FaultRun r;
  r.result = run_safety(pipeline, sim, &sim, nullptr, o);
  std::ifstream ev(o.out_dir / "events.jsonl");
  for (std::string line; std::getline(ev, line);) r.events.push_back(nlohmann::json::parse(line));
  return r;
}

void expect_halt_then_recovery(const FaultRun& r, int from, int to, const std::string& kind) {
  const auto& c = r.result.commands;
  const auto& f = r.result.fault_caused;
  ASSERT_GT(int(c.size()), to + 12);
  // Before the fault, nothing is blamed on a fault (the robot may still be held for
  // other reasons: the testbed cell's unobserved space, see docs/runtime.md).
  EXPECT_FALSE(f[size_t(from - 1)][0]) << kind;
  // HALT because of the fault within one cycle of its onset, for as long as it lasts.
  for (int k = from; k < to; ++k) {
    EXPECT_EQ(c[size_t(k)][0], Command::halt) << kind << " cycle " << k;
    EXPECT_TRUE(f[size_t(k)][0]) << kind << " cycle " << k;
  }
  // Recovers once healthy: after the resume hold the fault is no longer the cause.
  EXPECT_FALSE(f.back()[0]) << kind;
  bool found = false, cleared = false;
  for (const auto& e : r.events) {
    // (sensors that have not captured yet at cycle 0 are faults too: look at the window)
    if (e["type"] == "fault" && e["kind"] == kind && e["cycle"].get<int>() >= from &&
        e["cycle"].get<int>() <= from + 1) {
      found = true;
      EXPECT_FALSE(e["reason"].get<std::string>().empty());
    }
    if (e["type"] == "fault_cleared" && e["fault"].get<std::string>().rfind(kind, 0) == 0 &&
        e["cycle"].get<int>() >= to)
      cleared = true;
  }
  EXPECT_TRUE(found) << "no fault event of kind " << kind;
  EXPECT_TRUE(cleared) << "no fault_cleared event of kind " << kind;
}

constexpr int kCycles = 40, kFrom = 16, kTo = 20;

}  // namespace

TEST(FaultInjection, DroppedSensor) {
  auto r = run_with("dropped", kCycles, kFrom, kTo, [](CycleInput& in) { in.sensors[2].present = false; });
  expect_halt_then_recovery(r, kFrom, kTo, "missing_frame");
}

TEST(FaultInjection, FrozenRepeatedFrame) {
  auto frozen = std::make_shared<DepthFrame>();
  auto r = run_with("frozen", kCycles, kFrom - 1, kTo, [frozen](CycleInput& in) {
    auto& f = in.sensors[0].frame;
    if (frozen->depth_m.empty()) {
      *frozen = f;  // the first affected cycle delivers it once, normally
      return;
    }
    f.depth_m = frozen->depth_m;  // then the same image again and again with fresh timestamps
  });
  expect_halt_then_recovery(r, kFrom, kTo, "frozen_frame");
}

TEST(FaultInjection, NaNFrame) {
  auto r = run_with("nan", kCycles, kFrom, kTo, [](CycleInput& in) { in.sensors[1].frame.depth_m[100] = NAN; });
  expect_halt_then_recovery(r, kFrom, kTo, "invalid_frame");
}

TEST(FaultInjection, StaleTimestamps) {
  auto r = run_with("stale", kCycles, kFrom, kTo, [](CycleInput& in) { in.sensors[3].frame.timestamp_s -= 0.5; });
  expect_halt_then_recovery(r, kFrom, kTo, "stale_frame");
}

TEST(FaultInjection, WrongFrameSize) {
  auto r = run_with("size", kCycles, kFrom, kTo,
                    [](CycleInput& in) { in.sensors[0].frame.depth_m = Image<float>(7, 5, 1.0f); });
  expect_halt_then_recovery(r, kFrom, kTo, "invalid_frame");
}

TEST(FaultInjection, MissingRobotState) {
  auto r = run_with("robot", kCycles, kFrom, kTo, [](CycleInput& in) { in.robots[0].present = false; });
  expect_halt_then_recovery(r, kFrom, kTo, "robot_state");
}

// A covered lens, a dead emitter: a frame without a single return (session 11's QA found it
// used silently).
TEST(FaultInjection, BlindSensor) {
  auto r = run_with("blind", kCycles, kFrom, kTo, [](CycleInput& in) { in.sensors[2].frame.depth_m.fill(0.0f); });
  expect_halt_then_recovery(r, kFrom, kTo, "invalid_frame");
}

// A broken encoder or a corrupt recording: a joint far outside its limits, then one moving
// five times faster than its URDF limit allows (session 11's QA found both accepted).
TEST(FaultInjection, ImpossibleJointState) {
  auto r = run_with("joint_limit", kCycles, kFrom, kTo, [](CycleInput& in) { in.robots[0].q[2] = 10.0; });
  expect_halt_then_recovery(r, kFrom, kTo, "robot_state");
  auto v = run_with("joint_speed", kCycles, kFrom, kTo, [](CycleInput& in) { in.robots[0].qd[0] = 5.0 * M_PI; });
  expect_halt_then_recovery(v, kFrom, kTo, "robot_state");
}

TEST(FaultInjection, StageThrows) {
  auto r = run_with("throw", kCycles, kFrom, kTo, {}, [](Stage s) {
    if (s == Stage::people) throw std::runtime_error("injected failure");
  });
  expect_halt_then_recovery(r, kFrom, kTo, "stage_exception");
}

TEST(FaultInjection, Overrun) {
  auto r = run_with(
      "overrun", kCycles, kFrom, kTo, {},
      [](Stage s) {
        if (s == Stage::safety) std::this_thread::sleep_for(std::chrono::milliseconds(3300));
      },
      3.0);  // above a sanitizer build's normal cycle, below the injected stall
  expect_halt_then_recovery(r, kFrom, kTo, "overrun");
}

// A declared fixture that is not in the cell (moved, removed, or a typo in the config): sensors
// see free space deep inside it, so "its inside is background" no longer holds. Every robot
// is held (learning never completes: it skips faulty cycles) and the fault names the fixture.
// The scene's real closed boxes, declared as fixtures too, raise nothing.
TEST(FaultInjection, DeclaredFixtureThatIsNotThere) {
  auto declare = [](bool with_missing) {
    return [with_missing](WorkcellConfig& cfg) {
      cfg.fixtures = {{"pedestal", {0.45, 0.45, 0.595}, {0.0, 0.0, 0.0}, 0.0},
                      {"stand_a", {0.5, 0.4, 0.55}, {0.85, -0.55, 0.0}, 0.0},
                      {"stand_b", {0.5, 0.4, 0.55}, {0.85, 0.55, 0.0}, 0.0}};
      if (with_missing) cfg.fixtures.push_back({"cabinet", {0.6, 0.6, 1.0}, {0.3, -1.2, 0.0}, 0.0});
    };
  };
  auto present = run_with("fixtures_present", 20, 0, 0, {}, {}, 60.0, declare(false));
  for (const auto& e : present.events) EXPECT_NE(e.value("kind", ""), "fixture_missing") << e.dump();
  auto missing = run_with("fixture_missing", 20, 0, 0, {}, {}, 60.0, declare(true));
  bool found = false;
  for (const auto& e : missing.events)
    if (e.value("type", "") == "fault" && e.value("kind", "") == "fixture_missing") {
      found = true;
      EXPECT_EQ(e["source"], "cabinet");
      EXPECT_NE(e["reason"].get<std::string>().find("not where the workcell config declares it"), std::string::npos);
    }
  EXPECT_TRUE(found);
  // (the hold is reported as "learning the background", which never completes)
  ASSERT_EQ(missing.result.commands.size(), 20u);
  for (size_t k = 0; k < missing.result.commands.size(); ++k)
    EXPECT_EQ(missing.result.commands[k][0], Command::halt) << "cycle " << k;
}
