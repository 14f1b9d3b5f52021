// cellguard run / record / replay: the safety cycle on the simulator or on a recording.
#include <fmt/format.h>

#include <iostream>

#include "app/commands.hpp"
#include "app/workcell_summary.hpp"
#include "io/recording.hpp"
#include "runtime/run.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace cellguard::app {

namespace {

struct RunArgs {
  std::string scenario;
  std::string out = "cellguard-out";
  bool realtime = false;
  bool quiet = false;
  bool no_pictures = false;
  double voxel_size_m = 0;
  double duration_s = 0;
  std::string background;
  bool explain = false;
  bool no_people = false;
};

void add_common(CLI::App* cmd, RunArgs& a) {
  cmd->add_option("--out", a.out, "output folder (default ./cellguard-out)");
  cmd->add_flag("--realtime", a.realtime, "pace cycles at the sensor rate (default: as fast as possible)");
  cmd->add_option("--voxel-size", a.voxel_size_m, "override the workcell's voxel_size_m [m]")->check(finite_positive());
  cmd->add_option("--background", a.background, "start from a stored background file instead of learning one");
  cmd->add_flag("--quiet", a.quiet, "no console output");
  cmd->add_flag("--no-pictures", a.no_pictures, "write no PNG pictures");
  cmd->add_flag("--explain", a.explain,
                "on each SLOW/HALT caused by unobserved space, print the path through space not seen free that "
                "joins it to an access face");
  cmd->add_flag("--no-people", a.no_people,
                "drop the scenario's people: the cell with nobody inside (every HALT is then a false halt)");
}

sim::Scenario load_scenario(const RunArgs& a) {
  sim::Scenario s = sim::scenario_by_name(a.scenario);
  if (a.no_people) s.people.clear();
  if (a.voxel_size_m > 0) set_voxel_size(s.workcell, a.voxel_size_m);
  if (a.duration_s > 0) s.duration_s = a.duration_s;
  return s;
}

runtime::RunOptions run_options(const RunArgs& a, const std::string& name) {
  runtime::RunOptions o;
  o.out_dir = a.out;
  o.scenario_name = name;
  o.realtime = a.realtime;
  o.quiet = a.quiet;
  o.pictures = !a.no_pictures;
  o.explain = a.explain;
  if (!a.background.empty()) o.background_file = a.background;
  return o;
}

void print_outputs(const RunArgs& a) {
  if (a.quiet) return;
  std::cout << fmt::format("outputs in {}/: summary.json events.jsonl cycles.csv timeline.png pictures/ background.bin\n",
                           a.out);
}

}  // namespace

// The simulator's closed loop: the safety system's command slows or stops the simulated robot.
class SimulatorCommands : public runtime::RobotCommandSink {
 public:
  explicit SimulatorCommands(sim::Simulator& sim) : sim_(sim) {}
  void command(int robot, double t_s, double factor) override { sim_.command_robot(robot, t_s, factor); }

 private:
  sim::Simulator& sim_;
};

void register_run(CLI::App& app, CommandResult& result) {
  auto a = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "Run the safety cycle on a scenario (default: the embedded default scenario)");
  cmd->add_option("SCENARIO", a->scenario, "scenario YAML, or 'default' (the default) / 'testbed' (the paper's testbed)");
  cmd->add_option("--duration", a->duration_s, "override the scenario duration [s]")->check(finite_positive());
  add_common(cmd, *a);
  cmd->callback([&result, a] {
    result.action = [a] {
      sim::Scenario scenario = load_scenario(*a);
      const std::string name = scenario.name;
      runtime::Pipeline pipeline(scenario.workcell);
      sim::Simulator sim(std::move(scenario));
      SimulatorCommands commands(sim);
      if (!a->quiet) std::cout << fmt::format("cellguard run: scenario '{}', {:.1f} s, {} sensors, {} robot(s), voxel {:.3f} m\n",
                                              name, sim.scenario().duration_s, pipeline.config().sensors.size(),
                                              pipeline.robots().size(), pipeline.config().voxel_size_m);
      if (!a->quiet) std::cout << floor_band_line(pipeline.config());
      runtime::run_safety(pipeline, sim, &sim, &commands, run_options(*a, name));
      print_outputs(*a);
      return int(exit_ok);
    };
  });
}

void register_record(CLI::App& app, CommandResult& result) {
  auto a = std::make_shared<RunArgs>();
  auto dir = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("record", "Run a scenario live and record every sensor frame and joint state");
  cmd->add_option("SCENARIO", a->scenario, "scenario YAML, or 'default' / 'testbed' for an embedded one")->required();
  cmd->add_option("DIR", *dir, "recording folder to create")->required();
  cmd->add_option("--duration", a->duration_s, "override the scenario duration [s]")->check(finite_positive());
  add_common(cmd, *a);
  cmd->callback([&result, a, dir] {
    result.action = [a, dir] {
      sim::Scenario scenario = load_scenario(*a);
      const std::string name = scenario.name;
      io::RecordingWriterOptions ro;
      ro.description = fmt::format("cellguard record of scenario '{}'", name);
      ro.workcell_base_dir = scenario.workcell.base_dir;
      if (a->voxel_size_m > 0) ro.voxel_size_m = a->voxel_size_m;
      io::RecordingWriter writer(*dir, scenario.workcell.source_text, ro);
      runtime::Pipeline pipeline(scenario.workcell);
      sim::Simulator sim(std::move(scenario));
      SimulatorCommands commands(sim);
      runtime::RunOptions o = run_options(*a, name);
      o.recorder = &writer;
      runtime::run_safety(pipeline, sim, &sim, &commands, o);
      if (!a->quiet) std::cout << fmt::format("recording in {}/\n", *dir);
      print_outputs(*a);
      return int(exit_ok);
    };
  });
}

void register_replay(CLI::App& app, CommandResult& result) {
  auto a = std::make_shared<RunArgs>();
  auto dir = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("replay", "Run the safety cycle on a recording (docs/recording-format.md)");
  cmd->add_option("DIR", *dir, "recording folder")->required();
  add_common(cmd, *a);
  cmd->callback([&result, a, dir] {
    result.action = [a, dir] {
      io::RecordingSource source(*dir);
      WorkcellConfig cfg = source.workcell();
      if (a->voxel_size_m > 0) set_voxel_size(cfg, a->voxel_size_m);
      runtime::Pipeline pipeline(cfg);
      runtime::run_safety(pipeline, source, nullptr, nullptr, run_options(*a, "replay of " + *dir));
      print_outputs(*a);
      return int(exit_ok);
    };
  });
}

}  // namespace cellguard::app
