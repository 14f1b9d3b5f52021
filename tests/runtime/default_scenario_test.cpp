// The default scenario end to end (shortened): the worker walks in, the robot slows and
// halts, and resumes after they leave; no missed violation, no collision, every output
// file present and parseable. And a recording of it replays to the same decisions.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "background/test_helpers.hpp"
#include "io/recording.hpp"
#include "runtime/run.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"
#include "sim/world.hpp"

using namespace cellguard;
using namespace cellguard::runtime;

namespace {

class SimCommands : public RobotCommandSink {
 public:
  explicit SimCommands(sim::Simulator& s) : sim_(s) {}
  void command(int robot, double t_s, double factor) override { sim_.command_robot(robot, t_s, factor); }

 private:
  sim::Simulator& sim_;
};

// Per-voxel ground truth (people, robots) but no per-pixel label images: nothing here reads
// them, and rendering them is a tenth of the sanitizer run.
const sim::SimulatorOptions kNoTruthImages{.ground_truth = true, .truth_images = false};

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

// The default scenario shortened (18 sensors rendered a cycle are slow under the sanitizers):
// the worker appears 4.5 s earlier than in the full run (at 1.5 s, just after the robot
// starts), reaches towards it for 1 s instead of 3 s, and the run ends once they have left.
// Full run: `cellguard run` (README).
TEST(DefaultScenario, WorkerMakesTheRobotSlowHaltAndResume) {
  sim::Scenario scenario = sim::default_scenario();
  ASSERT_EQ(scenario.people.size(), 1u);
  scenario.people[0].start_s -= 4.5;
  bool reach = false;
  for (auto& segment : scenario.people[0].segments)
    if (segment.action == sim::Action::reach) segment.duration_s = 1.0, reach = true;
  ASSERT_TRUE(reach);
  scenario.duration_s = 7.5;
  scenario.workcell.timing.cycle_deadline_s = 10.0;  // sanitizer builds; overruns are tested apart
  const double period_s = scenario.workcell.timing.sensor_period_s;  // cycle k runs at k * period
  Pipeline pipeline(scenario.workcell);
  sim::Simulator sim(std::move(scenario), kNoTruthImages);
  SimCommands commands(sim);
  RunOptions o;
  o.out_dir = std::filesystem::temp_directory_path() / ("cg_default_scenario_" + std::to_string(::getpid()));
  std::filesystem::remove_all(o.out_dir);
  o.quiet = true;
  o.max_pictures = 4;
  const RunResult r = run_safety(pipeline, sim, &sim, &commands, o);
  ASSERT_TRUE(r.has_truth);
  ASSERT_EQ(r.totals.size(), 1u);
  const auto& t = r.totals[0];
  EXPECT_GE(t.slows, 1);
  EXPECT_GE(t.halts, 1);
  EXPECT_EQ(r.commands.back()[0], Command::run);
  EXPECT_EQ(t.missed_violations, 0);
  EXPECT_EQ(t.collisions, 0);
  EXPECT_GT(t.true_violations, 0);  // the scenario really brings the worker within reach
  // No halt while the worker is outside: after start-up (RUN from 1.05 s) every HALT cycle
  // lies within the worker's visit (they appear outside the cell at 1.5 s and have left it
  // again at about 6.5 s).
  for (size_t k = 0; k < r.commands.size(); ++k)
    if (const double t_s = double(k) * period_s; r.commands[k][0] == Command::halt && t_s > 1.2) {
      EXPECT_GT(t_s, 1.5) << "cycle " << k;
      EXPECT_LT(t_s, 6.5) << "cycle " << k;
    }
  // outputs present and parseable
  const auto summary = nlohmann::json::parse(slurp(o.out_dir / "summary.json"));
  for (const char* key : {"scenario", "cycles", "duration_s", "voxel_size_m", "robots", "ground_truth", "faults",
                          "latency_ms"})
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_EQ(summary["ground_truth"]["missed_violations"], 0);
  EXPECT_EQ(summary["ground_truth"]["collisions"], 0);
  for (const char* stage : {"fusion", "background", "people", "safety", "total"})
    EXPECT_TRUE(summary["latency_ms"][stage].contains("p99")) << stage;
  std::ifstream ev(o.out_dir / "events.jsonl");
  int states = 0;
  for (std::string line; std::getline(ev, line);) {
    const auto e = nlohmann::json::parse(line);
    if (e["type"] == "state") ++states;
  }
  EXPECT_GE(states, 3);
  std::ifstream csv(o.out_dir / "cycles.csv");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, r.cycles + 1);
  EXPECT_TRUE(std::filesystem::exists(o.out_dir / "timeline.png"));
  EXPECT_TRUE(std::filesystem::exists(o.out_dir / "background.bin"));
  EXPECT_FALSE(std::filesystem::is_empty(o.out_dir / "pictures"));
}

// Nobody inside: the robot goes through its whole program (pick in bin_a, place in bin_b
// and back) and is never slowed or halted after start-up, and no foreground component of
// N_p voxels or more appears (issue 5: the robot alone makes no person; the largest
// component is printed).
TEST(DefaultScenario, NobodyInsideTheRobotRunsItsWholeProgram) {
  sim::Scenario scenario = sim::default_scenario();
  scenario.people.clear();
  scenario.workcell.timing.cycle_deadline_s = 10.0;  // sanitizer builds; overruns are tested apart
  const int n_p = scenario.workcell.people.min_blob_voxels;
  const double period_s = scenario.workcell.timing.sensor_period_s;
  Pipeline pipeline(scenario.workcell);
  sim::Simulator sim(std::move(scenario), kNoTruthImages);
  SimCommands commands(sim);
  // Up to the end of the first whole program cycle (the lead-in from the home pose first).
  const sim::JointTrajectory& program = sim.world().trajectory(0);
  ASSERT_GT(program.dof(), 0);
  const double program_s = program.cycle_s(), end_s = program.cycle_start_s() + program_s + 0.2;
  RunOptions o;
  o.max_cycles = int(std::ceil(end_s / period_s));
  o.out_dir = std::filesystem::temp_directory_path() / ("cg_default_empty_" + std::to_string(::getpid()));
  o.quiet = true;
  o.pictures = false;
  int64_t largest = 0;
  int armed = 0, big = 0;
  bool closed_inside_background = false;
  o.cycle_hook = [&](const SafetyCycle& c, const CycleReport& r) {
    if (r.learning) return;
    if (armed++ == 0) {
      // Issue 5: the insides of the closed crate and of the robot's pedestal are background
      // (declared fixtures in this cell), and the open floor beside them is not.
      const BitGrid& bg = c.background()->background();
      const GridGeometry& g = bg.geometry();
      closed_inside_background = bg.test(g.voxel_of(Vec3d(-1.25, 1.3, 0.3))) &&
                                 bg.test(g.voxel_of(Vec3d(-0.3, 0.0, 0.3))) &&
                                 !bg.test(g.voxel_of(Vec3d(0.5, -0.8, 0.5)));
    }
    largest = std::max(largest, background::testing::largest_component(c.foreground().all));
    big += !c.components().empty();
  };
  const RunResult r = run_safety(pipeline, sim, &sim, &commands, o);
  std::printf("nobody inside: %d armed cycles over %.2f s of program, largest foreground component %ld voxels (N_p %d)\n",
              armed, program_s, long(largest), n_p);
  EXPECT_GT(armed, int(program_s / period_s));
  EXPECT_TRUE(closed_inside_background);
  EXPECT_EQ(big, 0);
  EXPECT_LT(largest, n_p);
  ASSERT_EQ(r.totals.size(), 1u);
  EXPECT_EQ(r.totals[0].halts, 0);
  EXPECT_EQ(r.totals[0].slows, 0);
  EXPECT_EQ(r.totals[0].halted_s, 0.0);
}

TEST(DefaultScenario, ReplayGivesTheSameDecisionsCycleForCycle) {
  sim::Scenario scenario = sim::testbed_scenario();
  scenario.duration_s = 1.0;  // learning, the start-up hold and a good number of armed cycles
  scenario.workcell.background.learn_frames = 3;
  // No overrun may depend on the machine's speed here (the replay must match cycle for
  // cycle): a deadline no cycle reaches, and coarse voxels so that sanitizer builds are fast.
  scenario.workcell.timing.cycle_deadline_s = 1000.0;
  set_voxel_size(scenario.workcell, 0.10);
  const auto dir = std::filesystem::temp_directory_path() / ("cg_replay_recording_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  io::RecordingWriterOptions ro;
  ro.workcell_base_dir = scenario.workcell.base_dir;
  io::RecordingWriter writer(dir, scenario.workcell.source_text, ro);
  Pipeline pipeline(scenario.workcell);
  sim::Simulator sim(std::move(scenario));
  SimCommands commands(sim);
  RunOptions o;
  o.out_dir = std::filesystem::temp_directory_path() / ("cg_replay_live_" + std::to_string(::getpid()));
  o.quiet = true;
  o.pictures = false;
  o.recorder = &writer;
  const RunResult live = run_safety(pipeline, sim, &sim, &commands, o);

  io::RecordingSource source(dir);
  // The recording stores the workcell's YAML; the test's in-memory changes are re-applied.
  WorkcellConfig replay_cfg = source.workcell();
  replay_cfg.timing.cycle_deadline_s = 1000.0;
  set_voxel_size(replay_cfg, 0.10);
  replay_cfg.background.learn_frames = 3;
  Pipeline replay_pipeline(replay_cfg);
  RunOptions ro2;
  ro2.out_dir = std::filesystem::temp_directory_path() / ("cg_replay_replayed_" + std::to_string(::getpid()));
  ro2.quiet = true;
  ro2.pictures = false;
  const RunResult replayed = run_safety(replay_pipeline, source, nullptr, nullptr, ro2);
  ASSERT_EQ(replayed.cycles, live.cycles);
  for (size_t k = 0; k < live.commands.size(); ++k) ASSERT_EQ(replayed.commands[k], live.commands[k]) << "cycle " << k;
  EXPECT_EQ(replayed.fault_caused, live.fault_caused);
  EXPECT_GE(live.cycles, 20);
}
