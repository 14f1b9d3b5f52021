#include "eval/trial_scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

namespace cellguard::eval {

namespace {

constexpr double kBodyRadius_m = 0.10, kBodyHeight_m = 1.4;
constexpr double kArmRadius_m = 0.035, kArmLength_m = 0.7;
constexpr double kHumanHalfWidth_m = 0.3;
constexpr double kStartOutside_m = 0.25;  // start this far outside the cell's side face
constexpr double kMoveStart_s = 0.1;
constexpr double kHold_s = 0.7;          // after reaching the stop point: the halt and the robot at rest
constexpr double kMinSpeed_m_s = 0.8;
constexpr double kAboveDesignMax_m_s = 2.0;

const std::array<const char*, 5> kMaterials = {"black_fabric", "khaki", "camouflage", "matte_grey", "white_paint"};
const std::array<const char*, 3> kClothing = {"camouflage", "navy_uniform", "all_black"};
const std::array<sim::Action, 5> kFinalActions = {sim::Action::stand, sim::Action::reach, sim::Action::bend,
                                                  sim::Action::crouch, sim::Action::jumping_jacks};

// Footprint of a (non-rotated) scene object and its top height.
struct Footprint {
  Vec2d lo, hi;
  double top_m = 0;
};

Footprint footprint(const sim::SceneObject& o) {
  const Vec3d t = o.T_world_object.translation();
  Vec2d half = o.shape == sim::ObjectShape::cylinder ? Vec2d(o.radius_m, o.radius_m)
                                                     : Vec2d(0.5 * o.size_m.x(), 0.5 * o.size_m.y());
  const double h = o.shape == sim::ObjectShape::cylinder ? o.height_m : o.size_m.z();
  return {t.head<2>() - half, t.head<2>() + half, t.z() + h};
}

// Does the segment a-b, swept by a disc of radius r, meet a footprint taller than min_top?
bool blocked(const std::vector<Footprint>& obstacles, const Vec2d& a, const Vec2d& b, double r, double min_top) {
  const double len = (b - a).norm();
  const int steps = std::max(1, int(std::ceil(len / 0.02)));
  for (const Footprint& f : obstacles) {
    if (f.top_m <= min_top) continue;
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

}  // namespace

sim::Scenario layout_scenario(const sim::Scenario& def, bool occluded) {
  sim::Scenario s = def;
  s.people.clear();
  s.name = occluded ? "detection-occluded" : "detection-open";
  if (!occluded) {
    std::erase_if(s.objects, [](const sim::SceneObject& o) { return o.id == "crate" || o.id == "screen"; });
  } else {
    s.objects.push_back(box("shelf", Vec3d(0.35, 0.9, 1.8), Vec3d(1.55, 0.0, 0.0), "wood"));
  }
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
  const Vec3d cell_lo = layout.workcell.bounds_min_m, cell_hi = layout.workcell.bounds_max_m;
  for (int attempt = 0; attempt < 500; ++attempt) {
    const double theta = uniform(0, 2 * M_PI);
    const Vec2d dir(std::cos(theta), std::sin(theta)), perp(-dir.y(), dir.x());
    // Distance from the centre to the cell's side along dir, then a bit beyond.
    const double edge = std::min(std::abs(dir.x()) > 1e-9 ? (dir.x() > 0 ? cell_hi.x() : -cell_lo.x()) / std::abs(dir.x()) : 1e9,
                                 std::abs(dir.y()) > 1e-9 ? (dir.y() > 0 ? cell_hi.y() : -cell_lo.y()) / std::abs(dir.y()) : 1e9);
    const double lateral = uniform(-0.35, 0.35);
    double stop_d = 0, radius = 0, min_top = 0;
    switch (object) {
      case TestObject::body: stop_d = uniform(0.45, 0.95), radius = kBodyRadius_m; break;
      case TestObject::arm:
        stop_d = uniform(0.15, 0.6), radius = kArmRadius_m;
        t.height_m = uniform(0.9, 1.4);
        min_top = t.height_m - kArmRadius_m - 0.05;
        break;
      case TestObject::human:
        stop_d = uniform(0.55, 1.0), radius = kHumanHalfWidth_m;
        t.height_m = uniform(1.55, 1.95);
        break;
    }
    t.start_m = dir * (edge + kStartOutside_m) + perp * lateral;
    t.stop_m = dir * stop_d + perp * lateral;
    // The arm's back end trails kArmLength_m behind its tip.
    const Vec2d back_offset = object == TestObject::arm ? Vec2d(dir * kArmLength_m) : Vec2d::Zero();
    if (blocked(obstacles, t.start_m + back_offset, t.stop_m, radius + 0.05, min_top)) continue;
    t.approach_deg = theta * 180.0 / M_PI;
    break;
  }
  switch (object) {
    case TestObject::body:
    case TestObject::arm: t.detail = kMaterials[size_t(rng() % kMaterials.size())]; break;
    case TestObject::human:
      t.detail = fmt::format("{} {}", kClothing[size_t(rng() % kClothing.size())],
                             to_string(kFinalActions[size_t(rng() % kFinalActions.size())]));
      break;
  }
  t.robot_phase_s = uniform(0, 10);
  t.duration_s = kMoveStart_s + (t.stop_m - t.start_m).norm() / t.speed_m_s + kHold_s;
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
    p.start_s = kMoveStart_s;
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
    stay.toward_m = Vec2d::Zero();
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
  track.start_s = kMoveStart_s;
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
