#pragma once
// Recordings: a directory any real sensor driver can produce (spec: docs/recording-format.md)
//   recording.yaml               index: format version, workcell, cycle clock, sensors, robots
//   workcell.yaml                the workcell config the recording was made against
//   sensors/<id>/frames.csv      sequence,timestamp_s,depth_file,intensity_file[,label_file]
//   sensors/<id>/depth/*.png     16-bit depth in millimetres, 0 = invalid (TUM convention)
//   sensors/<id>/intensity/*.png 8-bit intensity / amplitude (optional per frame)
//   sensors/<id>/labels/*.png    ground-truth labels, 16-bit grey or 32-bit as RGBA (optional per frame)
//   robots/<id>.csv              time_s,robot,q0..q(n-1),qd0..qd(n-1)
//   cycles.csv                   optional: which frame / state each cycle delivered
//   ground_truth/*               optional extra files
// RecordingWriter writes one; RecordingSource replays one as a FrameSource.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/geometry.hpp"
#include "core/workcell_config.hpp"
#include "sensors/frame_source.hpp"

namespace cellguard::io {

inline constexpr int k_recording_version = 1;

struct RecordedFrame {  // one row of a sensor's frames.csv; paths are absolute
  uint64_t sequence = 0;
  double timestamp_s = 0;
  std::filesystem::path depth_file;
  std::filesystem::path intensity_file;  // empty: no intensity image
  std::filesystem::path label_file;      // empty: no ground-truth labels
};

struct RecordedSensor {
  SensorConfig calibration;          // id, modality, resolution, intrinsics, T_world_sensor
  double depth_units_per_m = 1000.0; // 1000: millimetres, 5000: TUM
  std::filesystem::path frames_csv;
  std::vector<RecordedFrame> frames; // timestamps non-decreasing
};

struct RecordedJointState {
  double timestamp_s = 0;
  std::vector<double> q, qd;
};

struct RecordedRobot {
  std::string id;
  int joints = 0;
  std::filesystem::path joint_states_csv;
  std::vector<RecordedJointState> states;  // timestamps non-decreasing
};

// Cycle k happens at start_s + k * period_s, unless a schedule (cycles.csv) gives its time
// and, per sensor and robot, the row it delivered (-1: nothing).
struct CycleSchedule {
  double start_s = 0;
  double period_s = 0.05;
  int count = 0;
  struct Row {
    double time_s = 0;
    std::vector<int> sensor_rows;  // per workcell sensor
    std::vector<int> robot_rows;   // per workcell robot
  };
  std::vector<Row> rows;  // empty: the rule "latest timestamp <= cycle time" applies
};

// Everything recording.yaml and its CSV files say, validated; no image is decoded. Sensors
// and robots are in the workcell's order (index i = WorkcellConfig::sensors[i]).
struct RecordingIndex {
  std::filesystem::path dir;
  std::string description;
  std::string workcell_yaml;
  WorkcellConfig workcell;
  CycleSchedule cycles;
  std::vector<RecordedSensor> sensors;
  std::vector<RecordedRobot> robots;
  std::vector<std::filesystem::path> ground_truth_files;
};

// Reads and validates <dir>/recording.yaml (strict: unknown keys are errors), the workcell,
// every CSV, and every image file's existence (and, for PNGs, size and sample format).
// Throws ConfigError naming the file, key path or CSV line, what was expected and found.
RecordingIndex load_recording_index(const std::filesystem::path& dir);

struct RecordingWriterOptions {
  std::string description;                  // free text stored in recording.yaml
  double period_s = 0;                      // cycle period; 0: the workcell's timing.sensor_period_s
  std::filesystem::path workcell_base_dir;  // where relative paths in the workcell YAML resolve; empty: the recording dir
  std::optional<double> voxel_size_m;       // a --voxel-size override to re-apply on replay
};

class RecordingWriter {
 public:
  // Creates dir (it must not exist or be empty) and parses the workcell text (ConfigError if bad).
  RecordingWriter(const std::filesystem::path& dir, std::string_view workcell_yaml, RecordingWriterOptions options = {});
  // The workcell a run was loaded with: its source_text and base_dir, and its voxel size if it
  // was overridden after loading (options left at their defaults are filled from cfg).
  RecordingWriter(const std::filesystem::path& dir, const WorkcellConfig& cfg, RecordingWriterOptions options = {});
  ~RecordingWriter();  // closes if still open; errors are logged, never thrown
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  const WorkcellConfig& workcell() const { return workcell_; }

  // Writes the frame's images now; returns its row in the sensor's frames.csv. Throws
  // std::invalid_argument for a bad sensor index, a size that is not the sensor's
  // resolution, or a timestamp older than the sensor's previous frame.
  int write_frame(const DepthFrame& frame);
  int write_frame(const DepthFrame& frame, const Image<uint16_t>& labels);  // 16-bit grey label PNG
  int write_frame(const DepthFrame& frame, const Image<uint32_t>& labels);  // 32-bit labels as RGBA PNG
  // Returns the row in the robot's CSV; q and qd must have the robot's joint count.
  int write_robot_state(int robot, double timestamp_s, std::span<const double> q, std::span<const double> qd);
  // Records one cycle of a live source: writes the frames and states it has not seen yet
  // (same sequence and timestamp as the last written = the same frame) and which row each
  // sensor and robot delivered, so replay reproduces the cycle exactly.
  void write_cycle(const CycleInput& in);
  // An extra ground-truth file, stored as ground_truth/<name> and listed in recording.yaml.
  void write_ground_truth_file(std::string_view name, std::string_view bytes);
  // Writes frames.csv, robot CSVs, cycles.csv and, last, recording.yaml. Idempotent.
  void close();

 private:
  struct SensorLog;
  struct RobotLog;
  template <class Label>
  int write_frame_impl(const DepthFrame& frame, const Image<Label>* labels);
  std::filesystem::path dir_;
  std::string workcell_yaml_;
  RecordingWriterOptions options_;
  WorkcellConfig workcell_;
  std::vector<SensorLog> sensors_;
  std::vector<RobotLog> robots_;
  std::vector<CycleSchedule::Row> schedule_;
  std::vector<std::string> ground_truth_files_;
  bool closed_ = false;
};

// Replays a recording: cycle k delivers, for each sensor, its latest frame with timestamp
// <= t_k and, for each robot, its latest joint state with timestamp <= t_k, exactly like a
// live source (or, where the recording has a cycle schedule, exactly the rows it lists).
// A frame whose image turns out unreadable or of the wrong size throws ConfigError from next().
class RecordingSource : public FrameSource {
 public:
  explicit RecordingSource(const std::filesystem::path& dir);
  explicit RecordingSource(RecordingIndex index);

  bool next(CycleInput& in) override;
  double period_s() const override { return index_.cycles.period_s; }

  const WorkcellConfig& workcell() const { return index_.workcell; }
  const RecordingIndex& index() const { return index_; }
  int cycle_count() const { return index_.cycles.count; }
  double cycle_time_s(int k) const;
  // Row of index().sensors[sensor].frames delivered in the last cycle, -1 if none.
  int current_frame(int sensor) const { return delivered_[size_t(sensor)]; }
  // Ground-truth labels of that frame; false when it has none.
  bool current_labels(int sensor, Image<uint32_t>& labels) const;
  void rewind();

 private:
  int row_at(int sensor, int k, double t_s) const;
  int robot_row_at(int robot, int k, double t_s) const;
  void load_frame(int sensor, int row, DepthFrame& out);

  RecordingIndex index_;
  int next_cycle_ = 0;
  std::vector<int> delivered_;
  std::vector<int> cached_row_;     // per sensor: row held in cache_
  std::vector<DepthFrame> cache_;   // last decoded frame per sensor
};

}  // namespace cellguard::io
