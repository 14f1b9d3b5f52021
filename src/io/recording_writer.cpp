#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <stdexcept>
#include <type_traits>

#include "core/config_error.hpp"
#include "io/depth_image.hpp"
#include "io/image_write.hpp"
#include "io/internal/text_format.hpp"
#include "io/recording.hpp"

namespace cellguard::io {

namespace fs = std::filesystem;
using internal::exact;
using internal::yaml_quote;

struct RecordingWriter::SensorLog {
  std::string folder;  // relative to the recording dir
  struct Row {
    uint64_t sequence = 0;
    double timestamp_s = 0;
    std::string depth, intensity, labels;  // relative to folder
  };
  std::vector<Row> rows;
};

struct RecordingWriter::RobotLog {
  std::string file;  // relative to the recording dir
  int joints = -1;   // set by the first state
  std::vector<RecordedJointState> states;
};

namespace {

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw ConfigError(fmt::format("{}: cannot write file", file.string()));
}

// Folder names from ids, made unique even if two ids sanitise to the same name.
template <class Ids>
std::vector<std::string> unique_names(const Ids& ids) {
  std::vector<std::string> out;
  std::set<std::string> used;
  for (const auto& id : ids) {
    std::string n = internal::safe_name(id);
    for (int k = 2; used.count(n); ++k) n = internal::safe_name(id) + "_" + std::to_string(k);
    used.insert(n);
    out.push_back(n);
  }
  return out;
}

std::string pose_yaml(const Pose3d& T, const std::string& indent) {
  std::string s = indent + "T_world_sensor:\n" + indent + "  matrix:\n";
  for (int r = 0; r < 4; ++r)
    s += fmt::format("{}    - [{}, {}, {}, {}]\n", indent, exact(T(r, 0)), exact(T(r, 1)), exact(T(r, 2)), exact(T(r, 3)));
  return s;
}

bool all_finite(std::span<const double> v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

}  // namespace

RecordingWriter::RecordingWriter(const fs::path& dir, std::string_view workcell_yaml, RecordingWriterOptions options)
    : dir_(fs::absolute(dir).lexically_normal()), workcell_yaml_(workcell_yaml), options_(std::move(options)) {
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_empty(dir_, ec))
    throw ConfigError(fmt::format("{}: recording folder exists and is not empty (choose a new folder)", dir_.string()));
  fs::create_directories(dir_, ec);
  if (ec) throw ConfigError(fmt::format("{}: cannot create folder: {}", dir_.string(), ec.message()));
  const fs::path base = options_.workcell_base_dir.empty() ? dir_ : fs::absolute(options_.workcell_base_dir);
  workcell_ = load_workcell_text(workcell_yaml_, (dir_ / "workcell.yaml").string(), base);
  if (options_.voxel_size_m) set_voxel_size(workcell_, *options_.voxel_size_m);
  if (options_.period_s <= 0) options_.period_s = workcell_.timing.sensor_period_s;
  write_text(dir_ / "workcell.yaml", workcell_yaml_);

  std::vector<std::string> ids;
  for (const auto& s : workcell_.sensors) ids.push_back(s.id);
  const auto sensor_names = unique_names(ids);
  sensors_.resize(workcell_.sensors.size());
  for (size_t i = 0; i < sensors_.size(); ++i) {
    sensors_[i].folder = "sensors/" + sensor_names[i];
    for (const char* sub : {"depth", "intensity", "labels"}) fs::create_directories(dir_ / sensors_[i].folder / sub);
  }
  ids.clear();
  for (const auto& r : workcell_.robots) ids.push_back(r.id);
  const auto robot_names = unique_names(ids);
  robots_.resize(workcell_.robots.size());
  for (size_t i = 0; i < robots_.size(); ++i) robots_[i].file = "robots/" + robot_names[i] + ".csv";
  if (!robots_.empty()) fs::create_directories(dir_ / "robots");
}

namespace {

RecordingWriterOptions options_for(const WorkcellConfig& cfg, RecordingWriterOptions options) {
  if (cfg.source_text.empty())
    throw std::invalid_argument("RecordingWriter: the workcell config has no source_text (load it with load_workcell_*)");
  if (options.workcell_base_dir.empty()) options.workcell_base_dir = cfg.base_dir;
  if (!options.voxel_size_m) {
    const WorkcellConfig as_loaded = load_workcell_text(cfg.source_text, cfg.source_name, cfg.base_dir);
    if (as_loaded.voxel_size_m != cfg.voxel_size_m) options.voxel_size_m = cfg.voxel_size_m;
  }
  return options;
}

}  // namespace

RecordingWriter::RecordingWriter(const fs::path& dir, const WorkcellConfig& cfg, RecordingWriterOptions options)
    : RecordingWriter(dir, cfg.source_text, options_for(cfg, std::move(options))) {}

RecordingWriter::~RecordingWriter() {
  try {
    close();
  } catch (const std::exception& e) {
    spdlog::error("recording {}: could not close: {}", dir_.string(), e.what());
  }
}

int RecordingWriter::write_frame(const DepthFrame& frame) { return write_frame_impl<uint16_t>(frame, nullptr); }
int RecordingWriter::write_frame(const DepthFrame& frame, const Image<uint16_t>& labels) {
  return write_frame_impl(frame, &labels);
}
int RecordingWriter::write_frame(const DepthFrame& frame, const Image<uint32_t>& labels) {
  return write_frame_impl(frame, &labels);
}

template <class Label>
int RecordingWriter::write_frame_impl(const DepthFrame& f, const Image<Label>* labels) {
  if (closed_) throw std::logic_error("RecordingWriter: write after close");
  if (f.sensor < 0 || size_t(f.sensor) >= sensors_.size())
    throw std::invalid_argument(fmt::format("RecordingWriter: sensor index {} out of range (workcell has {})", f.sensor, sensors_.size()));
  const SensorConfig& cfg = workcell_.sensors[size_t(f.sensor)];
  const auto check_size = [&](int w, int h, const char* what) {
    if (w != cfg.width_px || h != cfg.height_px)
      throw std::invalid_argument(fmt::format("RecordingWriter: sensor '{}' {} is {}x{}, expected {}x{}", cfg.id, what, w, h,
                                              cfg.width_px, cfg.height_px));
  };
  check_size(f.depth_m.width(), f.depth_m.height(), "depth image");
  if (!f.intensity.empty()) check_size(f.intensity.width(), f.intensity.height(), "intensity image");
  if (labels && !labels->empty()) check_size(labels->width(), labels->height(), "label image");
  SensorLog& log = sensors_[size_t(f.sensor)];
  if (!std::isfinite(f.timestamp_s) || (!log.rows.empty() && f.timestamp_s < log.rows.back().timestamp_s))
    throw std::invalid_argument(fmt::format("RecordingWriter: sensor '{}' frame timestamp {} is not finite or older than the previous one",
                                            cfg.id, f.timestamp_s));
  const size_t k = log.rows.size();
  SensorLog::Row row{f.sequence, f.timestamp_s, fmt::format("depth/{:06d}.png", k), {}, {}};
  write_depth_png_mm(dir_ / log.folder / row.depth, f.depth_m);
  if (!f.intensity.empty()) {
    row.intensity = fmt::format("intensity/{:06d}.png", k);
    write_png(dir_ / log.folder / row.intensity, f.intensity);
  }
  if (labels && !labels->empty()) {
    row.labels = fmt::format("labels/{:06d}.png", k);
    if constexpr (std::is_same_v<Label, uint32_t>)
      write_label_png(dir_ / log.folder / row.labels, *labels);
    else
      write_png(dir_ / log.folder / row.labels, *labels);
  }
  log.rows.push_back(std::move(row));
  return int(k);
}

int RecordingWriter::write_robot_state(int robot, double timestamp_s, std::span<const double> q, std::span<const double> qd) {
  if (closed_) throw std::logic_error("RecordingWriter: write after close");
  if (robot < 0 || size_t(robot) >= robots_.size())
    throw std::invalid_argument(fmt::format("RecordingWriter: robot index {} out of range (workcell has {})", robot, robots_.size()));
  RobotLog& log = robots_[size_t(robot)];
  const std::string& id = workcell_.robots[size_t(robot)].id;
  if (q.size() != qd.size() || (log.joints >= 0 && int(q.size()) != log.joints))
    throw std::invalid_argument(fmt::format("RecordingWriter: robot '{}' state has {} q and {} qd, expected {} each", id,
                                            q.size(), qd.size(), log.joints >= 0 ? log.joints : int(q.size())));
  if (!std::isfinite(timestamp_s) || !all_finite(q) || !all_finite(qd) ||
      (!log.states.empty() && timestamp_s < log.states.back().timestamp_s))
    throw std::invalid_argument(fmt::format("RecordingWriter: robot '{}' state at {} is not finite or older than the previous one", id, timestamp_s));
  log.joints = int(q.size());
  log.states.push_back({timestamp_s, {q.begin(), q.end()}, {qd.begin(), qd.end()}});
  return int(log.states.size()) - 1;
}

void RecordingWriter::write_cycle(const CycleInput& in) {
  if (in.sensors.size() != sensors_.size() || in.robots.size() != robots_.size())
    throw std::invalid_argument(fmt::format("RecordingWriter: cycle has {} sensors and {} robots, the workcell {} and {}",
                                            in.sensors.size(), in.robots.size(), sensors_.size(), robots_.size()));
  CycleSchedule::Row row;
  row.time_s = in.time_s;
  for (size_t i = 0; i < sensors_.size(); ++i) {
    const SensorSample& s = in.sensors[i];
    if (!s.present) {
      row.sensor_rows.push_back(-1);
      continue;
    }
    // The same frame (sequence and timestamp) may already be written: find it, newest first.
    const auto& rows = sensors_[i].rows;
    int found = -1;
    for (size_t r = rows.size(); r-- > 0 && rows[r].timestamp_s >= s.frame.timestamp_s;)
      if (rows[r].timestamp_s == s.frame.timestamp_s && rows[r].sequence == s.frame.sequence) found = int(r);
    if (found < 0) {
      DepthFrame f = s.frame;  // the sample's sensor field may be unset by a lenient source
      f.sensor = int(i);
      found = write_frame(f);
    }
    row.sensor_rows.push_back(found);
  }
  for (size_t i = 0; i < robots_.size(); ++i) {
    const RobotSample& s = in.robots[i];
    if (!s.present) {
      row.robot_rows.push_back(-1);
      continue;
    }
    const auto& st = robots_[i].states;
    const bool same = !st.empty() && st.back().timestamp_s == s.timestamp_s && st.back().q == s.q && st.back().qd == s.qd;
    row.robot_rows.push_back(same ? int(st.size()) - 1 : write_robot_state(int(i), s.timestamp_s, s.q, s.qd));
  }
  schedule_.push_back(std::move(row));
}

void RecordingWriter::write_ground_truth_file(std::string_view name, std::string_view bytes) {
  const std::string safe = internal::safe_name(name);
  if (safe != name) throw std::invalid_argument(fmt::format("RecordingWriter: ground-truth file name '{}' must use [A-Za-z0-9_.-] only", name));
  fs::create_directories(dir_ / "ground_truth");
  write_text(dir_ / "ground_truth" / safe, std::string(bytes));
  const std::string rel = "ground_truth/" + safe;
  if (std::find(ground_truth_files_.begin(), ground_truth_files_.end(), rel) == ground_truth_files_.end())
    ground_truth_files_.push_back(rel);
}

void RecordingWriter::close() {
  if (closed_) return;
  closed_ = true;
  for (const SensorLog& log : sensors_) {
    const bool labels = std::any_of(log.rows.begin(), log.rows.end(), [](const auto& r) { return !r.labels.empty(); });
    std::string csv = labels ? "sequence,timestamp_s,depth_file,intensity_file,label_file\n"
                             : "sequence,timestamp_s,depth_file,intensity_file\n";
    for (const auto& r : log.rows)
      csv += fmt::format("{},{},{},{}{}\n", r.sequence, exact(r.timestamp_s), r.depth, r.intensity, labels ? "," + r.labels : "");
    write_text(dir_ / log.folder / "frames.csv", csv);
  }
  for (size_t i = 0; i < robots_.size(); ++i) {
    const RobotLog& log = robots_[i];
    const int n = std::max(log.joints, 0);
    std::string csv = "time_s,robot";
    for (int j = 0; j < n; ++j) csv += fmt::format(",q{}", j);
    for (int j = 0; j < n; ++j) csv += fmt::format(",qd{}", j);
    csv += "\n";
    for (const auto& s : log.states) {
      // Appending piecewise (not "," + exact(v)) also avoids GCC 12's false -Wrestrict.
      csv += exact(s.timestamp_s);
      csv += ',';
      csv += workcell_.robots[i].id;
      for (const auto* values : {&s.q, &s.qd})
        for (double v : *values) {
          csv += ',';
          csv += exact(v);
        }
      csv += '\n';
    }
    write_text(dir_ / log.file, csv);
  }
  if (!schedule_.empty()) {
    std::string csv = "cycle,time_s";
    for (const auto& s : workcell_.sensors) csv += ",sensor:" + s.id;
    for (const auto& r : workcell_.robots) csv += ",robot:" + r.id;
    csv += "\n";
    for (size_t k = 0; k < schedule_.size(); ++k) {
      csv += fmt::format("{},{}", k, exact(schedule_[k].time_s));
      for (int r : schedule_[k].sensor_rows) csv += fmt::format(",{}", r);
      for (int r : schedule_[k].robot_rows) csv += fmt::format(",{}", r);
      csv += "\n";
    }
    write_text(dir_ / "cycles.csv", csv);
  }
  std::string y = "# cellguard recording; format: docs/recording-format.md\n";
  y += fmt::format("format: cellguard-recording\nversion: {}\n", k_recording_version);
  if (!options_.description.empty()) y += "description: " + yaml_quote(options_.description) + "\n";
  y += "workcell: workcell.yaml\n";
  if (!options_.workcell_base_dir.empty())
    y += "workcell_base_dir: " + yaml_quote(fs::absolute(options_.workcell_base_dir).lexically_normal().string()) + "\n";
  if (options_.voxel_size_m) y += "workcell_voxel_size_m: " + exact(*options_.voxel_size_m) + "\n";
  y += "cycles:\n  period_s: " + exact(options_.period_s) + "\n";
  if (!schedule_.empty())
    y += fmt::format("  start_s: {}\n  count: {}\n  schedule: cycles.csv\n", exact(schedule_.front().time_s), schedule_.size());
  y += "sensors:\n";
  for (size_t i = 0; i < sensors_.size(); ++i) {
    const SensorConfig& s = workcell_.sensors[i];
    const Intrinsics& k = s.intrinsics;
    y += "  - id: " + yaml_quote(s.id) + "\n";
    y += fmt::format("    modality: {}\n    resolution: {{width_px: {}, height_px: {}}}\n", to_string(s.modality), s.width_px, s.height_px);
    y += fmt::format("    intrinsics: {{fx: {}, fy: {}, cx: {}, cy: {}, distortion: [{}, {}, {}, {}, {}]}}\n", exact(k.fx),
                     exact(k.fy), exact(k.cx), exact(k.cy), exact(k.distortion[0]), exact(k.distortion[1]),
                     exact(k.distortion[2]), exact(k.distortion[3]), exact(k.distortion[4]));
    y += pose_yaml(s.T_world_sensor, "    ");
    y += "    depth_scale_units_per_m: 1000\n";
    y += "    frames: " + sensors_[i].folder + "/frames.csv\n";
  }
  if (!robots_.empty()) y += "robots:\n";
  for (size_t i = 0; i < robots_.size(); ++i)
    y += fmt::format("  - id: {}\n    joints: {}\n    joint_states: {}\n", yaml_quote(workcell_.robots[i].id),
                     std::max(robots_[i].joints, 0), robots_[i].file);
  if (!ground_truth_files_.empty()) {
    y += "ground_truth_files:\n";
    for (const auto& f : ground_truth_files_) y += "  - " + f + "\n";
  }
  write_text(dir_ / "recording.yaml", y);  // last: a recording without it is incomplete
}

}  // namespace cellguard::io
