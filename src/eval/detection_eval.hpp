#pragma once
// `cellguard eval detection` (beyond the paper, in the spirit of IEC 61496 test pieces):
// seeded randomized trials in which a test object comes in through the cell's access face
// and approaches the working robot of the default scenario (or another, `scenario`) at a
// random speed, to a random stop point around the robot, with and without an extra occluder,
// through the whole safety cycle (runtime::SafetyCycle) with ground truth
// (runtime::TruthMonitor, the summary.json definitions):
//   body  a 200 mm vertical cylinder, 1.4 m tall, standing on the floor
//   arm   a 70 mm horizontal cylinder, 0.7 m long, reaching in along its axis at 0.9-1.4 m
//   human the articulated human model in random clothing, walking or running in, then a
//         random action at the stop point
// Speeds are drawn per group: up to the design speed people.max_speed_m_s (1.6 m/s, ISO
// 13855) and above it (1.6-2.0 m/s). Misses above the design speed are expected (the safety
// radius only covers v·Δt at 1.6 m/s) and are reported, not hidden. Any trial with a missed
// violation is run again with io::RecordingWriter and saved as a replayable recording named
// by its trial seed. Each trial starts as `cellguard run` does: it learns the background from
// its first frames (the object is still outside, the robot held), then the robot is released
// and only then does the object set off.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "runtime/summary.hpp"

namespace cellguard::eval {

enum class TestObject { body, arm, human };
std::string_view to_string(TestObject o);

struct DetectionEvalOptions {
  bool quick = false;
  std::string scenario = "default";  // sim::scenario_by_name: "default", "testbed" or a file
  uint64_t seed = 1;
  int trials_per_group = 0;          // 0: 1 quick, 8 full (96 trials)
  double voxel_size_m = 0;           // 0: the workcell's
  std::vector<TestObject> objects;   // empty: all three
  std::vector<int> speed_classes;    // 0: up to the design speed, 1: design speed to 2.0 m/s; empty: both
  std::vector<int> occluder_layouts; // 0: open, 1: occluded; empty: both
  std::filesystem::path out_dir;     // recordings of missed trials go to out_dir/recordings
  bool record_misses = true;
  bool verbose = false;              // print every state change with its cause
  // The cycle deadline check measures wall-clock time; on a shared machine rendering and
  // other processes make cycles overrun, which is the machine, not the system under test.
  // The campaign runs on simulated time and sets timing.cycle_deadline_s to this (latency is
  // measured by `cellguard bench`). <= 0: keep the workcell's deadline.
  double cycle_deadline_s = 10.0;
  // Test-speed knob: scales every sensor's resolution and intrinsics (1: as configured).
  // Recordings are only written at 1 (the recording stores the workcell's own YAML).
  double sensor_scale = 1.0;
};

struct TrialSpec {
  int index = 0;
  uint64_t seed = 0;
  TestObject object = TestObject::body;
  int speed_class = 0;
  bool occluded = false;
  double speed_m_s = 0;
  double approach_deg = 0;        // direction the object comes from (world yaw of start from the base)
  Vec2d start_m = Vec2d::Zero();
  Vec2d stop_m = Vec2d::Zero();   // body/human: where it stops; arm: where its tip stops
  double height_m = 0;            // arm: height of its axis; human: stature
  std::string detail;             // human: clothing and final action; cylinders: material
  double robot_phase_s = 0;       // how far the robot program has run at t = 0
  double move_start_s = 0;        // when the object sets off (the robot runs by then)
  double duration_s = 0;
};

struct TrialResult {
  TrialSpec spec;
  int cycles = 0;
  runtime::SummaryBuilder::RobotTotals totals;
  int first_violation_cycle = -1;  // first cycle of a true violation (dilated person meets danger zone)
  int first_halt_cycle = -1;       // first HALT after the robot first moved (RUN or SLOW)
  int detection_delay_cycles = -1; // HALT cycle - first violation cycle (0: same cycle or earlier); -1 never
  double true_separation_at_halt_m = -1;      // true person to true danger zone at the first HALT
  double measured_separation_at_halt_m = -1;  // what the system measured then
  bool closed_loop = false;
  double moving_s = 0;               // time the robot spent in RUN or SLOW (0: held throughout)
  // Perception, independent of the robot's state (a robot held in HALT cannot miss, so
  // these say whether it would have been protected had it been running):
  int present_cycles = 0;            // cycles with some true object voxel inside the grid
  int first_seen_cycle = -1;         // first cycle observed foreground meets the true volume
  int first_present_cycle = -1;
  int uncovered_cycles = 0;          // some true voxel outside every safety zone (blob < N_p too)
  int uncovered_inside_cycles = 0;   // ... while the object is inside the true danger zone
  int last_uncovered_cycle = -1;     // the last such cycle
  bool halted_before_violation = false;  // already HALTed when the first true violation began
  std::filesystem::path recording;  // set when the trial missed and was recorded
};

struct DetectionEvalResult {
  std::vector<TrialResult> trials;
  std::string scenario;    // its name
  std::string entry_face;  // the access face the objects come in through
  double design_speed_m_s = 0;
  double safety_radius_m = 0;
  double voxel_size_m = 0;
  double cycle_s = 0;
  bool closed_loop = false;  // the simulator took the system's commands (robot really halted)
  int64_t missed_violations() const;
  int64_t collisions() const;
};

DetectionEvalResult run_detection_eval(const DetectionEvalOptions& options);
std::string write_detection_eval(const DetectionEvalResult& result, const DetectionEvalOptions& options,
                                 const std::filesystem::path& dir);

}  // namespace cellguard::eval
