// Reading and validating a recording's index: recording.yaml, workcell.yaml and the CSVs.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "core/yaml_reader.hpp"
#include "io/image_read.hpp"
#include "io/internal/text_format.hpp"
#include "io/recording.hpp"

namespace cellguard::io {

namespace fs = std::filesystem;
using internal::CsvFile;
using internal::CsvRow;

namespace {

// The shared reader's checks (a regular file, at most kMaxConfigFileBytes), reported at
// the recording.yaml key that names the file.
std::string read_text(const fs::path& file, const YamlValue& where) {
  try {
    return read_config_file(file);
  } catch (const ConfigError& e) {
    where.fail(e.what());
  }
}

// Rejects unknown keys before any required key is read, so a misspelt key reads
// "unknown key (did you mean ...)" rather than "missing required key".
void check_keys(const YamlValue& v, std::initializer_list<std::string_view> keys) {
  MapReader m(v);
  for (const auto k : keys) (void)m.optional(k);
  m.finish();
}

// Fails at `where` unless got == expected (relative tolerance: the values went through text).
void expect_same(const YamlValue& where, double expected, double got, std::string_view workcell_file,
                 std::string_view sensor_id) {
  if (std::abs(expected - got) <= 1e-9 * std::max(1.0, std::abs(expected))) return;
  where.fail(fmt::format("expected {} (as in {}, sensor '{}'), got {}", expected, workcell_file, sensor_id, got));
}

// Reads one sensors[i] entry and checks it agrees with the workcell's sensor of that id.
RecordedSensor read_sensor(const YamlValue& v, const WorkcellConfig& wc, const fs::path& dir, int& workcell_index) {
  check_keys(v, {"id", "modality", "resolution", "intrinsics", "T_world_sensor", "depth_scale_units_per_m", "frames"});
  MapReader m(v);
  RecordedSensor s;
  SensorConfig& c = s.calibration;
  auto id = m.required("id");
  c.id = id.string();
  workcell_index = wc.sensor_index(c.id);
  if (workcell_index < 0) id.fail(fmt::format("sensor '{}' is not in the workcell ({})", c.id, wc.source_name));
  const SensorConfig& w = wc.sensors[size_t(workcell_index)];
  auto modality = m.required("modality");
  c.modality = modality.one_of({"range", "stereo"}) == "range" ? Modality::range : Modality::stereo;
  if (c.modality != w.modality)
    modality.fail(fmt::format("expected {} (as in {}, sensor '{}'), got {}", to_string(w.modality), wc.source_name, c.id,
                              to_string(c.modality)));
  {
    MapReader r(m.required("resolution"));
    auto wv = r.required("width_px");
    c.width_px = wv.integer_at_least(1);
    expect_same(wv, w.width_px, c.width_px, wc.source_name, c.id);
    auto hv = r.required("height_px");
    c.height_px = hv.integer_at_least(1);
    expect_same(hv, w.height_px, c.height_px, wc.source_name, c.id);
    r.finish();
  }
  {
    MapReader in(m.required("intrinsics"));
    const auto take = [&](std::string_view key, double expected, double& out, bool positive) {
      auto x = in.required(key);
      out = positive ? x.positive() : x.number();
      expect_same(x, expected, out, wc.source_name, c.id);
    };
    take("fx", w.intrinsics.fx, c.intrinsics.fx, true);
    take("fy", w.intrinsics.fy, c.intrinsics.fy, true);
    take("cx", w.intrinsics.cx, c.intrinsics.cx, false);
    take("cy", w.intrinsics.cy, c.intrinsics.cy, false);
    if (auto d = in.optional("distortion")) {
      const auto k = d->numbers(5);
      for (size_t i = 0; i < 5; ++i) {
        c.intrinsics.distortion[i] = k[i];
        expect_same(d->items()[i], w.intrinsics.distortion[i], k[i], wc.source_name, c.id);
      }
    } else if (w.intrinsics.has_distortion()) {
      in.value().fail(fmt::format("missing distortion: the workcell ({}) gives sensor '{}' a distortion model",
                                  wc.source_name, c.id));
    }
    in.finish();
  }
  auto pose = m.required("T_world_sensor");
  c.T_world_sensor = pose.pose();
  const double pose_err = (c.T_world_sensor.matrix() - w.T_world_sensor.matrix()).cwiseAbs().maxCoeff();
  if (pose_err > 1e-9)
    pose.fail(fmt::format("expected the pose of sensor '{}' in {} (differs by up to {:.3g})", c.id, wc.source_name, pose_err));
  // 1 (metres) to 10^6 (micrometres) units per metre; 1000 (mm) and 5000 (TUM) are common.
  // Outside it, 16-bit depths would all be beyond any sensor's range or below a millimetre.
  s.depth_units_per_m = m.required("depth_scale_units_per_m").number_in(1.0, 1e6);
  s.frames_csv = m.required("frames").path_value(dir);
  m.finish();
  // Everything else (rates, noise, ranges) comes from the workcell.
  const SensorConfig keep = c;
  c = w;
  c.intrinsics = keep.intrinsics;
  c.T_world_sensor = keep.T_world_sensor;
  return s;
}

std::string display_of(const fs::path& p) { return p.lexically_normal().string(); }

// Checks that an image file exists and, if it is a PNG, that its header matches.
// Accepted PNG sample formats: {bit depth, colour type}.
struct PngFormat {
  int bit_depth, color_type;
  bool operator==(const PngFormat&) const = default;
};

void check_image(const fs::path& file, const CsvFile& f, const CsvRow& row, std::string_view column, int width,
                 int height, std::initializer_list<PngFormat> formats, std::string_view expected) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) internal::csv_fail(f, row, column, fmt::format("file not found: {}", file.string()));
  const auto h = read_png_header(file);
  if (!h) return;  // TIFF / PGM: checked when decoded
  if (std::find(formats.begin(), formats.end(), PngFormat{h->bit_depth, h->color_type}) == formats.end())
    internal::csv_fail(f, row, column,
                       fmt::format("{}: expected {}, got a PNG of bit depth {} colour type {}", file.string(), expected,
                                   h->bit_depth, h->color_type));
  if (h->width_px != width || h->height_px != height)
    internal::csv_fail(f, row, column,
                       fmt::format("{}: expected {}x{} (the sensor's resolution), got {}x{}", file.string(), width,
                                   height, h->width_px, h->height_px));
}

// A stream's consecutive timestamps more than kMaxTimestampStep_s apart: a corrupt
// timestamp, or a recording that paused. Replayed without a schedule, one timestamp 10^6 s
// off meant 2 * 10^7 cycles of faults (the replay never finished).
constexpr double kMaxTimestampStep_s = 60.0;

void check_step(const CsvFile& f, const CsvRow& row, const char* field, double previous_s, double t_s) {
  if (t_s - previous_s > kMaxTimestampStep_s)
    internal::csv_fail(f, row, field,
                       fmt::format("expected at most {} s after the previous row ({}), got {} (a corrupt timestamp? "
                                   "split a recording that paused)",
                                   kMaxTimestampStep_s, internal::exact(previous_s), internal::exact(t_s)));
}

void read_frames(RecordedSensor& s) {
  const CsvFile f = internal::read_csv(s.frames_csv, display_of(s.frames_csv));
  const std::vector<std::string> base{"sequence", "timestamp_s", "depth_file", "intensity_file"};
  std::vector<std::string> with_labels = base;
  with_labels.push_back("label_file");
  if (f.rows.front().fields != with_labels) internal::csv_expect_header(f, base);
  const size_t ncol = f.rows.front().fields.size();
  const fs::path folder = s.frames_csv.parent_path();
  const auto resolve = [&](const std::string& name) { return name.empty() ? fs::path() : (folder / name).lexically_normal(); };
  const int w = s.calibration.width_px, h = s.calibration.height_px;
  for (size_t r = 1; r < f.rows.size(); ++r) {
    const CsvRow& row = f.rows[r];
    if (row.fields.size() != ncol)
      internal::csv_fail(f, row, "row", fmt::format("expected {} fields, got {}", ncol, row.fields.size()));
    RecordedFrame fr;
    fr.sequence = uint64_t(internal::csv_integer(f, row, 0, "sequence", 0));
    fr.timestamp_s = internal::csv_number(f, row, 1, "timestamp_s");
    if (!s.frames.empty() && fr.timestamp_s < s.frames.back().timestamp_s)
      internal::csv_fail(f, row, "timestamp_s",
                         fmt::format("expected timestamps in non-decreasing order, got {} after {}", row.fields[1],
                                     internal::exact(s.frames.back().timestamp_s)));
    if (!s.frames.empty()) check_step(f, row, "timestamp_s", s.frames.back().timestamp_s, fr.timestamp_s);
    if (row.fields[2].empty()) internal::csv_fail(f, row, "depth_file", "expected a file name, got nothing");
    fr.depth_file = resolve(row.fields[2]);
    fr.intensity_file = resolve(row.fields[3]);
    if (ncol == 5) fr.label_file = resolve(row.fields[4]);
    check_image(fr.depth_file, f, row, "depth_file", w, h, {{16, 0}}, "a 16-bit grey PNG");
    if (!fr.intensity_file.empty())
      check_image(fr.intensity_file, f, row, "intensity_file", w, h, {{8, 0}}, "an 8-bit grey PNG");
    if (!fr.label_file.empty())
      check_image(fr.label_file, f, row, "label_file", w, h, {{16, 0}, {8, 0}, {8, 6}},
                  "a 16/8-bit grey or 8-bit RGBA (32-bit label) PNG");
    s.frames.push_back(std::move(fr));
  }
}

std::vector<std::string> joint_header(int n) {
  std::vector<std::string> h{"time_s", "robot"};
  for (int i = 0; i < n; ++i) h.push_back(fmt::format("q{}", i));
  for (int i = 0; i < n; ++i) h.push_back(fmt::format("qd{}", i));
  return h;
}

void read_joint_states(RecordedRobot& r) {
  const CsvFile f = internal::read_csv(r.joint_states_csv, display_of(r.joint_states_csv));
  const auto header = joint_header(r.joints);
  internal::csv_expect_header(f, header);
  for (size_t i = 1; i < f.rows.size(); ++i) {
    const CsvRow& row = f.rows[i];
    if (row.fields.size() != header.size())
      internal::csv_fail(f, row, "row", fmt::format("expected {} fields (time_s, robot, {} q, {} qd), got {}",
                                                     header.size(), r.joints, r.joints, row.fields.size()));
    RecordedJointState s;
    s.timestamp_s = internal::csv_number(f, row, 0, "time_s");
    if (!r.states.empty() && s.timestamp_s < r.states.back().timestamp_s)
      internal::csv_fail(f, row, "time_s", "expected times in non-decreasing order");
    if (!r.states.empty()) check_step(f, row, "time_s", r.states.back().timestamp_s, s.timestamp_s);
    if (row.fields[1] != r.id) internal::csv_fail(f, row, "robot", fmt::format("expected '{}', got '{}'", r.id, row.fields[1]));
    for (int j = 0; j < r.joints; ++j) {
      s.q.push_back(internal::csv_number(f, row, size_t(2 + j), header[size_t(2 + j)]));
      s.qd.push_back(internal::csv_number(f, row, size_t(2 + r.joints + j), header[size_t(2 + r.joints + j)]));
    }
    r.states.push_back(std::move(s));
  }
}

void read_schedule(const fs::path& file, RecordingIndex& rec) {
  const CsvFile f = internal::read_csv(file, display_of(file));
  std::vector<std::string> header{"cycle", "time_s"};
  for (const auto& s : rec.workcell.sensors) header.push_back("sensor:" + s.id);
  for (const auto& r : rec.workcell.robots) header.push_back("robot:" + r.id);
  internal::csv_expect_header(f, header);
  const size_t ns = rec.sensors.size(), nr = rec.robots.size();
  for (size_t i = 1; i < f.rows.size(); ++i) {
    const CsvRow& row = f.rows[i];
    if (row.fields.size() != header.size())
      internal::csv_fail(f, row, "row", fmt::format("expected {} fields, got {}", header.size(), row.fields.size()));
    if (internal::csv_integer(f, row, 0, "cycle", 0) != int64_t(i - 1))
      internal::csv_fail(f, row, "cycle", fmt::format("expected {} (cycles in order from 0)", i - 1));
    CycleSchedule::Row c;
    c.time_s = internal::csv_number(f, row, 1, "time_s");
    if (!rec.cycles.rows.empty() && c.time_s < rec.cycles.rows.back().time_s)
      internal::csv_fail(f, row, "time_s", "expected cycle times in non-decreasing order");
    for (size_t k = 0; k < ns + nr; ++k) {
      const size_t n = k < ns ? rec.sensors[k].frames.size() : rec.robots[k - ns].states.size();
      const int64_t v = internal::csv_integer(f, row, 2 + k, header[2 + k], -1);
      if (v >= int64_t(n) && n == 0)
        internal::csv_fail(f, row, header[2 + k],
                           fmt::format("expected -1: its {} has no rows, got {}",
                                       k < ns ? "frames.csv" : "joint-state CSV", v));
      if (v >= int64_t(n))
        internal::csv_fail(f, row, header[2 + k], fmt::format("expected a row index < {} (or -1), got {}", n, v));
      (k < ns ? c.sensor_rows : c.robot_rows).push_back(int(v));
    }
    rec.cycles.rows.push_back(std::move(c));
  }
}

constexpr double kMaxDerivedSpan_s = 24.0 * 3600.0;  // cycles derived from the data: a day at most

// Fills the cycle clock's defaults from the data: start at the first timestamp, run to the last.
void derive_clock(RecordingIndex& rec, bool has_start, bool has_count) {
  CycleSchedule& c = rec.cycles;
  if (!c.rows.empty()) {
    if (!has_start) c.start_s = c.rows.front().time_s;
    if (!has_count) c.count = int(c.rows.size());
    return;
  }
  double first = INFINITY, last = -INFINITY;
  for (const auto& s : rec.sensors)
    if (!s.frames.empty()) first = std::min(first, s.frames.front().timestamp_s), last = std::max(last, s.frames.back().timestamp_s);
  for (const auto& r : rec.robots)
    if (!r.states.empty()) first = std::min(first, r.states.front().timestamp_s), last = std::max(last, r.states.back().timestamp_s);
  if (!has_start) c.start_s = std::isfinite(first) ? first : 0.0;
  if (has_count || !std::isfinite(last) || last < c.start_s) {
    if (!has_count) c.count = 0;
    return;
  }
  // Streams that do not overlap (one starts a day after another) would replay as cycles of
  // faults without end: a day at most unless cycles.count says more.
  if (last - c.start_s > kMaxDerivedSpan_s || (last - c.start_s) / c.period_s > 1e8)
    throw ConfigError(fmt::format("{}: cycles: the streams' timestamps span {} s (from {} to {}); expected at most {} s "
                                  "(set cycles.start_s and cycles.count to replay a part)",
                                  (rec.dir / "recording.yaml").string(), last - c.start_s, c.start_s, last,
                                  kMaxDerivedSpan_s));
  c.count = int(std::floor((last - c.start_s) / c.period_s + 1e-9)) + 1;
}

}  // namespace

RecordingIndex load_recording_index(const fs::path& dir_in) {
  const fs::path dir = fs::absolute(dir_in).lexically_normal();
  const fs::path yaml_file = dir / "recording.yaml";
  std::error_code ec;
  if (!fs::is_regular_file(yaml_file, ec))
    throw ConfigError(fmt::format("{}: not found ({} is not a cellguard recording, or it was not closed)",
                                  yaml_file.string(), dir_in.string()));
  const YamlValue root = parse_yaml_file(yaml_file);
  check_keys(root, {"format", "version", "description", "workcell", "workcell_base_dir", "workcell_voxel_size_m",
                    "cycles", "sensors", "robots", "ground_truth_files"});
  MapReader m(root);
  RecordingIndex rec;
  rec.dir = dir;
  auto format = m.required("format");
  if (format.string() != "cellguard-recording") format.fail_expected("'cellguard-recording'");
  auto version = m.required("version");
  if (version.integer() != k_recording_version) version.fail_expected(fmt::format("{} (the only supported version)", k_recording_version));
  if (auto d = m.optional("description")) rec.description = d->string();
  auto wc = m.required("workcell");
  const fs::path wc_file = wc.path_value(dir);
  rec.workcell_yaml = read_text(wc_file, wc);
  const fs::path base = m.has("workcell_base_dir") ? m.required("workcell_base_dir").path_value(dir) : dir;
  rec.workcell = load_workcell_text(rec.workcell_yaml, wc_file.string(), base);
  if (auto v = m.optional("workcell_voxel_size_m")) {
    try {
      set_voxel_size(rec.workcell, v->positive());
    } catch (const ConfigError& e) {
      v->fail(e.what());
    }
  }
  bool has_start = false, has_count = false;
  std::optional<fs::path> schedule;
  rec.cycles.period_s = rec.workcell.timing.sensor_period_s;
  if (auto c = m.optional("cycles")) {
    MapReader cm(*c);
    if (auto x = cm.optional("period_s")) rec.cycles.period_s = x->positive();
    if (auto x = cm.optional("start_s")) rec.cycles.start_s = x->number(), has_start = true;
    if (auto x = cm.optional("count")) rec.cycles.count = x->integer_at_least(0), has_count = true;
    if (auto x = cm.optional("schedule")) schedule = x->path_value(dir);
    cm.finish();
  }
  rec.sensors.resize(rec.workcell.sensors.size());
  {
    auto list = m.required("sensors");
    std::vector<bool> seen(rec.workcell.sensors.size(), false);
    for (const auto& item : list.items()) {
      int wi = -1;
      RecordedSensor s = read_sensor(item, rec.workcell, dir, wi);
      if (seen[size_t(wi)]) item.fail(fmt::format("duplicate sensor id '{}'", s.calibration.id));
      seen[size_t(wi)] = true;
      rec.sensors[size_t(wi)] = std::move(s);
    }
    for (size_t i = 0; i < seen.size(); ++i)
      if (!seen[i]) list.fail(fmt::format("missing workcell sensor '{}' ({})", rec.workcell.sensors[i].id, rec.workcell.source_name));
  }
  rec.robots.resize(rec.workcell.robots.size());
  {
    std::vector<bool> seen(rec.workcell.robots.size(), false);
    auto list = m.optional("robots");
    if (list)
      for (const auto& item : list->items()) {
        check_keys(item, {"id", "joints", "joint_states"});
        MapReader rm(item);
        RecordedRobot r;
        auto id = rm.required("id");
        r.id = id.string();
        const int wi = rec.workcell.robot_index(r.id);
        if (wi < 0) id.fail(fmt::format("robot '{}' is not in the workcell ({})", r.id, rec.workcell.source_name));
        if (seen[size_t(wi)]) id.fail(fmt::format("duplicate robot id '{}'", r.id));
        seen[size_t(wi)] = true;
        r.joints = rm.required("joints").integer_at_least(0);
        r.joint_states_csv = rm.required("joint_states").path_value(dir);
        rm.finish();
        rec.robots[size_t(wi)] = std::move(r);
      }
    for (size_t i = 0; i < seen.size(); ++i)
      if (!seen[i])
        (list ? *list : root).fail(fmt::format("robots: missing workcell robot '{}' ({})", rec.workcell.robots[i].id, rec.workcell.source_name));
  }
  if (auto g = m.optional("ground_truth_files"))
    for (const auto& item : g->items()) {
      rec.ground_truth_files.push_back(item.path_value(dir));
      if (!fs::is_regular_file(rec.ground_truth_files.back(), ec))
        item.fail(fmt::format("file not found: {}", rec.ground_truth_files.back().string()));
    }
  m.finish();
  for (auto& s : rec.sensors) read_frames(s);
  for (auto& r : rec.robots) read_joint_states(r);
  if (schedule) read_schedule(*schedule, rec);
  derive_clock(rec, has_start, has_count);
  if (!rec.cycles.rows.empty() && int(rec.cycles.rows.size()) != rec.cycles.count)
    throw ConfigError(fmt::format("{}: cycles.count is {} but {} has {} cycles", yaml_file.string(), rec.cycles.count,
                                  schedule->string(), rec.cycles.rows.size()));
  return rec;
}

}  // namespace cellguard::io
