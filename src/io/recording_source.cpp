#include <fmt/format.h>

#include <algorithm>

#include "core/config_error.hpp"
#include "io/depth_image.hpp"
#include "io/image_read.hpp"
#include "io/recording.hpp"

namespace cellguard::io {

RecordingSource::RecordingSource(const std::filesystem::path& dir) : RecordingSource(load_recording_index(dir)) {}

RecordingSource::RecordingSource(RecordingIndex index)
    : index_(std::move(index)),
      delivered_(index_.sensors.size(), -1),
      cached_row_(index_.sensors.size(), -1),
      cache_(index_.sensors.size()) {}

double RecordingSource::cycle_time_s(int k) const {
  const CycleSchedule& c = index_.cycles;
  return c.rows.empty() ? c.start_s + double(k) * c.period_s : c.rows[size_t(k)].time_s;
}

int RecordingSource::row_at(int sensor, int k, double t_s) const {
  if (!index_.cycles.rows.empty()) return index_.cycles.rows[size_t(k)].sensor_rows[size_t(sensor)];
  const auto& frames = index_.sensors[size_t(sensor)].frames;
  // Latest frame with timestamp <= t (the last of equal timestamps).
  const auto it = std::upper_bound(frames.begin(), frames.end(), t_s,
                                   [](double t, const RecordedFrame& f) { return t < f.timestamp_s; });
  return int(it - frames.begin()) - 1;
}

int RecordingSource::robot_row_at(int robot, int k, double t_s) const {
  if (!index_.cycles.rows.empty()) return index_.cycles.rows[size_t(k)].robot_rows[size_t(robot)];
  const auto& states = index_.robots[size_t(robot)].states;
  const auto it = std::upper_bound(states.begin(), states.end(), t_s,
                                   [](double t, const RecordedJointState& s) { return t < s.timestamp_s; });
  return int(it - states.begin()) - 1;
}

void RecordingSource::load_frame(int sensor, int row, DepthFrame& out) {
  const size_t i = size_t(sensor);
  if (cached_row_[i] != row) {
    cached_row_[i] = -1;  // stays invalid if decoding throws
    const RecordedSensor& rs = index_.sensors[i];
    const RecordedFrame& rf = rs.frames[size_t(row)];
    const SensorConfig& cal = rs.calibration;
    DepthFrame& f = cache_[i];
    const auto check = [&](int w, int h, const std::filesystem::path& file) {
      if (w != cal.width_px || h != cal.height_px)
        throw ConfigError(fmt::format("{}: expected {}x{} (resolution of sensor '{}'), got {}x{}", file.string(),
                                      cal.width_px, cal.height_px, cal.id, w, h));
    };
    read_depth_image(rf.depth_file, rs.depth_units_per_m, f.depth_m);
    check(f.depth_m.width(), f.depth_m.height(), rf.depth_file);
    if (rf.intensity_file.empty()) {
      f.intensity = Image<uint8_t>();
    } else {
      f.intensity = read_gray8_image(rf.intensity_file);
      check(f.intensity.width(), f.intensity.height(), rf.intensity_file);
    }
    f.sensor = sensor;
    f.timestamp_s = rf.timestamp_s;
    f.sequence = rf.sequence;
    cached_row_[i] = row;
  }
  out = cache_[i];  // copy-assignment reuses out's buffers when the size matches
}

bool RecordingSource::next(CycleInput& in) {
  if (next_cycle_ >= index_.cycles.count) return false;
  const int k = next_cycle_++;
  const double t = cycle_time_s(k);
  in.cycle = k;
  in.time_s = t;
  in.sensors.resize(index_.sensors.size());
  in.robots.resize(index_.robots.size());
  for (size_t i = 0; i < index_.sensors.size(); ++i) {
    const int row = row_at(int(i), k, t);
    delivered_[i] = row;
    SensorSample& sample = in.sensors[i];
    sample.present = row >= 0;
    sample.error.clear();
    if (row < 0) continue;
    try {
      load_frame(int(i), row, sample.frame);
    } catch (const std::exception& e) {
      // An unreadable or malformed frame file is bad input for this sensor only: it delivers
      // nothing this cycle (the frame checks halt the robots, with this reason).
      sample.present = false;
      sample.error = e.what();
    }
  }
  for (size_t i = 0; i < index_.robots.size(); ++i) {
    const int row = robot_row_at(int(i), k, t);
    RobotSample& s = in.robots[i];
    s.present = row >= 0;
    if (row < 0) continue;
    const RecordedJointState& js = index_.robots[i].states[size_t(row)];
    s.timestamp_s = js.timestamp_s;
    s.q.assign(js.q.begin(), js.q.end());
    s.qd.assign(js.qd.begin(), js.qd.end());
  }
  return true;
}

bool RecordingSource::current_labels(int sensor, Image<uint32_t>& labels) const {
  const int row = delivered_[size_t(sensor)];
  if (row < 0) return false;
  const RecordedFrame& rf = index_.sensors[size_t(sensor)].frames[size_t(row)];
  if (rf.label_file.empty()) return false;
  labels = read_label_image(rf.label_file);
  const SensorConfig& cal = index_.sensors[size_t(sensor)].calibration;
  if (labels.width() != cal.width_px || labels.height() != cal.height_px)
    throw ConfigError(fmt::format("{}: expected {}x{} (resolution of sensor '{}'), got {}x{}", rf.label_file.string(),
                                  cal.width_px, cal.height_px, cal.id, labels.width(), labels.height()));
  return true;
}

void RecordingSource::rewind() {
  next_cycle_ = 0;
  std::fill(delivered_.begin(), delivered_.end(), -1);
}

}  // namespace cellguard::io
