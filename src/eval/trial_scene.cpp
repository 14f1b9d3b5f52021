#include "eval/trial_scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace cellguard::eval {

namespace {

constexpr double kBodyRadius_m = 0.10, kBodyHeight_m = 1.4;
constexpr double kArmRadius_m = 0.035, kArmLength_m = 0.7;
constexpr double kHumanHalfWidth_m = 0.3;
constexpr double kStartOutside_m = 0.25;  // start this far outside the cell's side face
constexpr double kLeadIn_s = 0.5;        // after the start-up hold, before the object sets off
constexpr double kHold_s = 0.7;          // after reaching the stop point: the halt and the robot at rest
constexpr double kStopSpread_rad = 80.0 * M_PI / 180.0;  // stop points around the base, towards the entry
constexpr double kStartSpread_m = 0.6;   // start, along the entry face, from the stop point's line
constexpr double kFaceMargin_m = 0.3;    // starts keep this far from the entry face's ends
constexpr double kCabinetDepth_m = 0.4, kCabinetWidth_m = 0.8, kCabinetHeight_m = 1.8, kCabinetInset_m = 0.0;
constexpr double kMinSpeed_m_s = 0.8;
constexpr double kAboveDesignMax_m_s = 2.0;

const std::array<const char*, 5> kMaterials = {"black_fabric", "khaki", "camouflage", "matte_grey", "white_paint"};
const std::array<const char*, 3> kClothing = {"camouflage", "navy_uniform", "all_black"};
// Lying down tests the floor clearance (people.floor_clearance_m): a body flat on the floor.
const std::array<sim::Action, 6> kFinalActions = {sim::Action::stand,  sim::Action::reach,
                                                  sim::Action::bend,   sim::Action::crouch,
                                                  sim::Action::jumping_jacks, sim::Action::lie_down};

// Footprint of a (non-rotated) scene object and its bottom and top heights.
struct Footprint {
  Vec2d lo, hi;
  double bottom_m = 0, top_m = 0;
};

Footprint footprint(const sim::SceneObject& o) {
  const Vec3d t = o.T_world_object.translation();
  Vec2d half = o.shape == sim::ObjectShape::cylinder ? Vec2d(o.radius_m, o.radius_m)
                                                     : Vec2d(0.5 * o.size_m.x(), 0.5 * o.size_m.y());
  const double h = o.shape == sim::ObjectShape::cylinder ? o.height_m : o.size_m.z();
  return {t.head<2>() - half, t.head<2>() + half, t.z(), t.z() + h};
}

// Does the segment a-b, swept by a disc of radius r, meet an obstacle that reaches into the
// object's heights [min_z, max_z] (a roof above, a low stand below an arm do not)?
bool blocked(const std::vector<Footprint>& obstacles, const Vec2d& a, const Vec2d& b, double r, double min_z,
             double max_z) {
  const double len = (b - a).norm();
  const int steps = std::max(1, int(std::ceil(len / 0.02)));
  for (const Footprint& f : obstacles) {
    if (f.top_m <= min_z || f.bottom_m >= max_z) continue;
    for (int i = 0; i <= steps; ++i) {
      const Vec2d p = a + (b - a) * (double(i) / steps);
      const Vec2d q = p.cwiseMax(f.lo).cwiseMin(f.hi);  // nearest footprint point
      if ((p - q).norm() < r) return true;
    }
  }
  return false;
}

sim::SceneObject box(const std::string& id, const Vec3d& size, const Vec3d& at, const std::string& material) {
  sim::SceneObject o;
  o.id = id;
  o.shape = sim::ObjectShape::box;
  o.size_m = size;
  o.T_world_object.translation() = at;
  o.material = material;
  return o;
}

struct EntryFace {
  int axis = 0;     // 0: x, 1: y
  double sign = 1;  // +1: a max face
};

EntryFace entry_axis(const WorkcellConfig& cfg) {
  const AccessFace f = entry_face(cfg);
  return {f == AccessFace::x_min || f == AccessFace::x_max ? 0 : 1,
          f == AccessFace::x_max || f == AccessFace::y_max ? 1.0 : -1.0};
}

// The workcell with one more declared fixture, re-read from its own YAML text, so that the
// config and the text a recording stores say the same thing.
WorkcellConfig with_fixture(const WorkcellConfig& cfg, const FixtureConfig& f) {
  YAML::Node root = YAML::Load(cfg.source_text);
  YAML::Node node;
  node["id"] = f.id;
  for (int i = 0; i < 3; ++i) node["size_m"].push_back(f.size_m[i]);
  for (int i = 0; i < 3; ++i) node["at_m"].push_back(f.at_m[i]);
  root["fixtures"].push_back(node);
  YAML::Emitter out;
  out << root;
  return load_workcell_text(out.c_str(), cfg.source_name + " (+ " + f.id + ")", cfg.base_dir);
}

}  // namespace

AccessFace entry_face(const WorkcellConfig& cfg) {
  for (AccessFace f : cfg.access_faces)
    if (f != AccessFace::z_max) return f;
  return AccessFace::x_max;
}

sim::Scenario layout_scenario(const sim::Scenario& def, bool occluded) {
  sim::Scenario s = def;
  s.people.clear();
  s.name = occluded ? "detection-occluded" : "detection-open";
  if (!occluded) return s;
  // A tall cabinet flush with the entry face, at one end of it: people who come in beside it
  // are hidden from the sensors behind it. Declared as a fixture, as a deployment would
  // declare it (docs/background.md). (Set 0.35 m in from the face, it left a pocket between
  // itself and the face that no sensor saw, 0.8 m from the danger zone: that held the robot
  // in every trial, rightly, and tested nothing.)
  const EntryFace e = entry_axis(s.workcell);
  const int a = e.axis, b = 1 - a;
  const Vec3d lo = s.workcell.bounds_min_m, hi = s.workcell.bounds_max_m;
  const double face = e.sign > 0 ? hi[a] : lo[a];
  FixtureConfig f;
  f.id = "cabinet";
  f.size_m[a] = kCabinetDepth_m, f.size_m[b] = kCabinetWidth_m, f.size_m.z() = kCabinetHeight_m;
  f.at_m[a] = face - e.sign * (kCabinetInset_m + 0.5 * kCabinetDepth_m);
  f.at_m[b] = lo[b] + 0.5 * kCabinetWidth_m;
  s.workcell = with_fixture(s.workcell, f);
  s.objects.push_back(box(f.id, f.size_m, f.at_m, "wood"));
  return s;
}

TrialSpec sample_trial(const sim::Scenario& layout, TestObject object, int speed_class, bool occluded,
                       double design_speed_m_s, int index, uint64_t seed) {
  TrialSpec t;
  t.index = index;
  t.seed = seed;
  t.object = object;
  t.speed_class = speed_class;
  t.occluded = occluded;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const auto uniform = [&](double a, double b) { return a + (b - a) * u(rng); };
  t.speed_m_s = speed_class == 0 ? uniform(kMinSpeed_m_s, design_speed_m_s)
                                 : uniform(design_speed_m_s, std::max(design_speed_m_s, kAboveDesignMax_m_s));
  std::vector<Footprint> obstacles;
  for (const auto& o : layout.objects) obstacles.push_back(footprint(o));
  const WorkcellConfig& cfg = layout.workcell;
  const Vec2d lo = cfg.bounds_min_m.head<2>(), hi = cfg.bounds_max_m.head<2>();
  const Vec2d base = cfg.robots.empty() ? Vec2d(0.5 * (lo + hi)) : Vec2d(cfg.robots[0].T_world_base.translation().head<2>());
  const EntryFace e = entry_axis(cfg);
  const int a = e.axis, b = 1 - a;
  Vec2d inward = Vec2d::Zero();
  inward[a] = -e.sign;
  const double face = e.sign > 0 ? hi[a] : lo[a];
  bool found = false;
  for (int attempt = 0; attempt < 500; ++attempt) {
    // The stop point lies around the robot base on the entry face's side; the start lies
    // beyond the entry face, at a random place along it.
    const double phi = std::atan2(-inward.y(), -inward.x()) + uniform(-kStopSpread_rad, kStopSpread_rad);
    const Vec2d around(std::cos(phi), std::sin(phi));
    double stop_d = 0, radius = 0, min_z = 0, max_z = 0;
    switch (object) {
      case TestObject::body: stop_d = uniform(0.45, 0.95), radius = kBodyRadius_m, max_z = kBodyHeight_m; break;
      case TestObject::arm:
        stop_d = uniform(0.15, 0.6), radius = kArmRadius_m;
        t.height_m = uniform(0.9, 1.4);
        min_z = t.height_m - kArmRadius_m - 0.05, max_z = t.height_m + kArmRadius_m + 0.05;
        break;
      case TestObject::human:
        stop_d = uniform(0.55, 1.0), radius = kHumanHalfWidth_m;
        t.height_m = uniform(1.55, 1.95);
        max_z = t.height_m + 0.3;  // raised arms
        break;
    }
    t.stop_m = base + around * stop_d;
    t.start_m[a] = face - inward[a] * kStartOutside_m;
    t.start_m[b] = std::clamp(t.stop_m[b] + uniform(-kStartSpread_m, kStartSpread_m), lo[b] + kFaceMargin_m,
                              hi[b] - kFaceMargin_m);
    const Vec2d dir = (t.start_m - t.stop_m).normalized();  // outward, towards where it comes from
    // The arm's back end trails kArmLength_m behind its tip.
    const Vec2d back_offset = object == TestObject::arm ? Vec2d(dir * kArmLength_m) : Vec2d::Zero();
    if (blocked(obstacles, t.start_m + back_offset, t.stop_m, radius + 0.05, min_z, max_z)) continue;
    t.approach_deg = std::atan2(dir.y(), dir.x()) * 180.0 / M_PI;
    found = true;
    break;
  }
  if (!found)
    throw std::runtime_error(fmt::format("eval detection: scenario '{}': no clear path from the entry face to the "
                                         "robot for a {} in 500 draws (trial {}, seed {})",
                                         layout.name, to_string(object), index, seed));
  switch (object) {
    case TestObject::body:
    case TestObject::arm: t.detail = kMaterials[size_t(rng() % kMaterials.size())]; break;
    case TestObject::human:
      t.detail = fmt::format("{} {}", kClothing[size_t(rng() % kClothing.size())],
                             to_string(kFinalActions[size_t(rng() % kFinalActions.size())]));
      break;
  }
  t.robot_phase_s = uniform(0, 10);
  // The object sets off once the robot runs: after background learning, the start-up hold
  // and a margin, so that every trial tests a robot in motion.
  t.move_start_s = cfg.background.learn_frames * cfg.timing.sensor_period_s + cfg.safety.resume_hold_s + kLeadIn_s;
  t.duration_s = t.move_start_s + (t.stop_m - t.start_m).norm() / t.speed_m_s + kHold_s;
  return t;
}

sim::Scenario trial_scenario(const sim::Scenario& layout, const TrialSpec& spec) {
  sim::Scenario s = layout;
  s.name = fmt::format("detection-trial-{}", spec.index);
  s.seed = spec.seed;
  s.duration_s = spec.duration_s;
  for (auto& p : s.programs) p.start_s = -spec.robot_phase_s;
  const Vec2d dir = (spec.stop_m - spec.start_m).normalized();
  if (spec.object == TestObject::human) {
    sim::PersonScript p;
    p.id = "subject";
    const auto space = spec.detail.find(' ');
    p.clothing = sim::clothing_preset(spec.detail.substr(0, space));
    sim::Action final_action = sim::Action::stand;
    sim::parse_action(spec.detail.substr(space + 1), final_action);
    p.height_m = spec.height_m;
    p.start_s = spec.move_start_s;
    p.start_m = spec.start_m;
    p.start_yaw_rad = std::atan2(dir.y(), dir.x());
    sim::ScriptSegment go;
    go.action = spec.speed_m_s > 1.8 ? sim::Action::run : sim::Action::walk;
    go.path_m = {spec.stop_m};
    go.speed_m_s = spec.speed_m_s;
    sim::ScriptSegment stay;
    stay.action = final_action;
    stay.duration_s = 60.0;
    stay.facing = sim::FacingMode::toward;
    stay.toward_m = layout.workcell.robots.empty() ? Vec2d::Zero()
                                                   : Vec2d(layout.workcell.robots[0].T_world_base.translation().head<2>());
    p.segments = {go, stay};
    s.people = {p};
    return s;
  }
  sim::SceneObject o;
  o.id = "test_piece";
  o.shape = sim::ObjectShape::cylinder;
  o.material = spec.detail;
  sim::Track track;
  track.speed_m_s = spec.speed_m_s;
  track.start_s = spec.move_start_s;
  if (spec.object == TestObject::body) {
    o.radius_m = kBodyRadius_m;
    o.height_m = kBodyHeight_m;
    track.path_m = {Vec3d(spec.start_m.x(), spec.start_m.y(), 0), Vec3d(spec.stop_m.x(), spec.stop_m.y(), 0)};
  } else {
    // Lying along the approach: its axis (the cylinder's z) points at the robot; its origin
    // (centre of the bottom face) is the back end, kArmLength_m behind the tip.
    o.radius_m = kArmRadius_m;
    o.height_m = kArmLength_m;
    const Vec3d axis(dir.x(), dir.y(), 0);
    o.T_world_object.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3d::UnitZ(), axis).toRotationMatrix();
    const Vec3d back = -kArmLength_m * axis;
    track.path_m = {Vec3d(spec.start_m.x(), spec.start_m.y(), spec.height_m) + back,
                    Vec3d(spec.stop_m.x(), spec.stop_m.y(), spec.height_m) + back};
  }
  o.T_world_object.translation() = track.path_m.front();
  o.track = track;
  s.objects.push_back(o);
  return s;
}

std::string describe(const TrialSpec& t) {
  return fmt::format(
      "trial {} seed {}: {} ({}) {} layout, {:.2f} m/s from {:.0f} deg, start ({:.2f}, {:.2f}) stop ({:.2f}, {:.2f})"
      "{}, robot phase {:.2f} s, {:.2f} s",
      t.index, t.seed, to_string(t.object), t.detail, t.occluded ? "occluded" : "open", t.speed_m_s, t.approach_deg,
      t.start_m.x(), t.start_m.y(), t.stop_m.x(), t.stop_m.y(),
      t.height_m > 0 ? fmt::format(", height {:.2f} m", t.height_m) : "", t.robot_phase_s, t.duration_s);
}

}  // namespace cellguard::eval
