#include "safety/collision_check.hpp"

#include <gtest/gtest.h>

#include <random>

#include "safety/safety_zone.hpp"
#include "scene.hpp"

namespace cellguard::safety {
namespace {

using testing::BallRobot;
using testing::Scene;

struct RobotGrids {
  explicit RobotGrids(const GridGeometry& g) : danger(g), warning(g) {}
  BitGrid danger, warning;
  RobotZones zones(double speed_m_s = 0.0) const { return {&danger, &warning, {speed_m_s, -1.0, 0.0}}; }
};

RobotGrids make_robot(const GridGeometry& g, const BallRobot& r, const TimingConfig& t) {
  RobotGrids grids(g);
  testing::add_ball(grids.danger, r.centre_m, r.danger_radius_m(t));
  testing::add_ball(grids.warning, r.centre_m, r.warning_radius_m(t));
  return grids;
}

// A 0.4 × 0.3 × 1.7 m person whose face nearest the robot (at the origin) is at x = d.
void add_person_at(Scene& s, double d_m, bool seen = true) {
  s.add_person_box(Vec3d(d_m, -0.15, 0.0), Vec3d(d_m + 0.4, 0.15, 1.7), seen);
}

TEST(CollisionCheck, StateFollowsDistanceAndRobotSpeed) {
  const WorkcellConfig cfg = testing::default_cell_without_allowance();  // 5 cm, r = 0.69 m
  const GridGeometry g = cfg.grid();
  const CollisionChecker checker(cfg);
  const double r = checker.safety_radius_m();
  const double tol = 0.12;  // voxelisation of ball and box: stay this far from thresholds
  int counts[3] = {0, 0, 0};
  for (double speed : {0.0, 0.5, 1.0, 1.5}) {
    BallRobot robot;
    robot.speed_m_s = speed;
    const RobotGrids grids = make_robot(g, robot, cfg.timing);
    const RobotZones zones = grids.zones(speed);
    const double rd = robot.danger_radius_m(cfg.timing), rw = robot.warning_radius_m(cfg.timing);
    for (double d = 0.3; d < 1.95; d += 0.05) {
      const double sep = d - rd, sep_w = d - rw;  // true gaps to the zone surfaces
      ZoneLevel expected;
      if (sep < r - tol) expected = ZoneLevel::danger;
      else if (sep > r + tol && sep_w < r - tol) expected = ZoneLevel::warning;
      else if (sep_w > r + tol) expected = ZoneLevel::clear;
      else continue;
      Scene s(g);
      add_person_at(s, d);
      s.run(checker, std::span<const RobotZones>(&zones, 1));
      ASSERT_EQ(s.components.size(), 1u);
      const RobotCheck& c = s.checks[0];
      SCOPED_TRACE(::testing::Message() << "speed " << speed << " person at " << d);
      EXPECT_EQ(c.level, expected);
      ASSERT_EQ(c.contacts.size(), 1u);
      EXPECT_NEAR(c.contacts[0].danger_separation_m, std::max(sep, 0.0), tol);
      EXPECT_EQ(c.nearest, 0);
      EXPECT_DOUBLE_EQ(c.min_danger_separation_m, c.contacts[0].danger_separation_m);
      EXPECT_NEAR(c.contacts[0].margin_m, c.contacts[0].danger_separation_m - r, 1e-12);
      ++counts[int(expected)];
    }
  }
  // Every state was exercised several times.
  EXPECT_GE(counts[0], 5);
  EXPECT_GE(counts[1], 5);
  EXPECT_GE(counts[2], 5);
}

TEST(CollisionCheck, OnlyTheNearerOfTwoRobotsIsAffected) {
  const WorkcellConfig cfg = testing::default_cell_without_allowance();
  const GridGeometry g = cfg.grid();
  const CollisionChecker checker(cfg);
  BallRobot a, b;
  a.centre_m = {-1.2, 0.0, 1.0};
  b.centre_m = {1.2, 0.0, 1.0};
  a.speed_m_s = b.speed_m_s = 0.5;
  const RobotGrids ga = make_robot(g, a, cfg.timing), gb = make_robot(g, b, cfg.timing);
  const RobotZones zones[] = {ga.zones(), gb.zones()};
  Scene s(g);
  s.add_person_box(Vec3d(0.5, -0.15, 0.0), Vec3d(0.8, 0.15, 1.7));  // 0.4 m from b's zone
  s.run(checker, zones);
  ASSERT_EQ(s.checks.size(), 2u);
  EXPECT_EQ(s.checks[0].level, ZoneLevel::clear);
  EXPECT_EQ(s.checks[1].level, ZoneLevel::danger);
  EXPECT_GT(s.checks[0].min_danger_separation_m, s.checks[1].min_danger_separation_m + 1.0);
  // The contact says where: the danger point lies in b's danger zone, on the person's side.
  const ZoneContact& k = s.checks[1].contacts[0];
  EXPECT_TRUE(gb.danger.test(g.voxel_of(k.danger_point_m)));
  EXPECT_LT(k.danger_point_m.x(), 1.2);
  EXPECT_TRUE(s.foreground.test(g.voxel_of(k.person_point_m)));
  EXPECT_TRUE(k.person_point_observed);
}

TEST(CollisionCheck, UnobservedAccessibleSpaceNextToRobotHaltsIt) {
  const WorkcellConfig cfg = testing::default_cell_without_allowance();
  const GridGeometry g = cfg.grid();
  const CollisionChecker checker(cfg);
  BallRobot robot;
  const RobotGrids grids = make_robot(g, robot, cfg.timing);
  const RobotZones zones = grids.zones();
  Scene s(g);
  // Space behind a screen next to the robot: never seen, but reachable.
  s.add_person_box(Vec3d(0.6, -0.5, 0.0), Vec3d(0.9, 0.5, 1.5), /*seen=*/false);
  s.run(checker, std::span<const RobotZones>(&zones, 1));
  ASSERT_EQ(s.components.size(), 1u);
  EXPECT_EQ(s.components[0].observed_voxels, 0);
  const RobotCheck& c = s.checks[0];
  EXPECT_EQ(c.level, ZoneLevel::danger);
  EXPECT_FALSE(c.contacts[0].person_point_observed);
  EXPECT_EQ(c.contacts[0].unobserved_voxels, s.components[0].voxel_count);
}

TEST(CollisionCheck, PersonInsideTheDangerZoneHasZeroSeparation) {
  const WorkcellConfig cfg = testing::default_cell_without_allowance();
  const GridGeometry g = cfg.grid();
  const CollisionChecker checker(cfg);
  BallRobot robot;
  robot.body_radius_m = 1.0;
  const RobotGrids grids = make_robot(g, robot, cfg.timing);
  const RobotZones zones = grids.zones();
  Scene s(g);
  s.add_person_box(Vec3d(-0.1, -0.1, 0.8), Vec3d(0.1, 0.1, 1.2));  // deep inside the ball
  s.run(checker, std::span<const RobotZones>(&zones, 1));
  EXPECT_EQ(s.checks[0].level, ZoneLevel::danger);
  EXPECT_EQ(s.checks[0].contacts[0].danger_separation_m, 0.0);
  EXPECT_TRUE(grids.danger.test(g.voxel_of(s.checks[0].contacts[0].danger_point_m)));
}

TEST(CollisionCheck, NoZonesOrNoPeopleIsClear) {
  const WorkcellConfig cfg = testing::default_cell_without_allowance();
  const GridGeometry g = cfg.grid();
  const CollisionChecker checker(cfg);
  const RobotZones none{};
  Scene s(g);
  add_person_at(s, 0.5);
  s.run(checker, std::span<const RobotZones>(&none, 1));
  EXPECT_EQ(s.checks[0].level, ZoneLevel::clear);
  EXPECT_EQ(s.checks[0].contacts[0].danger_separation_m, kNoSeparation);
  BallRobot robot;
  const RobotGrids grids = make_robot(g, robot, cfg.timing);
  const RobotZones zones = grids.zones();
  Scene empty(g);
  empty.run(checker, std::span<const RobotZones>(&zones, 1));
  EXPECT_EQ(empty.checks[0].level, ZoneLevel::clear);
  EXPECT_TRUE(empty.checks[0].contacts.empty());
}

// The fast check against the definition: materialise each safety zone and intersect it
// with the zones; the separation against all-pairs brute force over the full sets.
TEST(CollisionCheck, AgreesWithMaterialisedZonesOnRandomScenes) {
  std::mt19937 rng(77);
  const GridGeometry g(Vec3d::Zero(), Vec3d(0.05 * 72, 0.05 * 30, 0.05 * 24), 0.05);
  TimingConfig timing;
  PeopleConfig people;
  std::uniform_real_distribution<double> u(0, 1);
  int hits[3] = {0, 0, 0};
  for (int rep = 0; rep < 40; ++rep) {
    people.max_speed_m_s = 0.2 + u(rng);  // radius from 0.13 to 0.53 m
    const CollisionChecker checker(timing, people, 0.05);
    const ZoneStencil stencil(checker.radius());
    Scene s(g);
    RobotGrids robot(g);
    auto rnd_point = [&] {
      const Aabb b = g.bounds();
      return Vec3d(b.min_m.x() + u(rng) * b.size_m().x(), b.min_m.y() + u(rng) * b.size_m().y(),
                   b.min_m.z() + u(rng) * b.size_m().z());
    };
    testing::add_ball(robot.danger, rnd_point(), 0.05 + 0.15 * u(rng));
    robot.warning.copy_from(robot.danger);
    testing::add_ball(robot.warning, rnd_point(), 0.1 + 0.3 * u(rng));
    for (int p = 0; p < 2; ++p) {
      const Vec3d c = rnd_point();
      s.add_person_box(c, c + Vec3d(0.25 * u(rng), 0.25 * u(rng), 0.4 * u(rng)), u(rng) < 0.5);
    }
    s.foreground.and_not(robot.danger);  // the pipeline removes the robot's own voxels
    s.observed &= s.foreground;
    const RobotZones zones = robot.zones();
    s.run(checker, std::span<const RobotZones>(&zones, 1), 1);
    std::vector<Vec3i> danger;
    robot.danger.for_each_set([&](int x, int y, int z) { danger.emplace_back(x, y, z); });
    for (const people::Component& comp : s.components) {
      BitGrid zone(g);
      materialize_safety_zone(s.component_buffers, comp.id, stencil, zone);
      const ZoneContact& k = s.checks[0].contacts[size_t(comp.id)];
      ASSERT_EQ(k.in_danger, zone.intersects(robot.danger)) << "rep " << rep;
      ASSERT_EQ(k.in_warning, zone.intersects(robot.warning)) << "rep " << rep;
      std::vector<Vec3i> person;
      for (int64_t i = 0; i < g.voxel_count(); ++i)
        if (s.component_buffers.labels[i] == comp.id) person.push_back(g.coords(i));
      const GapQueryResult ref = min_cube_gap_reference(person, danger);
      ASSERT_NEAR(k.danger_separation_m, std::sqrt(double(ref.gap2)) * 0.05, 1e-12);
      ++hits[int(k.level())];
    }
  }
  EXPECT_GE(hits[0], 5);
  EXPECT_GE(hits[1], 3);
  EXPECT_GE(hits[2], 5);
}

TEST(ProtectiveSeparation, MapsConfigToIsoTerms) {
  const WorkcellConfig cfg = testbed_workcell();  // C = 0.4 m
  const ProtectiveSeparation s = protective_separation(cfg.timing, cfg.people, {1.0, -1.0, 0.02});
  // T_r = 0.05 + 0.10, T_s = 0.25.
  EXPECT_NEAR(s.S_h_m, 1.6 * 0.40, 1e-12);
  EXPECT_NEAR(s.S_r_m, 1.0 * 0.15, 1e-12);
  EXPECT_NEAR(s.S_s_m, 1.0 * 0.25 / 2, 1e-12);
  EXPECT_NEAR(s.C_m, 0.4, 1e-12);
  EXPECT_NEAR(s.Z_d_m, 0.05, 1e-12);
  EXPECT_NEAR(s.Z_r_m, 0.02, 1e-12);
  EXPECT_NEAR(s.total_m(), 0.64 + 0.15 + 0.125 + 0.4 + 0.05 + 0.02, 1e-12);
  EXPECT_NEAR(s.person_part_m(), safety_radius_m(cfg.people, cfg.timing), 1e-12);
  const ProtectiveSeparation given = protective_separation(cfg.timing, cfg.people, {1.0, 0.3, 0.0, 0.2});
  EXPECT_NEAR(given.S_s_m, 0.3, 1e-12);
  EXPECT_NEAR(given.S_r_m, 0.2, 1e-12);
  EXPECT_NEAR(given.robot_part_m(), 0.5, 1e-12);
}

}  // namespace
}  // namespace cellguard::safety
