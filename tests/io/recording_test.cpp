// Recording round trips (writer -> files -> RecordingSource), replay semantics (latest
// frame with timestamp <= cycle time, or the recorded schedule), a recording built by hand
// around a real TUM Kinect frame, and strict validation of every index file.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "core/config_error.hpp"
#include "io/depth_image.hpp"
#include "io/image_write.hpp"
#include "io/recording.hpp"
#include "io_test_util.hpp"

namespace cellguard::io {
namespace {

namespace fs = std::filesystem;

const char* k_workcell = R"(version: 1
name: io-test
bounds_m: {min: [-1, -1, 0], max: [1, 1, 2]}
voxel_size_m: 0.1
timing: {sensor_period_s: 0.05}
sensors:
  - id: cam_a
    modality: range
    resolution: {width_px: 32, height_px: 24}
    intrinsics: {fx: 30, fy: 30, cx: 15.5, cy: 11.5}
    T_world_sensor: {position_m: [1, 1, 2], look_at_m: [0, 0, 0.5]}
    frame_rate_hz: 30
  - id: cam/b
    modality: stereo
    resolution: {width_px: 40, height_px: 20}
    intrinsics: {fx: 35, fy: 35, cx: 19.5, cy: 9.5, distortion: [0.1, -0.05, 0.001, 0.002, 0.0]}
    T_world_sensor: {translation_m: [0, -1, 2], rpy_rad: [2.5, 0.1, 0.3]}
    frame_rate_hz: 15
robots:
  - id: arm
    urdf: ${shared}/data/robots/ur10e/robot.urdf
    max_accel_rad_s2: 4.0
)";

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_file(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

void replace_in_file(const fs::path& p, const std::string& from, const std::string& to) {
  std::string s = read_file(p);
  const size_t pos = s.find(from);
  ASSERT_NE(pos, std::string::npos) << from;
  s.replace(pos, from.size(), to);
  write_file(p, s);
}

// A synthetic frame: random depth in [0, 7) m with some invalid pixels, random intensity.
DepthFrame random_frame(std::mt19937& rng, int sensor, const SensorConfig& s, uint64_t seq, double t_s) {
  DepthFrame f;
  f.sensor = sensor;
  f.sequence = seq;
  f.timestamp_s = t_s;
  f.depth_m = Image<float>(s.width_px, s.height_px);
  f.intensity = Image<uint8_t>(s.width_px, s.height_px);
  std::uniform_real_distribution<float> z(0.0f, 7.0f);
  std::uniform_int_distribution<int> b(0, 255), invalid(0, 9);
  for (int64_t i = 0; i < f.depth_m.size(); ++i) {
    f.depth_m[i] = invalid(rng) == 0 ? 0.0f : z(rng);
    f.intensity[i] = uint8_t(b(rng));
  }
  f.depth_m[1] = std::nanf("");  // corrupt values are stored as "no return"
  return f;
}

struct Truth {
  std::vector<std::vector<DepthFrame>> frames;  // per sensor
  std::vector<RecordedJointState> states;       // robot 0
};

// Writes ~3 s of jittered frames from both sensors and 100 Hz joint states.
Truth write_synthetic(const fs::path& dir, uint32_t seed) {
  std::mt19937 rng(seed);
  RecordingWriterOptions options;
  options.description = "synthetic \"round trip\"";
  options.period_s = 0.05;
  RecordingWriter w(dir, k_workcell, options);
  const WorkcellConfig& wc = w.workcell();
  Truth t;
  t.frames.resize(2);
  std::uniform_real_distribution<double> jitter(-0.004, 0.004);
  for (int s = 0; s < 2; ++s) {
    const double period = 1.0 / wc.sensors[size_t(s)].frame_rate_hz;
    for (int n = 0; n < int(3.0 / period); ++n) {
      // Irrational-looking times: exactness must not rely on short decimals.
      const double ts = 0.0137 * (s + 1) + n * period + jitter(rng) + 1e-12 * n;
      t.frames[size_t(s)].push_back(random_frame(rng, s, wc.sensors[size_t(s)], 1000 + uint64_t(n), ts));
      if (n % 3 == 0 && s == 0) {  // 16-bit labels
        Image<uint16_t> labels(wc.sensors[size_t(s)].width_px, wc.sensors[size_t(s)].height_px, uint16_t(n));
        labels.at(0, 0) = 65535;
        w.write_frame(t.frames[size_t(s)].back(), labels);
      } else if (n % 3 == 0) {  // 32-bit labels (the simulator's kind | object | part)
        Image<uint32_t> labels(wc.sensors[size_t(s)].width_px, wc.sensors[size_t(s)].height_px, uint32_t(n));
        labels.at(0, 0) = 0xfedcba98u;
        labels.at(2, 0) = 0x03001002u;
        w.write_frame(t.frames[size_t(s)].back(), labels);
      } else {
        w.write_frame(t.frames[size_t(s)].back());
      }
    }
  }
  std::normal_distribution<double> q(0.0, 2.0);
  for (int n = 0; n < 300; ++n) {
    RecordedJointState js{0.0031 + n * 0.01 + jitter(rng), {}, {}};
    for (int j = 0; j < 6; ++j) js.q.push_back(q(rng)), js.qd.push_back(q(rng) / 3.0);
    w.write_robot_state(0, js.timestamp_s, js.q, js.qd);
    t.states.push_back(js);
  }
  w.close();
  return t;
}

template <class T>
int latest_at(const std::vector<T>& items, double t_s, double (*stamp)(const T&)) {
  int best = -1;
  for (size_t i = 0; i < items.size(); ++i)
    if (stamp(items[i]) <= t_s) best = int(i);
  return best;
}

TEST(Recording, RoundTripFramesStatesAndLabels) {
  const fs::path dir = test::fresh_temp_dir("rec_roundtrip") / "rec";
  const Truth truth = write_synthetic(dir, 42);
  const RecordingIndex idx = load_recording_index(dir);
  EXPECT_EQ(idx.description, "synthetic \"round trip\"");
  ASSERT_EQ(idx.sensors.size(), 2u);
  EXPECT_EQ(idx.workcell.sensors[1].id, "cam/b");
  EXPECT_TRUE(fs::exists(dir / "sensors" / "cam_b" / "frames.csv"));  // ids become safe folder names
  EXPECT_DOUBLE_EQ(idx.sensors[1].calibration.intrinsics.distortion[0], 0.1);
  for (size_t s = 0; s < 2; ++s) {
    ASSERT_EQ(idx.sensors[s].frames.size(), truth.frames[s].size());
    for (size_t n = 0; n < truth.frames[s].size(); ++n) {
      EXPECT_EQ(idx.sensors[s].frames[n].timestamp_s, truth.frames[s][n].timestamp_s);  // bit-exact
      EXPECT_EQ(idx.sensors[s].frames[n].sequence, truth.frames[s][n].sequence);
      EXPECT_EQ(idx.sensors[s].frames[n].label_file.empty(), n % 3 != 0);
    }
  }
  ASSERT_EQ(idx.robots[0].states.size(), truth.states.size());
  for (size_t n = 0; n < truth.states.size(); ++n) {
    EXPECT_EQ(idx.robots[0].states[n].timestamp_s, truth.states[n].timestamp_s);
    EXPECT_EQ(idx.robots[0].states[n].q, truth.states[n].q);
    EXPECT_EQ(idx.robots[0].states[n].qd, truth.states[n].qd);
  }
  // No schedule was written: the clock runs from the first timestamp to the last.
  EXPECT_TRUE(idx.cycles.rows.empty());
  EXPECT_DOUBLE_EQ(idx.cycles.period_s, 0.05);
  double first = 1e9, last = -1e9;
  for (const auto& fs_ : truth.frames) first = std::min(first, fs_.front().timestamp_s), last = std::max(last, fs_.back().timestamp_s);
  first = std::min(first, truth.states.front().timestamp_s);
  last = std::max(last, truth.states.back().timestamp_s);
  EXPECT_EQ(idx.cycles.start_s, first);
  EXPECT_EQ(idx.cycles.count, int(std::floor((last - first) / 0.05 + 1e-9)) + 1);
  fs::remove_all(dir.parent_path());
}

// Bad input at run time: an unreadable frame file is that sensor's problem for that cycle
// only (it delivers nothing, with the reason naming the file); the other sensor and the
// following cycles are unaffected.
TEST(Recording, AnUnreadableFrameFileIsThatSensorsErrorForThatCycleOnly) {
  const fs::path dir = test::fresh_temp_dir("rec_corrupt") / "rec";
  write_synthetic(dir, 11);
  const RecordingIndex idx = load_recording_index(dir);
  const fs::path bad = idx.sensors[0].frames[10].depth_file;
  { std::ofstream(bad, std::ios::trunc) << "not a png"; }
  RecordingSource src(dir);
  CycleInput in;
  int errors = 0, after = 0;
  bool seen_bad = false;
  while (src.next(in)) {
    const bool on_bad = src.current_frame(0) == 10;
    if (on_bad) {
      seen_bad = true;
      ++errors;
      EXPECT_FALSE(in.sensors[0].present);
      EXPECT_NE(in.sensors[0].error.find(bad.filename().string()), std::string::npos) << in.sensors[0].error;
    } else {
      EXPECT_TRUE(in.sensors[0].error.empty()) << in.sensors[0].error;
      if (seen_bad && in.sensors[0].present) ++after;
    }
    // (sensor 1 is read as before)
    EXPECT_TRUE(in.sensors[1].error.empty());
    if (src.current_frame(1) >= 0) {
      EXPECT_TRUE(in.sensors[1].present);
    }
  }
  EXPECT_GE(errors, 1);
  EXPECT_GT(after, 10);  // later frames are read again
  fs::remove_all(dir.parent_path());
}

TEST(Recording, ReplayDeliversLatestFrameAtOrBeforeEachCycle) {
  const fs::path dir = test::fresh_temp_dir("rec_replay") / "rec";
  const Truth truth = write_synthetic(dir, 7);
  RecordingSource src(dir);
  EXPECT_DOUBLE_EQ(src.period_s(), 0.05);
  CycleInput in;
  int cycles = 0, label_checks = 0;
  Image<float> expected;
  Image<uint32_t> labels;
  while (src.next(in)) {
    const double t = src.index().cycles.start_s + cycles * 0.05;
    ASSERT_EQ(in.cycle, cycles);
    ASSERT_EQ(in.time_s, t);
    ASSERT_EQ(in.sensors.size(), 2u);
    for (int s = 0; s < 2; ++s) {
      const auto& frames = truth.frames[size_t(s)];
      const int want = latest_at<DepthFrame>(frames, t, [](const DepthFrame& f) { return f.timestamp_s; });
      ASSERT_EQ(in.sensors[size_t(s)].present, want >= 0) << "cycle " << cycles << " sensor " << s;
      ASSERT_EQ(src.current_frame(s), want);
      if (want < 0) continue;
      const DepthFrame& got = in.sensors[size_t(s)].frame;
      const DepthFrame& ref = frames[size_t(want)];
      EXPECT_EQ(got.sensor, s);
      EXPECT_EQ(got.sequence, ref.sequence);
      EXPECT_EQ(got.timestamp_s, ref.timestamp_s);
      EXPECT_LE(got.timestamp_s, t);
      quantize_depth_mm(ref.depth_m, expected);
      ASSERT_TRUE(got.depth_m == expected);  // bit-identical to the quantised original
      for (int64_t i = 0; i < ref.depth_m.size(); ++i) {
        if (std::isfinite(ref.depth_m[i]) && ref.depth_m[i] > 0.0005f) {
          ASSERT_LE(std::abs(got.depth_m[i] - ref.depth_m[i]), 0.0005f + 1e-6f);
        }
      }
      EXPECT_EQ(got.depth_m[1], 0.0f);  // NaN was stored as no return
      EXPECT_TRUE(got.intensity == ref.intensity);
      ASSERT_EQ(src.current_labels(s, labels), want % 3 == 0);
      if (want % 3 == 0) {
        ++label_checks;
        EXPECT_EQ(labels.at(0, 0), s == 0 ? 65535u : 0xfedcba98u);
        EXPECT_EQ(labels.at(1, 0), uint32_t(want));
        if (s == 1) {
          EXPECT_EQ(labels.at(2, 0), 0x03001002u);
        }
      }
    }
    const int want = latest_at<RecordedJointState>(truth.states, t, [](const RecordedJointState& s) { return s.timestamp_s; });
    ASSERT_EQ(in.robots[0].present, want >= 0);
    if (want >= 0) {
      EXPECT_EQ(in.robots[0].timestamp_s, truth.states[size_t(want)].timestamp_s);
      EXPECT_EQ(in.robots[0].q, truth.states[size_t(want)].q);
      EXPECT_EQ(in.robots[0].qd, truth.states[size_t(want)].qd);
    }
    ++cycles;
  }
  EXPECT_EQ(cycles, src.cycle_count());
  EXPECT_GT(cycles, 55);
  EXPECT_GT(label_checks, 10);  // every third frame has labels
  src.rewind();
  ASSERT_TRUE(src.next(in));
  EXPECT_EQ(in.cycle, 0);
  fs::remove_all(dir.parent_path());
}

// A live source with the awkward cases a runtime must see reproduced on replay: a sensor
// whose clock runs ahead (timestamps after the cycle time), a frozen driver (same frame
// repeated), a dropped sensor, and robot states that stop updating.
class FakeLiveSource : public FrameSource {
 public:
  explicit FakeLiveSource(const WorkcellConfig& wc) : wc_(wc), rng_(99) {}
  double period_s() const override { return 0.05; }
  bool next(CycleInput& in) override {
    if (k_ == 40) return false;
    in.cycle = k_;
    in.time_s = 0.1 + 0.05 * k_;  // (not accumulated)
    in.sensors.resize(2);
    in.robots.resize(1);
    // Sensor 0: a new frame every cycle, stamped 4 ms in the future; frozen during 10..14.
    if (k_ < 10 || k_ >= 15)
      in.sensors[0] = {true, random_frame(rng_, 0, wc_.sensors[0], uint64_t(k_), in.time_s + 0.004), {}};
    // Sensor 1: every other cycle; absent 20..29 (dropped).
    in.sensors[1].present = !(k_ >= 20 && k_ < 30);
    if (in.sensors[1].present && k_ % 2 == 0)
      in.sensors[1].frame = random_frame(rng_, 1, wc_.sensors[1], uint64_t(k_ / 2), in.time_s - 0.01);
    in.robots[0].present = k_ > 0;
    if (k_ < 30) {
      in.robots[0].timestamp_s = in.time_s;
      in.robots[0].q.assign(6, 0.01 * k_);
      in.robots[0].qd.assign(6, -0.02 * k_);
    }
    ++k_;
    return true;
  }

 private:
  const WorkcellConfig& wc_;
  std::mt19937 rng_;
  int k_ = 0;
};

TEST(Recording, RecordedScheduleReplaysEveryCycleExactly) {
  const fs::path dir = test::fresh_temp_dir("rec_schedule") / "rec";
  std::vector<CycleInput> live;
  {
    RecordingWriter w(dir, k_workcell);
    FakeLiveSource src(w.workcell());
    CycleInput in;
    while (src.next(in)) {
      w.write_cycle(in);
      live.push_back(in);
    }
  }  // the destructor closes
  const RecordingIndex idx = load_recording_index(dir);
  EXPECT_EQ(idx.cycles.count, 40);
  EXPECT_EQ(idx.cycles.start_s, 0.1);
  EXPECT_EQ(idx.sensors[0].frames.size(), 35u);  // the frozen repeats are stored once
  EXPECT_EQ(idx.robots[0].states.size(), 29u);
  RecordingSource src(dir);
  CycleInput in;
  Image<float> q;
  for (const CycleInput& ref : live) {
    ASSERT_TRUE(src.next(in));
    ASSERT_EQ(in.cycle, ref.cycle);
    ASSERT_EQ(in.time_s, ref.time_s);
    for (size_t s = 0; s < 2; ++s) {
      ASSERT_EQ(in.sensors[s].present, ref.sensors[s].present) << ref.cycle;
      if (!ref.sensors[s].present) continue;
      EXPECT_EQ(in.sensors[s].frame.sequence, ref.sensors[s].frame.sequence);
      EXPECT_EQ(in.sensors[s].frame.timestamp_s, ref.sensors[s].frame.timestamp_s);
      quantize_depth_mm(ref.sensors[s].frame.depth_m, q);
      EXPECT_TRUE(in.sensors[s].frame.depth_m == q);
      EXPECT_TRUE(in.sensors[s].frame.intensity == ref.sensors[s].frame.intensity);
    }
    ASSERT_EQ(in.robots[0].present, ref.robots[0].present);
    if (ref.robots[0].present) {
      EXPECT_EQ(in.robots[0].timestamp_s, ref.robots[0].timestamp_s);
      EXPECT_EQ(in.robots[0].q, ref.robots[0].q);
    }
  }
  EXPECT_FALSE(src.next(in));
  fs::remove_all(dir.parent_path());
}

// What a driver author writes by hand around real frames: a TUM RGB-D Kinect depth PNG
// (5000 units per metre) twice, 0.1 s apart.
fs::path make_tum_recording(const fs::path& root) {
  const fs::path dir = root / "tum";
  fs::create_directories(dir / "kinect");
  const fs::path png = test::shared_depth_dir() / "tum_rgbd_kinect" / "TUM_depth.png";
  fs::copy_file(png, dir / "kinect" / "a.png");
  fs::copy_file(png, dir / "kinect" / "b.png");
  write_file(dir / "cell.yaml", R"(version: 1
bounds_m: {min: [-3, -3, 0], max: [3, 3, 3]}
voxel_size_m: 0.1
timing: {sensor_period_s: 0.05}
sensors:
  - id: kinect
    modality: stereo
    resolution: {width_px: 640, height_px: 480}
    intrinsics: {fx: 525.0, fy: 525.0, cx: 319.5, cy: 239.5}
    T_world_sensor: {position_m: [2, 2, 2.5], look_at_m: [0, 0, 0]}
)");
  write_file(dir / "recording.yaml", R"(format: cellguard-recording
version: 1
description: TUM RGB-D freiburg3 Kinect frame (CC BY 4.0, Sturm et al. 2012)
workcell: cell.yaml
sensors:
  - id: kinect
    modality: stereo
    resolution: {width_px: 640, height_px: 480}
    intrinsics: {fx: 525.0, fy: 525.0, cx: 319.5, cy: 239.5}
    T_world_sensor: {position_m: [2, 2, 2.5], look_at_m: [0, 0, 0]}
    depth_scale_units_per_m: 5000
    frames: kinect/frames.csv
)");
  write_file(dir / "kinect" / "frames.csv", "sequence,timestamp_s,depth_file,intensity_file\n7,10.0,a.png,\n8,10.1,b.png,\n");
  return dir;
}

TEST(Recording, RealTumFramesReplayThroughRecordingSource) {
  const fs::path dir = make_tum_recording(test::fresh_temp_dir("rec_tum"));
  RecordingSource src(dir);
  EXPECT_EQ(src.workcell().sensors[0].id, "kinect");
  EXPECT_EQ(src.cycle_count(), 3);  // 10.0, 10.05, 10.1
  CycleInput in;
  std::vector<uint64_t> seqs;
  while (src.next(in)) {
    ASSERT_TRUE(in.sensors[0].present);
    const DepthFrame& f = in.sensors[0].frame;
    seqs.push_back(f.sequence);
    EXPECT_FLOAT_EQ(f.depth_m.at(320, 240), 2.184f);
    EXPECT_FLOAT_EQ(f.depth_m.at(500, 400), 2.333f);
    EXPECT_EQ(f.depth_m.at(0, 0), 0.0f);
    EXPECT_TRUE(f.intensity.empty());
    EXPECT_TRUE(in.robots.empty());
  }
  EXPECT_EQ(seqs, (std::vector<uint64_t>{7, 7, 8}));
  fs::remove_all(dir.parent_path());
}

TEST(Recording, CycleClockFromRecordingYaml) {
  const fs::path dir = make_tum_recording(test::fresh_temp_dir("rec_clock"));
  replace_in_file(dir / "recording.yaml", "workcell: cell.yaml\n", "workcell: cell.yaml\ncycles: {start_s: 9.95, period_s: 0.1, count: 4}\n");
  RecordingSource src(dir);
  CycleInput in;
  std::vector<int> present;
  while (src.next(in)) present.push_back(in.sensors[0].present ? int(in.sensors[0].frame.sequence) : -1);
  EXPECT_EQ(present, (std::vector<int>{-1, 7, 8, 8}));  // 9.95: nothing yet; 10.05: a; 10.15, 10.25: b
  fs::remove_all(dir.parent_path());
}

// Each broken recording must be rejected with a message naming the file and the place.
void expect_error(const fs::path& dir, const std::vector<std::string>& parts) {
  try {
    RecordingSource src(dir);
    CycleInput in;
    while (src.next(in)) {
    }
    FAIL() << "no error; expected one mentioning " << parts.front();
  } catch (const ConfigError& e) {
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << "\nmissing: " << p;
  }
}

// A frame file that only decoding can find broken: that sensor delivers nothing in the cycles
// that need it, with the reason (the pipeline turns it into an invalid_frame fault).
void expect_frame_error(const fs::path& dir, const std::vector<std::string>& parts) {
  RecordingSource src(dir);
  CycleInput in;
  std::string error;
  while (src.next(in))
    for (const SensorSample& s : in.sensors)
      if (!s.error.empty()) {
        EXPECT_FALSE(s.present);
        error = s.error;
      }
  ASSERT_FALSE(error.empty()) << "no error; expected one mentioning " << parts.front();
  for (const auto& p : parts) EXPECT_NE(error.find(p), std::string::npos) << error << "\nmissing: " << p;
}

TEST(Recording, ValidationNamesFileAndKeyPath) {
  const fs::path root = test::fresh_temp_dir("rec_bad");
  int n = 0;
  const auto fresh = [&] {
    const fs::path d = root / std::to_string(n++);
    fs::create_directories(d);
    const fs::path tum = make_tum_recording(d);
    return tum;
  };
  expect_error(root / "nothing", {"recording.yaml", "not found"});
  fs::path d = fresh();
  replace_in_file(d / "recording.yaml", "    intrinsics:", "    intrinsic:");
  expect_error(d, {"recording.yaml", "sensors[0].intrinsic", "did you mean 'intrinsics'"});
  d = fresh();
  replace_in_file(d / "recording.yaml", "{fx: 525.0, fy: 525.0, cx: 319.5", "{fx: 526.0, fy: 525.0, cx: 319.5");
  expect_error(d, {"recording.yaml", "sensors[0].intrinsics.fx", "expected 525", "got 526"});
  d = fresh();
  replace_in_file(d / "recording.yaml", "look_at_m: [0, 0, 0]}\n    depth", "look_at_m: [0, 0, 0.01]}\n    depth");
  expect_error(d, {"sensors[0].T_world_sensor", "pose of sensor 'kinect'"});
  d = fresh();
  replace_in_file(d / "recording.yaml", "    depth_scale_units_per_m: 5000\n", "");
  expect_error(d, {"sensors[0].depth_scale_units_per_m", "missing required key"});
  d = fresh();
  replace_in_file(d / "recording.yaml", "- id: kinect\n    modality", "- id: kinekt\n    modality");
  expect_error(d, {"sensors[0].id", "'kinekt' is not in the workcell"});
  d = fresh();
  replace_in_file(d / "recording.yaml", "version: 1\ndesc", "version: 2\ndesc");
  expect_error(d, {"recording.yaml", "version", "expected 1"});
  d = fresh();
  replace_in_file(d / "cell.yaml", "voxel_size_m: 0.1", "voxel_size_m: -0.1");
  expect_error(d, {"cell.yaml", "voxel_size_m"});
  d = fresh();
  fs::remove(d / "kinect" / "b.png");
  expect_error(d, {"frames.csv:3", "depth_file", "file not found", "b.png"});
  d = fresh();
  replace_in_file(d / "kinect" / "frames.csv", "8,10.1,", "8,10.1x,");
  expect_error(d, {"frames.csv:3", "timestamp_s", "expected a finite number, got '10.1x'"});
  d = fresh();
  replace_in_file(d / "kinect" / "frames.csv", "8,10.1,", "8,9.9,");
  expect_error(d, {"frames.csv:3", "non-decreasing"});
  d = fresh();  // one corrupt timestamp far in the future: a clear error, not days of cycles
  replace_in_file(d / "kinect" / "frames.csv", "8,10.1,", "8,1000000,");
  expect_error(d, {"frames.csv:3", "timestamp_s", "expected at most 60 s after the previous row"});
  d = fresh();  // a scale that puts every 16-bit depth beyond any range (or below a millimetre)
  replace_in_file(d / "recording.yaml", "depth_scale_units_per_m: 5000", "depth_scale_units_per_m: 1e40");
  expect_error(d, {"sensors[0].depth_scale_units_per_m", "expected a number in"});
  d = fresh();
  replace_in_file(d / "recording.yaml", "depth_scale_units_per_m: 5000", "depth_scale_units_per_m: 1e-40");
  expect_error(d, {"sensors[0].depth_scale_units_per_m"});
  d = fresh();  // no gap over 60 s, but more than a day of data and no cycles.count
  {
    std::string rows = "sequence,timestamp_s,depth_file,intensity_file\n";
    for (int i = 0; i <= 1450; ++i) rows += fmt::format("{},{},a.png,\n", i, 60 * i);
    write_file(d / "kinect" / "frames.csv", rows);
  }
  expect_error(d, {"recording.yaml", "cycles", "span 87000 s", "expected at most 86400 s"});
  d = fresh();
  replace_in_file(d / "kinect" / "frames.csv", "depth_file,", "depth,");
  expect_error(d, {"frames.csv:1", "header", "expected 'sequence,timestamp_s,depth_file,intensity_file'"});
  d = fresh();
  replace_in_file(d / "kinect" / "frames.csv", "8,10.1,b.png,", "8,10.1,b.png");
  expect_error(d, {"frames.csv:3", "expected 4 fields, got 3"});
  d = fresh();  // wrong size, caught from the PNG header at open
  write_png(d / "kinect" / "b.png", Image<uint16_t>(320, 240, 1000));
  expect_error(d, {"b.png", "expected 640x480 (the sensor's resolution), got 320x240"});
  d = fresh();  // 8-bit PNG where a 16-bit depth PNG belongs
  write_png(d / "kinect" / "b.png", Image<uint8_t>(640, 480, 10));
  expect_error(d, {"b.png", "expected a 16-bit grey PNG, got a PNG of bit depth 8 colour type 0"});
  d = fresh();  // wrong size in a TIFF: only decoding can tell, next() reports it
  fs::copy_file(test::shared_depth_dir() / "pcl_openni_grabber" / "frame_20121214T142255.814212_depth.tiff", d / "kinect" / "c.tiff");
  replace_in_file(d / "cell.yaml", "width_px: 640, height_px: 480", "width_px: 640, height_px: 400");
  replace_in_file(d / "recording.yaml", "width_px: 640, height_px: 480", "width_px: 640, height_px: 400");
  write_file(d / "kinect" / "frames.csv", "sequence,timestamp_s,depth_file,intensity_file\n1,0,c.tiff,\n");
  expect_frame_error(d, {"c.tiff", "expected 640x400 (resolution of sensor 'kinect'), got 640x480"});
  d = fresh();  // a truncated PNG: header fine, decoding fails
  {
    const std::string bytes = read_file(d / "kinect" / "b.png");
    write_file(d / "kinect" / "b.png", bytes.substr(0, 200));
  }
  expect_frame_error(d, {"b.png", "cannot decode"});
  fs::remove_all(root);
}

TEST(Recording, RobotCsvAndScheduleValidation) {
  const fs::path root = test::fresh_temp_dir("rec_bad_robot");
  int n = 0;
  const auto fresh = [&] {
    const fs::path d = root / std::to_string(n++);
    RecordingWriter w(d, k_workcell);
    CycleInput in;
    in.sensors.resize(2);
    in.robots.resize(1);
    in.robots[0] = {true, 0.5, std::vector<double>(6, 0.1), std::vector<double>(6, 0.0)};
    in.time_s = 0.5;
    w.write_cycle(in);
    in.time_s = 0.55;
    w.write_cycle(in);
    return d;
  };
  fs::path d = fresh();
  { RecordingSource ok(d); EXPECT_EQ(ok.cycle_count(), 2); }
  replace_in_file(d / "robots" / "arm.csv", "0.5,arm,", "0.5,arm2,");
  expect_error(d, {"arm.csv:2", "robot", "expected 'arm', got 'arm2'"});
  d = fresh();
  replace_in_file(d / "robots" / "arm.csv", ",0,0,0,0,0,0\n", ",0,0,0,0,0\n");
  expect_error(d, {"arm.csv:2", "expected 14 fields (time_s, robot, 6 q, 6 qd), got 13"});
  d = fresh();
  replace_in_file(d / "cycles.csv", "1,0.55,-1,-1,0", "1,0.55,-1,-1,1");
  expect_error(d, {"cycles.csv:3", "robot:arm", "expected a row index < 1 (or -1), got 1"});
  d = fresh();
  replace_in_file(d / "recording.yaml", "  count: 2\n", "  count: 3\n");
  expect_error(d, {"cycles.count is 3", "has 2 cycles"});
  d = fresh();
  replace_in_file(d / "recording.yaml", "robots:\n  - id: \"arm\"\n    joints: 6\n    joint_states: robots/arm.csv\n", "");
  expect_error(d, {"recording.yaml", "missing workcell robot 'arm'"});
  fs::remove_all(root);
}

TEST(Recording, WriterFromLoadedWorkcellKeepsVoxelOverride) {
  const fs::path root = test::fresh_temp_dir("rec_cfg");
  WorkcellConfig cfg = testbed_workcell();
  set_voxel_size(cfg, 0.02);
  { RecordingWriter w(root / "r", cfg); }
  const RecordingIndex idx = load_recording_index(root / "r");
  EXPECT_EQ(idx.workcell.voxel_size_m, 0.02);
  EXPECT_EQ(idx.workcell.sensors.size(), cfg.sensors.size());
  EXPECT_EQ(idx.workcell.robots[0].urdf, cfg.robots[0].urdf);
  EXPECT_EQ(idx.workcell_yaml, std::string(testbed_workcell_yaml()));
  EXPECT_EQ(idx.cycles.count, 0);  // no data: no cycles
  RecordingSource src(root / "r");
  CycleInput in;
  EXPECT_FALSE(src.next(in));
  fs::remove_all(root);
}

TEST(Recording, WriterRejectsMisuse) {
  const fs::path root = test::fresh_temp_dir("rec_writer");
  RecordingWriter w(root / "r", k_workcell);
  DepthFrame f;
  f.sensor = 0;
  f.depth_m = Image<float>(31, 24);
  EXPECT_THROW(w.write_frame(f), std::invalid_argument);  // wrong size
  f.sensor = 5;
  EXPECT_THROW(w.write_frame(f), std::invalid_argument);  // no such sensor
  f.sensor = 0;
  f.depth_m = Image<float>(32, 24, 1.0f);
  f.timestamp_s = 1.0;
  EXPECT_EQ(w.write_frame(f), 0);
  f.timestamp_s = 0.5;
  EXPECT_THROW(w.write_frame(f), std::invalid_argument);  // older than the previous one
  const std::vector<double> q6(6, 0.0), q5(5, 0.0);
  EXPECT_EQ(w.write_robot_state(0, 0.0, q6, q6), 0);
  EXPECT_THROW(w.write_robot_state(0, 0.1, q5, q5), std::invalid_argument);
  EXPECT_THROW(w.write_robot_state(0, 0.1, q6, std::vector<double>(6, NAN)), std::invalid_argument);
  EXPECT_THROW(w.write_ground_truth_file("../escape", "x"), std::invalid_argument);
  w.write_ground_truth_file("people.jsonl", "{\"t\":0}\n");
  w.close();
  EXPECT_THROW(RecordingWriter(root / "r", k_workcell), ConfigError);  // not empty: never overwrite
  EXPECT_THROW(RecordingWriter(root / "r2", "version: 1\nbogus: 3\n"), ConfigError);
  const RecordingIndex idx = load_recording_index(root / "r");
  ASSERT_EQ(idx.ground_truth_files.size(), 1u);
  EXPECT_EQ(read_file(idx.ground_truth_files[0]), "{\"t\":0}\n");
  fs::remove_all(root);
}

}  // namespace
}  // namespace cellguard::io
