// The default scenario end to end (shortened): the worker walks in, the robot slows and
// halts, and resumes after they leave; no missed violation, no collision, every output
// file present and parseable. And a recording of it replays to the same decisions.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/recording.hpp"
#include "runtime/run.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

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

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

// The default scenario shortened: the worker enters 4 s earlier than in the full run (at 2 s,
// one second after the robot starts) and the run ends once they have left. Full run:
// `cellguard run` (README).
TEST(DefaultScenario, WorkerMakesTheRobotSlowHaltAndResume) {
  sim::Scenario scenario = sim::default_scenario();
  ASSERT_EQ(scenario.people.size(), 1u);
  scenario.people[0].start_s -= 4.0;
  scenario.duration_s = 10.0;
  scenario.workcell.timing.cycle_deadline_s = 10.0;  // sanitizer builds; overruns are tested apart
  const double period_s = scenario.workcell.timing.sensor_period_s;  // cycle k runs at k * period
  Pipeline pipeline(scenario.workcell);
  sim::Simulator sim(std::move(scenario));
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
  // No halt while the worker is outside: every HALT cycle lies within the worker's visit
  // (the worker appears at 2 s outside the cell and has left it again at about 8.5 s).
  for (size_t k = 0; k < r.commands.size(); ++k)
    if (const double t_s = double(k) * period_s; r.commands[k][0] == Command::halt && t_s > 1.5) {
      EXPECT_GT(t_s, 2.0) << "cycle " << k;
      EXPECT_LT(t_s, 9.0) << "cycle " << k;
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
