#pragma once
// A whole run: a frame source (simulator or recording — the cycle cannot tell) through the
// safety cycle into the sinks (console, events.jsonl, cycles.csv, summary.json, pictures).
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "runtime/pipeline.hpp"
#include "runtime/summary.hpp"

namespace cellguard::io {
class RecordingWriter;
}
namespace cellguard::sim {
class Simulator;
}

namespace cellguard::runtime {

// Where the robots' commands go: the simulator's closed loop (a real cell: the robot
// controller's safety input). speed_factor: 1 RUN, safety.slow_speed_factor SLOW, 0 HALT.
class RobotCommandSink {
 public:
  virtual ~RobotCommandSink() = default;
  virtual void command(int robot, double effective_time_s, double speed_factor) = 0;
};

struct RunOptions {
  std::filesystem::path out_dir = "cellguard-out";
  std::string scenario_name = "default";
  bool realtime = false;       // pace cycles at the sensor rate
  bool quiet = false;          // no console output
  bool pictures = true;        // sensor views / top views at state changes, timeline
  int max_pictures = 24;       // state-change pictures at most (plus a few periodic ones)
  int periodic_pictures = 4;
  int picture_sensor = -1;     // -1: the first stereo sensor (its grey image shows texture)
  int max_cycles = -1;         // -1: until the source ends
  std::optional<std::filesystem::path> background_file;  // load instead of learning
  // Test hooks: change a cycle's input before it is processed / inject stage failures.
  std::function<void(CycleInput&)> input_hook;
  StageHook stage_hook;
  // Called after every cycle with the cycle's state (diagnostics, tests).
  std::function<void(const SafetyCycle&, const CycleReport&)> cycle_hook;
  io::RecordingWriter* recorder = nullptr;  // record every cycle's input (cellguard record)
  bool quantize_mm = true;     // simulator frames are 16-bit mm like a real driver's (lossless recording)
  // On each change to SLOW or HALT caused by unobserved space: the shortest path through the
  // foreground from an access face to it, in the state event and on the console (explain.hpp).
  bool explain = false;
};

struct RunResult {
  std::string summary_json;
  int cycles = 0;
  std::vector<SummaryBuilder::RobotTotals> totals;
  bool has_truth = false;
  std::vector<std::vector<Command>> commands;  // per cycle, per robot
  std::vector<std::vector<char>> fault_caused;  // per cycle, per robot: the command's cause is a fault
  int fault_events = 0;
};

// The end-of-run table the console prints.
std::string summary_table(const WorkcellConfig& cfg, const SummaryBuilder& summary);

// Runs until the source ends (or max_cycles). sim: ground truth + closed loop (may be null);
// commands go to `sink` when given (the simulator implements it). Throws ConfigError only
// for unusable options (output folder); everything in the cycle is a fault, not an exception.
RunResult run_safety(const Pipeline& pipeline, FrameSource& source, sim::Simulator* sim, RobotCommandSink* sink,
                     const RunOptions& options);

}  // namespace cellguard::runtime
