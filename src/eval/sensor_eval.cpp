#include "eval/sensor_eval.hpp"

#include <fmt/format.h>

#include <cmath>
#include <random>

#include "core/config_error.hpp"
#include "io/colormap.hpp"
#include "sim/simulator.hpp"

namespace cellguard::eval {

namespace {

constexpr double kSensorHeight_m = 1.2;
constexpr double kLookAtHeight_m = 0.9;
constexpr double kWrongTolerance_m = 0.10;
constexpr double kWalkSpeed_m_s = 1.2;
constexpr double kRunSpeed_m_s = 2.5;

const std::vector<sim::Action>& paper_actions() {
  static const std::vector<sim::Action> a = {sim::Action::crouch, sim::Action::jumping_jacks, sim::Action::bend,
                                             sim::Action::walk,   sim::Action::run,           sim::Action::reach,
                                             sim::Action::lie_down};
  return a;
}
const std::vector<std::string>& paper_clothing() {
  static const std::vector<std::string> c = {"camouflage", "navy_uniform", "all_black"};
  return c;
}

bool moving(sim::Action a) { return a == sim::Action::walk || a == sim::Action::run; }

// The person's script for a case, and the time window in which frames are taken.
struct CaseScript {
  sim::PersonScript script;
  double t0_s = 0, t1_s = 0;
};

CaseScript case_script(const SensorCase& c, double distance_m) {
  CaseScript cs;
  sim::PersonScript& p = cs.script;
  p.id = "subject";
  p.clothing = sim::clothing_preset(c.clothing);
  p.height_m = 1.75;
  const double towards_sensor = -M_PI / 2;  // the sensor sits at the origin looking along +y
  sim::ScriptSegment seg;
  seg.action = c.action;
  if (moving(c.action)) {
    // Walking / running towards the sensor or across its view through the bench point.
    const double half = 0.9;
    const Vec2d a = c.facing ? Vec2d(0, distance_m + half) : Vec2d(-half, distance_m);
    const Vec2d b = c.facing ? Vec2d(0, distance_m - half) : Vec2d(half, distance_m);
    p.start_m = a;
    p.start_yaw_rad = std::atan2(b.y() - a.y(), b.x() - a.x());
    seg.path_m = {b};
    seg.speed_m_s = c.action == sim::Action::run ? kRunSpeed_m_s : kWalkSpeed_m_s;
    seg.facing = sim::FacingMode::path;
    const double travel_s = 2 * half / seg.speed_m_s;
    cs.t0_s = 0.2 * travel_s;  // the middle 60 % of the pass: whole body in view, gait settled
    cs.t1_s = 0.8 * travel_s;
  } else {
    p.start_m = Vec2d(0, distance_m);
    p.start_yaw_rad = c.facing ? towards_sensor : 0.0;
    seg.duration_s = 30.0;
    seg.facing = sim::FacingMode::fixed;
    seg.facing_yaw_rad = p.start_yaw_rad;
    cs.t0_s = 0.5;  // past the transition into the pose, several periods of periodic actions
    cs.t1_s = 4.5;
  }
  p.segments = {seg};
  return cs;
}

Image<Rgb8> overlay(const DepthFrame& frame, const Image<sim::Label>& labels) {
  const int w = labels.width(), h = labels.height();
  Image<Rgb8> img(w, h);
  const bool has_intensity = frame.intensity.width() == w && frame.intensity.height() == h;
  int u0 = w, v0 = h, u1 = -1, v1 = -1;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const uint8_t g = has_intensity ? frame.intensity.at(u, v) : 128;
      Rgb8 c{g, g, g};
      if (sim::is_person(labels.at(u, v))) {
        u0 = std::min(u0, u), v0 = std::min(v0, v), u1 = std::max(u1, u), v1 = std::max(v1, v);
        const float d = frame.depth_m.at(u, v);
        if (!(std::isfinite(d) && d > 0)) c = Rgb8{230, 20, 20};
      }
      img.at(u, v) = c;
    }
  if (u1 < 0) return img;
  // Crop to the person with a margin, then enlarge small (range camera) crops.
  const int m = 6;
  u0 = std::max(0, u0 - m), v0 = std::max(0, v0 - m), u1 = std::min(w - 1, u1 + m), v1 = std::min(h - 1, v1 + m);
  Image<Rgb8> crop(u1 - u0 + 1, v1 - v0 + 1);
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u) crop.at(u - u0, v - v0) = img.at(u, v);
  const int factor = std::max(1, 300 / crop.height());
  return factor > 1 ? io::upscale_nearest(crop, factor) : crop;
}

}  // namespace

const std::vector<std::string>& HoleStats::bin_names() {
  static const std::vector<std::string> n = {"1", "2-3", "4-10", "11-30", "31-100", "101-300", ">300"};
  return n;
}

void HoleStats::add(const MissedPixels& frame) {
  for (const Hole& h : frame.holes) {
    ++holes;
    missed_pixels += h.pixels;
    touching += h.touches_perimeter;
    beyond_5px += h.distance_px > 5;
    beyond_15px += h.distance_px > 15;
    over_third_body += 3 * int64_t(h.pixels) > frame.person;
    const int p = h.pixels;
    const int bin = p <= 1 ? 0 : p <= 3 ? 1 : p <= 10 ? 2 : p <= 30 ? 3 : p <= 100 ? 4 : p <= 300 ? 5 : 6;
    ++size_bins[size_t(bin)];
  }
}

HoleStats SensorEvalResult::holes(Modality m) const {
  HoleStats s;
  for (const auto& f : frames)
    if (cases[size_t(f.case_index)].modality == m) s.add(f.pixels);
  return s;
}

WorkcellConfig sensor_bench_workcell(double distance_m) {
  const WorkcellConfig def = testbed_workcell();
  WorkcellConfig wc = def;
  wc.name = "sensor-bench";
  wc.robots.clear();
  wc.sensors.clear();
  for (Modality m : {Modality::range, Modality::stereo})
    for (const SensorConfig& s : def.sensors)
      if (s.modality == m) {
        SensorConfig b = s;
        b.T_world_sensor = look_at(Vec3d(0, 0, kSensorHeight_m), Vec3d(0, distance_m, kLookAtHeight_m));
        b.phase_s = 0;
        wc.sensors.push_back(b);
        break;
      }
  if (wc.sensors.size() != 2)
    throw ConfigError("testbed workcell: the sensor evaluation needs one range and one stereo camera");
  wc.bounds_min_m = Vec3d(-2.5, -0.5, 0.0);
  wc.bounds_max_m = Vec3d(2.5, distance_m + 2.0, 2.4);
  return wc;
}

SensorEvalResult run_sensor_eval(const SensorEvalOptions& o) {
  SensorEvalResult r;
  r.repetitions = o.repetitions > 0 ? o.repetitions : o.quick ? 2 : 12;
  r.distance_m = o.distance_m;
  const WorkcellConfig wc = sensor_bench_workcell(o.distance_m);
  const std::vector<sim::Action>& actions = o.actions.empty() ? paper_actions() : o.actions;
  const std::vector<std::string>& clothing = o.clothing.empty() ? paper_clothing() : o.clothing;
  const sim::Action overlay_action =
      std::find(actions.begin(), actions.end(), sim::Action::jumping_jacks) != actions.end()
          ? sim::Action::jumping_jacks
          : actions.front();
  std::mt19937_64 rng(o.seed * 0x9e3779b97f4a7c15ull + 17);
  MissedPixelBuffers buffers;
  DepthFrame frame;
  sim::FrameTruth truth;
  uint64_t sequence = 0;
  for (const std::string& cloth : clothing)
    for (sim::Action action : actions)
      for (int orient = 0; orient < (o.both_orientations ? 2 : 1); ++orient) {
        SensorCase c;
        c.clothing = cloth;
        c.action = action;
        c.facing = orient == 0;
        const CaseScript cs = case_script(c, o.distance_m);
        sim::Scenario sc = sim::empty_scenario(wc, o.seed);
        sc.name = "sensor-bench";
        sc.duration_s = cs.t1_s + 1.0;
        sc.environment.frame = false;
        sc.people = {cs.script};
        sim::SimulatorOptions so;
        so.ground_truth = false;
        sim::Simulator simulator(std::move(sc), so);
        for (int sensor = 0; sensor < int(wc.sensors.size()); ++sensor) {
          c.modality = wc.sensors[size_t(sensor)].modality;
          const int case_index = int(r.cases.size());
          r.cases.push_back(c);
          for (int rep = 0; rep < r.repetitions; ++rep) {
            // Stratified random times: one in each of `repetitions` equal slices of the window.
            const double u = std::uniform_real_distribution<double>(0, 1)(rng);
            const double t = cs.t0_s + (cs.t1_s - cs.t0_s) * (rep + u) / r.repetitions;
            simulator.render_frame(sensor, t, ++sequence, frame, &truth);
            SensorFrameResult fr;
            fr.case_index = case_index;
            fr.repetition = rep;
            fr.time_s = t;
            analyze_missed_pixels(truth.label, frame.depth_m, truth.depth_m, kWrongTolerance_m, buffers, fr.pixels);
            r.frames.push_back(std::move(fr));
            const bool want_overlay =
                rep == 0 && c.facing && action == overlay_action &&
                (c.modality == Modality::stereo ? (cloth == clothing.front() || cloth == clothing.back())
                                                : cloth == clothing.front());
            if (want_overlay)
              r.overlays.push_back({fmt::format("fig9_{}_{}_{}", to_string(c.modality), cloth, to_string(action)),
                                    overlay(frame, truth.label)});
          }
        }
      }
  return r;
}

}  // namespace cellguard::eval
