#include "core/workcell_config.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <optional>
#include <set>

#include "core/embedded_files.hpp"
#include "core/fixture_bounds.hpp"
#include "core/lens.hpp"
#include "core/yaml_reader.hpp"

namespace cellguard {

std::string_view to_string(Modality m) { return m == Modality::range ? "range" : "stereo"; }

std::string_view to_string(AccessFace f) {
  switch (f) {
    case AccessFace::x_min: return "x_min";
    case AccessFace::x_max: return "x_max";
    case AccessFace::y_min: return "y_min";
    case AccessFace::y_max: return "y_max";
    case AccessFace::z_max: return "z_max";
  }
  return "?";
}

uint64_t fnv1a64(std::string_view text, uint64_t seed) {
  uint64_t h = seed;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::filesystem::path shared_dir() {
  if (const char* env = std::getenv("CELLGUARD_SHARED_DIR"); env && *env) return env;
#ifdef CELLGUARD_SHARED_DIR_DEFAULT
  return CELLGUARD_SHARED_DIR_DEFAULT;
#else
  return "../shared";
#endif
}

int WorkcellConfig::sensor_index(std::string_view id) const {
  for (size_t i = 0; i < sensors.size(); ++i)
    if (sensors[i].id == id) return int(i);
  return -1;
}

int WorkcellConfig::robot_index(std::string_view id) const {
  for (size_t i = 0; i < robots.size(); ++i)
    if (robots[i].id == id) return int(i);
  return -1;
}

namespace {

// A number in [lo, hi] (unit after each bound); outside, the message says why the range is
// what it is: these values size the protective separation, and a silent units slip would
// shrink it.
double bounded(const YamlValue& v, double lo, double hi, std::string_view unit, std::string_view why) {
  const double x = v.number();
  if (!(x >= lo && x <= hi))
    v.fail(fmt::format("expected {:g} to {:g} {} ({}), got {}", lo, hi, unit, why, v.describe()));
  return x;
}

// Timing bounds. The danger horizon (TimingConfig::danger_horizon_s) is
//   sensor_period_s (age of the data a cycle acts on) + processing_latency_s (cycle time to
//   the command taking effect, run.cpp) + robot_stop_time_s,
// and the safety radius is max_speed_m_s times it; each bound below keeps one of those
// terms honest.
constexpr double kMinPeriod_s = 0.001;  // 1 kHz, the highest frame_rate_hz a sensor may have
constexpr double kMaxPeriod_s = 1.0;    // a person at 1.6 m/s walks 1.6 m between two looks
constexpr double kMaxDeadline_s = 1.0;

// Relations between timing values, checked after all are read; the message goes to the key
// that was written (the first of the pair if both were, the other one if only it was).
void check_timing_relations(const TimingConfig& t, const YamlValue& timing, const std::optional<YamlValue>& period,
                            const std::optional<YamlValue>& latency, const std::optional<YamlValue>& sync,
                            const std::optional<YamlValue>& deadline) {
  const auto blame = [&](const std::optional<YamlValue>& a, const std::optional<YamlValue>& b) {
    return a ? *a : b ? *b : timing;
  };
  // frame_check.cpp fuses frames up to sync_window_s old (and robot states too): the horizon
  // covers only one sensor period of that age, so an older frame would leave the person's
  // motion since its capture outside the safety zone.
  if (t.sync_window_s > t.sensor_period_s)
    blame(sync, period).fail(fmt::format(
        "expected sync_window_s ({}) <= sensor_period_s ({}): the danger horizon counts one sensor period as the age "
        "of the data a cycle acts on, so frames older than that must not be fused",
        t.sync_window_s, t.sensor_period_s));
  // The horizon takes processing_latency_s as the time from cycle time to the command; a
  // cycle only becomes an overrun fault once it passes cycle_deadline_s, so a deadline
  // beyond the latency would let a slow cycle act later than the zones assumed.
  if (t.cycle_deadline_s > t.processing_latency_s)
    blame(deadline, latency).fail(fmt::format(
        "expected cycle_deadline_s ({}) <= processing_latency_s ({}): the danger horizon counts processing_latency_s "
        "as the longest a cycle may take, and a cycle is only a fault once it passes the deadline",
        t.cycle_deadline_s, t.processing_latency_s));
}

void read_timing(YamlValue v, TimingConfig& t) {
  MapReader m(v);
  auto period = m.optional("sensor_period_s");
  if (period)
    t.sensor_period_s = bounded(*period, kMinPeriod_s, kMaxPeriod_s, "s",
                                "the safety cycle: no faster than the fastest sensor (1 kHz), and in a cycle of more "
                                "than 1 s a person walks 1.6 m unobserved, so larger values are a units slip");
  auto latency = m.optional("processing_latency_s");
  if (latency) t.processing_latency_s = latency->non_negative();
  if (auto x = m.optional("robot_stop_time_s")) {
    t.robot_stop_time_s = x->number();
    if (!(t.robot_stop_time_s > 0))
      x->fail(fmt::format("expected a stopping time > 0 s (the robot's measured time from HALT to standstill; no "
                          "robot stops instantly, and 0 drops the stopping term from the danger zone), got {}",
                          x->describe()));
  }
  auto sync = m.optional("sync_window_s");
  if (sync) t.sync_window_s = sync->positive();
  auto deadline = m.optional("cycle_deadline_s");
  if (deadline) {
    t.cycle_deadline_s = deadline->positive();
    if (t.cycle_deadline_s > kMaxDeadline_s)
      deadline->fail(fmt::format("expected at most {:g} s (a cycle may take this long before it is an overrun "
                                 "fault; seconds are a typo), got {}", kMaxDeadline_s, deadline->describe()));
  }
  if (auto x = m.optional("warning_extra_s")) t.warning_extra_s = x->non_negative();
  m.finish();
  check_timing_relations(t, v, period, latency, sync, deadline);
}

void read_people(YamlValue v, PeopleConfig& p) {
  MapReader m(v);
  // Below 1 m/s or above 5 m/s is a units slip (1.6 m/s is 5.76 km/h); a low value shrinks
  // the safety zone to nothing.
  if (auto x = m.optional("max_speed_m_s"))
    p.max_speed_m_s = bounded(*x, 1.0, 5.0, "m/s",
                              "a human approach speed; ISO 13855 uses 1.6 m/s walking and 2.0 m/s reaching, other "
                              "values are a units slip");
  if (auto x = m.optional("min_blob_voxels")) p.min_blob_voxels = x->integer_at_least(1);
  if (auto x = m.optional("connectivity")) p.connectivity = std::stoi(x->one_of({"6", "18", "26"}));
  if (auto x = m.optional("intrusion_allowance_m")) p.intrusion_allowance_m = x->non_negative();
  if (auto x = m.optional("measurement_uncertainty_m")) p.measurement_uncertainty_m = x->non_negative();
  if (auto x = m.optional("track_gate_m")) p.track_gate_m = x->positive();
  if (auto x = m.optional("foot_height_m")) p.foot_height_m = x->positive();
  if (auto x = m.optional("floor_clearance_m")) p.floor_clearance_m = x->non_negative();
  if (p.floor_clearance_m >= p.foot_height_m)
    m.value().fail(fmt::format("expected floor_clearance_m ({}) below foot_height_m ({})", p.floor_clearance_m,
                               p.foot_height_m));
  if (auto x = m.optional("max_reach_m")) p.max_reach_m = x->positive();
  if (auto x = m.optional("max_body_path_m")) p.max_body_path_m = x->positive();
  if (auto x = m.optional("min_leg_diameter_m")) p.min_leg_diameter_m = x->non_negative();
  m.finish();
}

void read_safety(YamlValue v, SafetyConfig& s) {
  MapReader m(v);
  if (auto x = m.optional("slow_speed_factor")) s.slow_speed_factor = x->number_in(0.0, 1.0);
  if (auto x = m.optional("resume_hold_s")) s.resume_hold_s = x->non_negative();
  if (auto x = m.optional("robot_margin_m")) s.robot_margin_m = x->non_negative();
  m.finish();
}

void read_fusion(YamlValue v, FusionConfig& f) {
  MapReader m(v);
  if (auto x = m.optional("log_odds_occupied")) f.log_odds_occupied = x->positive();
  if (auto x = m.optional("log_odds_free")) {
    f.log_odds_free = x->number();
    if (!(f.log_odds_free < 0)) x->fail_expected("a number < 0");
  }
  if (auto x = m.optional("clamp_min")) {
    f.clamp_min = x->number();
    if (!(f.clamp_min < 0)) x->fail_expected("a number < 0");
  }
  if (auto x = m.optional("clamp_max")) f.clamp_max = x->positive();
  auto occ = m.optional("occupied_threshold");
  if (occ) f.occupied_threshold = occ->positive();
  if (auto x = m.optional("free_threshold")) {
    f.free_threshold = x->number();
    if (!(f.free_threshold < 0)) x->fail_expected("a number < 0");
  }
  if (auto x = m.optional("band_min_m")) f.band_min_m = x->non_negative();
  if (auto x = m.optional("integrator"))
    f.integrator = x->one_of({"projective", "raycast"}) == "projective" ? Integrator::projective : Integrator::raycast;
  if (auto x = m.optional("mixed_pixel_filter")) f.mixed_pixel_filter = x->boolean();
  if (auto x = m.optional("free_min_return_share")) {
    f.free_min_return_share = x->number();
    if (!(f.free_min_return_share > 0.0 && f.free_min_return_share <= 1.0)) x->fail_expected("a number in (0, 1]");
  }
  m.finish();
  if (f.occupied_threshold > f.clamp_max * 4)
    (occ ? *occ : m.value()).fail(fmt::format("expected occupied_threshold reachable by fused evidence, got {}", f.occupied_threshold));
}

void read_background(YamlValue v, BackgroundConfig& b) {
  MapReader m(v);
  if (auto x = m.optional("learn_frames")) b.learn_frames = x->integer_at_least(1);
  if (auto x = m.optional("occupied_fraction")) {
    b.occupied_fraction = x->number();
    if (!(b.occupied_fraction > 0.0 && b.occupied_fraction <= 1.0)) x->fail_expected("a number in (0, 1]");
  }
  if (auto x = m.optional("robot_exclusion_margin_m")) b.robot_exclusion_margin_m = x->non_negative();
  if (auto x = m.optional("allow_absorb")) b.allow_absorb = x->boolean();
  if (auto x = m.optional("absorb_after_s")) b.absorb_after_s = x->positive();
  m.finish();
}

// Plausibility bounds: anything outside is a typo or a units mistake, and some of it would
// overflow the projection maths or the per-pixel buffers.
constexpr int kMaxImageSide_px = 16384;
constexpr double kMaxSensorRange_m = 100.0;

// A focal length (pixels) that gives a field of view between 1 and 179 degrees.
double focal_length(const YamlValue& v, int side_px) {
  const double lo = 0.5 * side_px / std::tan(0.5 * 179.0 * std::numbers::pi / 180.0);
  const double hi = 0.5 * side_px / std::tan(0.5 * 1.0 * std::numbers::pi / 180.0);
  const double f = v.positive();
  if (f < lo || f > hi)
    v.fail(fmt::format("expected a focal length in [{:.4g}, {:.4g}] px (a field of view of 1 to 179 degrees "
                       "across {} px), got {}", lo, hi, side_px, v.describe()));
  return f;
}

// The principal point lies on the image or near it.
double principal_point(const YamlValue& v, int side_px) {
  return v.number_in(-double(side_px), 2.0 * double(side_px));
}

// The lens model must map the whole image one-to-one onto finite rays (lens::lens_problem):
// otherwise the pixel rays hold NaN or cross, which crashes the ray caster (QA F2) or puts
// depth at the wrong place.
void check_lens(const YamlValue& v, const SensorConfig& s) {
  if (auto problem = lens::lens_problem(s.intrinsics, s.width_px, s.height_px)) {
    const auto& d = s.intrinsics.distortion;
    v.fail(fmt::format("expected a distortion [k1, k2, p1, p2, k3] that maps the {} x {} px image one-to-one onto "
                       "rays, got [{}, {}, {}, {}, {}] ({})",
                       s.width_px, s.height_px, d[0], d[1], d[2], d[3], d[4], *problem));
  }
}

SensorConfig read_sensor(YamlValue v) {
  MapReader m(v);
  SensorConfig s;
  s.id = m.required("id").string();
  s.modality = m.required("modality").one_of({"range", "stereo"}) == "range" ? Modality::range : Modality::stereo;
  {
    MapReader r(m.required("resolution"));
    s.width_px = r.required("width_px").integer_in(1, kMaxImageSide_px);
    s.height_px = r.required("height_px").integer_in(1, kMaxImageSide_px);
    r.finish();
  }
  {
    MapReader in(m.required("intrinsics"));
    s.intrinsics.fx = focal_length(in.required("fx"), s.width_px);
    s.intrinsics.fy = focal_length(in.required("fy"), s.height_px);
    s.intrinsics.cx = principal_point(in.required("cx"), s.width_px);
    s.intrinsics.cy = principal_point(in.required("cy"), s.height_px);
    if (auto d = in.optional("distortion")) {
      const auto k = d->numbers(5);
      std::copy(k.begin(), k.end(), s.intrinsics.distortion.begin());
      check_lens(*d, s);
    }
    in.finish();
  }
  s.T_world_sensor = m.required("T_world_sensor").pose();
  if (auto x = m.optional("frame_rate_hz")) s.frame_rate_hz = x->number_in(0.1, 1000.0);
  const double period_s = 1.0 / s.frame_rate_hz;
  // A phase is an offset within the frame period, an exposure fits in one period: larger
  // values are typos (a sensor whose first frame comes in a year never delivers one).
  if (auto x = m.optional("phase_s")) s.phase_s = x->number_in(0.0, period_s);
  if (auto rm = m.optional("range_m")) {
    MapReader r(*rm);
    auto lo = r.required("min");
    s.min_range_m = lo.non_negative();
    auto hi = r.required("max");
    s.max_range_m = hi.number_in(1e-3, kMaxSensorRange_m);
    r.finish();
    if (s.max_range_m <= s.min_range_m)
      hi.fail(fmt::format("expected a number > range_m.min ({}), got {}", s.min_range_m, s.max_range_m));
  }
  auto range = m.optional("range");
  auto stereo = m.optional("stereo");
  if (s.modality == Modality::range && stereo) stereo->fail("stereo parameters given for a range sensor");
  if (s.modality == Modality::stereo && range) range->fail("range parameters given for a stereo sensor");
  if (range) {
    MapReader r(*range);
    if (auto x = r.optional("noise_sigma_at_1m_m")) s.range.noise_sigma_at_1m_m = x->positive();
    if (auto x = r.optional("noise_growth_per_m")) s.range.noise_growth_per_m = x->non_negative();
    if (auto x = r.optional("exposure_s")) s.range.exposure_s = x->number_in(1e-6, period_s);
    if (auto x = r.optional("min_ir_return")) s.range.min_ir_return = x->number_in(0.0, 1.0);
    r.finish();
  }
  if (stereo) {
    MapReader r(*stereo);
    if (auto x = r.optional("baseline_m")) s.stereo.baseline_m = x->positive();
    if (auto x = r.optional("disparity_sigma_px")) s.stereo.disparity_sigma_px = x->positive();
    if (auto x = r.optional("exposure_s")) s.stereo.exposure_s = x->number_in(1e-6, period_s);
    if (auto x = r.optional("min_texture")) s.stereo.min_texture = x->number_in(0.0, 1.0);
    if (auto x = r.optional("projector_range_m")) s.stereo.projector_range_m = x->non_negative();
    r.finish();
  }
  m.finish();
  return s;
}

ToolConfig read_tool(YamlValue v, const std::filesystem::path& base_dir) {
  MapReader m(v);
  ToolConfig t;
  t.id = m.required("id").string();
  t.link = m.required("link").string();
  auto mesh = m.optional("mesh");
  auto box = m.optional("box_size_m");
  if (mesh && box) box->fail("give either mesh or box_size_m, not both");
  if (!mesh && !box) m.fail_missing_one_of({"mesh", "box_size_m"});
  if (mesh) {
    t.mesh = mesh->path_value(base_dir);
    if (!std::filesystem::exists(t.mesh)) mesh->fail(fmt::format("file not found: {}", t.mesh.string()));
  }
  if (box) {
    const Vec3d b = box->vec3();
    if (!(b.array() > 0).all()) box->fail_expected("three sizes > 0");
    t.box_size_m = b;
  }
  if (auto x = m.optional("mesh_scale")) t.mesh_scale = x->positive();
  if (auto x = m.optional("T_link_tool")) t.T_link_tool = x->pose();
  m.finish();
  return t;
}

RobotConfig read_robot(YamlValue v, const std::filesystem::path& base_dir) {
  MapReader m(v);
  RobotConfig r;
  r.id = m.required("id").string();
  auto urdf = m.required("urdf");
  r.urdf = urdf.path_value(base_dir);
  if (!std::filesystem::exists(r.urdf)) urdf.fail(fmt::format("file not found: {}", r.urdf.string()));
  if (auto x = m.optional("T_world_base")) r.T_world_base = x->pose();
  auto acc = m.required("max_accel_rad_s2");
  if (acc.is_sequence()) {
    for (const auto& item : acc.items()) r.max_accel_rad_s2.push_back(item.positive());
    if (r.max_accel_rad_s2.empty()) acc.fail_expected("a number > 0 or a list of them");
  } else {
    r.max_accel_rad_s2.push_back(acc.positive());
  }
  if (auto x = m.optional("geometry"))
    r.geometry = x->one_of({"collision", "visual"}) == "collision" ? GeometrySource::collision : GeometrySource::visual;
  if (auto tools = m.optional("tools"))
    for (const auto& t : tools->items()) r.tools.push_back(read_tool(t, base_dir));
  m.finish();
  return r;
}

FixtureConfig read_fixture(YamlValue v, const Vec3d& lo, const Vec3d& hi) {
  MapReader m(v);
  FixtureConfig f;
  f.id = m.required("id").string();
  auto shape = m.optional("shape");
  if (shape) shape->one_of({"box"});
  auto size = m.required("size_m");
  f.size_m = size.vec3();
  if (!(f.size_m.array() > 0).all() || !(f.size_m.array() <= kMaxCoordinate_m).all())
    size.fail(fmt::format("expected three sizes > 0 and <= {} m, got [{}, {}, {}]", kMaxCoordinate_m, f.size_m.x(),
                          f.size_m.y(), f.size_m.z()));
  auto at = m.required("at_m");
  f.at_m = at.position();
  if (auto x = m.optional("yaw_deg")) f.yaw_rad = x->number_in(-360.0, 360.0) * std::numbers::pi / 180.0;
  m.finish();
  // A fixture wholly outside the monitored volume is a typo (it would seal nothing).
  const Aabb b = fixture_bounds_m(f);
  if ((b.min_m.array() >= hi.array()).any() || (b.max_m.array() <= lo.array()).any())
    at.fail("expected a fixture that overlaps the monitored volume (bounds_m), got one wholly outside it");
  return f;
}

AccessFace read_face(const YamlValue& v) {
  const std::string s = v.one_of({"x_min", "x_max", "y_min", "y_max", "z_max"});
  if (s == "x_min") return AccessFace::x_min;
  if (s == "x_max") return AccessFace::x_max;
  if (s == "y_min") return AccessFace::y_min;
  if (s == "y_max") return AccessFace::y_max;
  return AccessFace::z_max;
}

// What is wrong with a voxel size (> 0) for these bounds, or nothing: larger than the cell,
// or a grid of more than 200 million voxels. Shared by the config and --voxel-size.
std::optional<std::string> voxel_size_problem(const Vec3d& lo, const Vec3d& hi, double voxel) {
  const double extent = (hi - lo).minCoeff();
  if (voxel > extent)
    return fmt::format("expected a voxel size no larger than the smallest bounds extent ({} m), got {}", extent, voxel);
  const Vec3d n = ((hi - lo) / voxel).array().ceil();
  if (n.prod() > 2.0e8)
    return fmt::format("expected at most 200 million voxels, got {:.0f} (grid {:.0f} x {:.0f} x {:.0f})", n.prod(),
                       n.x(), n.y(), n.z());
  return std::nullopt;
}

}  // namespace

WorkcellConfig load_workcell_text(std::string_view yaml_text, std::string_view source_name,
                                  const std::filesystem::path& base_dir) {
  const YamlValue root = parse_yaml(yaml_text, source_name);
  MapReader m(root);
  WorkcellConfig c;
  c.source_name = std::string(source_name);
  c.content_hash = fnv1a64(yaml_text);
  c.source_text = std::string(yaml_text);
  c.base_dir = base_dir;
  auto version = m.required("version");
  c.version = version.integer();
  if (c.version != 1) version.fail_expected("1 (the only supported version)");
  if (auto n = m.optional("name")) c.name = n->string();
  {
    auto bounds = m.required("bounds_m");
    MapReader b(bounds);
    c.bounds_min_m = b.required("min").position();
    auto hi = b.required("max");
    c.bounds_max_m = hi.position();
    b.finish();
    for (int a = 0; a < 3; ++a)
      if (!(c.bounds_max_m[a] > c.bounds_min_m[a]))
        hi.fail(fmt::format("expected max > min on every axis, got {} {} <= min {}", "xyz"[a],
                            c.bounds_max_m[a], c.bounds_min_m[a]));
  }
  auto voxel = m.required("voxel_size_m");
  c.voxel_size_m = voxel.positive();
  if (auto problem = voxel_size_problem(c.bounds_min_m, c.bounds_max_m, c.voxel_size_m)) voxel.fail(*problem);
  if (auto x = m.optional("timing")) read_timing(*x, c.timing);
  if (auto x = m.optional("people")) read_people(*x, c.people);
  if (auto x = m.optional("safety")) read_safety(*x, c.safety);
  if (auto x = m.optional("fusion")) read_fusion(*x, c.fusion);
  if (auto x = m.optional("background")) read_background(*x, c.background);
  if (auto x = m.optional("access_faces")) {
    c.access_faces.clear();
    for (const auto& f : x->items()) c.access_faces.push_back(read_face(f));
  }
  {
    auto sensors = m.required("sensors");
    std::set<std::string> ids;
    for (const auto& s : sensors.items()) {
      c.sensors.push_back(read_sensor(s));
      if (!ids.insert(c.sensors.back().id).second)
        s.fail(fmt::format("duplicate sensor id '{}'", c.sensors.back().id));
    }
    if (c.sensors.empty()) sensors.fail_expected("at least one sensor");
  }
  if (auto robots = m.optional("robots")) {
    std::set<std::string> ids;
    for (const auto& r : robots->items()) {
      c.robots.push_back(read_robot(r, base_dir));
      if (!ids.insert(c.robots.back().id).second)
        r.fail(fmt::format("duplicate robot id '{}'", c.robots.back().id));
    }
  }
  if (auto fixtures = m.optional("fixtures")) {
    std::set<std::string> ids;
    for (const auto& f : fixtures->items()) {
      c.fixtures.push_back(read_fixture(f, c.bounds_min_m, c.bounds_max_m));
      if (!ids.insert(c.fixtures.back().id).second)
        f.fail(fmt::format("duplicate fixture id '{}'", c.fixtures.back().id));
    }
  }
  m.finish();
  return c;
}

WorkcellConfig load_workcell_file(const std::filesystem::path& file) {
  return load_workcell_text(read_config_file(file), file.filename().string(), std::filesystem::absolute(file).parent_path());
}

namespace {

WorkcellConfig load_embedded_workcell(std::string_view file) {
  return load_workcell_text(embedded_file(file), fmt::format("{} (embedded)", file), std::filesystem::current_path());
}

}  // namespace

std::string_view default_workcell_yaml() { return embedded_file("default_workcell.yaml"); }
WorkcellConfig default_workcell() { return load_embedded_workcell("default_workcell.yaml"); }
std::string_view testbed_workcell_yaml() { return embedded_file("testbed_workcell.yaml"); }
WorkcellConfig testbed_workcell() { return load_embedded_workcell("testbed_workcell.yaml"); }

Aabb fixture_bounds_m(const FixtureConfig& f) {
  // Any yaw: the footprint lies within the circle through the box's corners.
  const double r = 0.5 * std::hypot(f.size_m.x(), f.size_m.y());
  return {Vec3d(f.at_m.x() - r, f.at_m.y() - r, f.at_m.z()), Vec3d(f.at_m.x() + r, f.at_m.y() + r, f.at_m.z() + f.size_m.z())};
}

void set_voxel_size(WorkcellConfig& cfg, double voxel_size_m) {
  if (!(voxel_size_m > 0) || !std::isfinite(voxel_size_m))
    throw ConfigError(fmt::format("--voxel-size: expected a number > 0, got {}", voxel_size_m));
  if (auto problem = voxel_size_problem(cfg.bounds_min_m, cfg.bounds_max_m, voxel_size_m))
    throw ConfigError("--voxel-size: " + *problem);
  cfg.voxel_size_m = voxel_size_m;
  cfg.content_hash = fnv1a64(fmt::format("voxel_size_m={}", voxel_size_m), cfg.content_hash);
}

std::string_view embedded_file(std::string_view name) {
  for (const auto& f : embedded_files())
    if (f.name == name) return f.content;
  throw std::out_of_range(fmt::format("no embedded file '{}'", name));
}

}  // namespace cellguard
