#include "safety/safety_zone.hpp"

#include <gtest/gtest.h>

#include <random>

#include "safety/collision_check.hpp"
#include "scene.hpp"

namespace cellguard::safety {
namespace {

// Euclidean distance in metres between the closed cubes of voxels a and b.
double cube_distance_m(const GridGeometry& g, const Vec3i& a, const Vec3i& b) {
  const double s = g.voxel_size_m();
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double a0 = g.origin_m()[k] + a[k] * s, b0 = g.origin_m()[k] + b[k] * s;
    const double gap = std::max({b0 - (a0 + s), a0 - (b0 + s), 0.0});
    d2 += gap * gap;
  }
  return std::sqrt(d2);
}

// A random connected-ish body: a random walk of voxels around the grid centre.
void random_body(std::mt19937& rng, BitGrid& fg, int max_voxels) {
  const GridGeometry& g = fg.geometry();
  fg.clear();
  Vec3i v = g.dims() / 2;
  const int n = std::uniform_int_distribution<int>(1, max_voxels)(rng);
  std::uniform_int_distribution<int> step(-1, 1);
  for (int i = 0; i < n; ++i) {
    fg.set_if_inside(v);
    v += Vec3i(step(rng), step(rng), step(rng));
  }
}

Vec3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  Vec3d d;
  do d = Vec3d(n(rng), n(rng), n(rng));
  while (d.norm() < 1e-9);
  return d.normalized();
}

TEST(ZoneRadius, IsConservativeAtExactMultiples) {
  const ZoneRadius r(0.69, 0.05);  // 13.8 voxels
  EXPECT_EQ(r.max_gap2(), 190);
  EXPECT_EQ(r.reach_vox(), 14);
  const ZoneRadius exact(0.7, 0.05);  // 14 voxels: a cube exactly 0.7 m away is in
  EXPECT_TRUE(exact.covers(196));
  EXPECT_FALSE(exact.covers(197));
  EXPECT_EQ(exact.reach_vox(), 15);
  EXPECT_NEAR(safety_radius_m(testbed_workcell().people, testbed_workcell().timing), 1.6 * 0.4 + 0.4 + 0.05, 1e-12);
}

TEST(SafetyZone, MaterializeMatchesReference) {
  std::mt19937 rng(5);
  const GridGeometry g(Vec3d::Zero(), Vec3d(0.05 * 70, 0.05 * 14, 0.05 * 12), 0.05);
  BitGrid fg(g), zone(g), ref(g);
  people::ComponentBuffers cb;
  std::vector<people::Component> comps;
  for (int rep = 0; rep < 25; ++rep) {
    random_body(rng, fg, 30);
    people::find_components(fg, fg, 26, 1, cb, comps);
    const ZoneRadius radius(std::uniform_real_distribution<double>(0.0, 0.35)(rng), 0.05);
    const int id = rep % 3 == 0 ? -1 : int(rep % int(comps.size()));
    zone.clear();
    ref.clear();
    materialize_safety_zone(cb, id, ZoneStencil(radius), zone);
    materialize_safety_zone_reference(cb.labels, id, radius, ref);
    ASSERT_TRUE(zone == ref) << "rep " << rep << " radius " << radius.radius_m();
  }
}

// The zone holds the ball of radius r around every point of every person voxel, and no
// voxel beyond it: checked with Euclidean cube distances in metres.
TEST(SafetyZone, IsExactlyTheCubeDilationByR) {
  std::mt19937 rng(11);
  for (double voxel : {0.05, 0.02}) {
    const GridGeometry g(Vec3d(-0.35, -0.35, -0.35), Vec3d(0.35, 0.35, 0.35), voxel);
    BitGrid fg(g), zone(g);
    people::ComponentBuffers cb;
    std::vector<people::Component> comps;
    for (int rep = 0; rep < 6; ++rep) {
      random_body(rng, fg, 8);
      people::find_components(fg, fg, 26, 1, cb, comps);
      const double r_m = std::uniform_real_distribution<double>(0.05, 0.25)(rng);
      zone.clear();
      materialize_safety_zone(cb, -1, ZoneStencil(ZoneRadius(r_m, voxel)), zone);
      std::vector<Vec3i> body;
      fg.for_each_set([&](int x, int y, int z) { body.emplace_back(x, y, z); });
      for (int64_t i = 0; i < g.voxel_count(); ++i) {
        const Vec3i w = g.coords(i);
        double nearest = 1e9;
        for (const Vec3i& v : body) nearest = std::min(nearest, cube_distance_m(g, v, w));
        if (nearest <= r_m * (1 - 1e-9)) {
          ASSERT_TRUE(zone.test(w)) << "missing voxel at " << nearest << " m";
        }
        if (nearest > r_m * (1 + 1e-9)) {
          ASSERT_FALSE(zone.test(w)) << "extra voxel at " << nearest << " m";
        }
      }
    }
  }
}

// The property of §III-F: every point of a person, moving for Δt at up to
// max_speed_m_s along any piecewise path, stays inside the safety zone computed from the
// voxels at the start; and the collision check (a one-voxel danger zone where the point
// ends up) always reports the intrusion.
void moving_person_stays_inside(double voxel_m, int cases, uint32_t seed) {
  const WorkcellConfig cfg = testbed_workcell();
  const double reach_m = cfg.people.max_speed_m_s * cfg.timing.danger_horizon_s();
  const GridGeometry g(Vec3d(-1.2, -1.2, 0.0), Vec3d(1.2, 1.2, 2.4), voxel_m);
  const CollisionChecker checker(cfg.timing, cfg.people, voxel_m);
  const ZoneStencil stencil(checker.radius());
  testing::Scene scene(g);
  BitGrid zone(g), target(g);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  int64_t points_checked = 0;
  for (int c = 0; c < cases; ++c) {
    random_body(rng, scene.foreground, 40);
    scene.observed.copy_from(scene.foreground);
    people::find_components(scene.foreground, scene.observed, 26, 1, scene.component_buffers, scene.components);
    zone.clear();
    materialize_safety_zone(scene.component_buffers, -1, stencil, zone);
    std::vector<Vec3i> body;
    scene.foreground.for_each_set([&](int x, int y, int z) { body.emplace_back(x, y, z); });
    Vec3d end_point = Vec3d::Zero();
    for (int p = 0; p < 8; ++p) {
      // A point anywhere in a body voxel's closed cube, often on a face, edge or corner.
      const Vec3i v = body[size_t(std::uniform_int_distribution<int>(0, int(body.size()) - 1)(rng))];
      Vec3d frac(u(rng), u(rng), u(rng));
      for (int k = 0; k < 3; ++k)
        if (u(rng) < 0.3) frac[k] = u(rng) < 0.5 ? 0.0 : 1.0;
      Vec3d point = g.min_corner_of(v) + frac * voxel_m;
      // A piecewise path of 1..6 legs with random directions; total length up to v·Δt
      // (exactly v·Δt in a third of the cases).
      const int legs = std::uniform_int_distribution<int>(1, 6)(rng);
      const double total = u(rng) < 0.33 ? reach_m : reach_m * u(rng);
      std::vector<double> split(static_cast<size_t>(legs), 0.0);
      double sum = 0;
      for (double& s : split) sum += (s = u(rng) + 1e-3);
      for (int leg = 0; leg < legs; ++leg) {
        const Vec3d dir = random_unit(rng);
        const double len = total * split[size_t(leg)] / sum;
        for (double t : {u(rng), u(rng), 1.0}) {
          const Vec3i q = g.voxel_of(point + dir * (len * t));
          if (!g.contains(q)) continue;
          ASSERT_TRUE(zone.test(q)) << "case " << c << ": a point left the safety zone";
          ++points_checked;
        }
        point += dir * len;
      }
      end_point = point;
    }
    const Vec3i q = g.voxel_of(end_point);
    if (!g.contains(q)) continue;
    target.clear();
    target.set(q);
    const RobotZones robot{&target, nullptr, {}};
    checker.check(scene.foreground, scene.observed, scene.components, scene.component_buffers,
                  std::span<const RobotZones>(&robot, 1), scene.buffers, scene.checks);
    ASSERT_EQ(scene.checks[0].level, ZoneLevel::danger) << "case " << c;
  }
  EXPECT_GT(points_checked, int64_t(cases) * 8 * 4);
}

TEST(SafetyZone, MovingPersonStaysInsideAt5cm) { moving_person_stays_inside(0.05, 3000, 2024); }
TEST(SafetyZone, MovingPersonStaysInsideAt2cm) { moving_person_stays_inside(0.02, 200, 2025); }

}  // namespace
}  // namespace cellguard::safety
