// The checks on the real UR10e danger and warning zones of the testbed workcell
// (robot/danger_zone.hpp), at rest and moving.
#include <gtest/gtest.h>

#include <array>
#include <map>

#include "robot/danger_zone.hpp"
#include "robot/robot_model.hpp"
#include "safety/collision_check.hpp"
#include "safety/decision.hpp"
#include "scene.hpp"

namespace cellguard::safety {
namespace {

struct Ur10eCell {
  WorkcellConfig cfg = testing::default_cell_without_allowance();  // r = 0.69 m
  RobotModel model = RobotModel::load(cfg.robots.at(0), cfg.grid());
  RobotData data{model};
  // Upper arm horizontal along +x, forearm folded back up: the arm reaches ~0.6 m along +x.
  std::array<double, 6> q{0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0};

  // Danger and warning zones with the base joint turning at `base_speed_rad_s`
  // (computed once per speed: the sweeps are the expensive part of these tests).
  std::map<double, std::pair<BitGrid, BitGrid>> cache;
  const std::pair<BitGrid, BitGrid>& zones(double base_speed_rad_s) {
    auto it = cache.find(base_speed_rad_s);
    if (it != cache.end()) return it->second;
    const std::array<double, 6> qd{base_speed_rad_s, 0, 0, 0, 0, 0};
    std::pair<BitGrid, BitGrid> z{BitGrid(cfg.grid()), BitGrid(cfg.grid())};
    danger_zone(model, cfg.timing, q, qd, data, z.first);
    warning_zone(model, cfg.timing, q, qd, data, z.second);
    return cache.emplace(base_speed_rad_s, std::move(z)).first->second;
  }
};

Ur10eCell& cell() {
  static Ur10eCell c;
  return c;
}

ZoneLevel level_for_person_at(double x_m, double y_m, double base_speed_rad_s, double* separation_m = nullptr) {
  Ur10eCell& c = cell();
  const GridGeometry g = c.cfg.grid();
  const auto& [danger, warning] = c.zones(base_speed_rad_s);
  const CollisionChecker checker(c.cfg);
  testing::Scene s(g);
  s.add_person_box(Vec3d(x_m - 0.2, y_m - 0.15, 0.0), Vec3d(x_m + 0.2, y_m + 0.15, 1.75));
  s.foreground.and_not(danger);
  s.observed &= s.foreground;
  const RobotZones zones{&danger, &warning, {}};
  s.run(checker, std::span<const RobotZones>(&zones, 1));
  EXPECT_EQ(s.components.size(), 1u);
  if (separation_m) *separation_m = s.checks[0].min_danger_separation_m;
  return s.checks[0].level;
}

// With no trajectory known, the zones assume the robot may accelerate from its current
// state at its limits for the whole horizon, so even at rest the UR10e's warning zone
// (0.8 s) spans most of the 4 m cell: a far person is SLOW-level, not clear.
TEST(Ur10eZones, PersonNextToTheArmHaltsAndFarAwayOnlyWarns) {
  double sep = 0;
  EXPECT_EQ(level_for_person_at(0.9, 0.0, 0.0, &sep), ZoneLevel::danger);  // beside the elbow
  EXPECT_EQ(sep, 0.0);
  EXPECT_EQ(level_for_person_at(-1.7, -1.7, 0.0, &sep), ZoneLevel::warning);  // far corner
  EXPECT_GT(sep, 1.5);
}

TEST(Ur10eZones, FasterRobotMeansSmallerSeparationAndStricterLevel) {
  // A person 1.7 m to the side of the base: turning the base sweeps the arm their way.
  // (Two speeds only: each zone pair is a full chain sweep, slow under sanitizers.)
  double sep_rest = 0, sep_fast = 0;
  const ZoneLevel rest = level_for_person_at(0.0, 1.7, 0.0, &sep_rest);
  const ZoneLevel fast = level_for_person_at(0.0, 1.7, 1.5, &sep_fast);
  EXPECT_GT(sep_rest, sep_fast + 0.2);
  EXPECT_EQ(rest, ZoneLevel::warning);  // ~0.92 m from the danger zone, r = 0.69 m
  EXPECT_EQ(fast, ZoneLevel::danger);
}

}  // namespace
}  // namespace cellguard::safety
