// Counting and statistics: the bit-plane counter against per-voxel counting, symmetric
// counts for a symmetric layout, and removing a sensor never increases coverage.
#include <gtest/gtest.h>

#include <random>

#include "placement/coverage.hpp"
#include "placement/evaluate.hpp"
#include "placement/occluder_scene.hpp"
#include "test_scenes.hpp"

namespace cellguard::placement {
namespace {

using testing::add_floor;
using testing::cell_grid;
using testing::range_camera;

constexpr AccessFace kSides[] = {AccessFace::x_min, AccessFace::x_max, AccessFace::y_min, AccessFace::y_max};

TEST(Coverage, BitPlaneCounterMatchesPerVoxelCounts) {
  const GridGeometry g(Vec3d::Zero(), Vec3d(1.3, 0.7, 0.4), 0.05);  // rows of 26 bits: padding
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + int(rng() % 6);
    std::vector<BitGrid> grids(static_cast<size_t>(n), BitGrid(g));
    for (BitGrid& b : grids)
      for (int64_t i = 0; i < g.voxel_count(); ++i)
        if (rng() % 3 == 0) b.set(g.coords(i));
    std::vector<const BitGrid*> ptrs;
    for (const BitGrid& b : grids) ptrs.push_back(&b);
    std::vector<BitGrid> ge(4, BitGrid(g));
    count_at_least(ptrs, ge);
    for (int64_t i = 0; i < g.voxel_count(); ++i) {
      const Vec3i v = g.coords(i);
      int c = 0;
      for (const BitGrid& b : grids) c += b.test(v);
      for (int k = 1; k <= 4; ++k) ASSERT_EQ(ge[size_t(k - 1)].test(v), c >= k) << trial << " " << i;
    }
  }
}

// Rotating a voxel by 90 degrees about the z axis through the cell's centre.
Vec3i rotate90(const GridGeometry& g, const Vec3i& v) { return {g.ny() - 1 - v.y(), v.x(), v.z()}; }

TEST(Coverage, SymmetricLayoutGivesSymmetricCounts) {
  const GridGeometry g = cell_grid(0.05);
  BoxScene scene;
  add_floor(scene);
  scene.add_aabb({-0.3, -0.3, 0.0}, {0.3, 0.3, 0.8});  // centred pedestal
  std::vector<SensorView> sensors;
  for (int i = 0; i < 4; ++i) {
    const double a = 0.7853981633974483 + i * 1.5707963267948966;
    const Vec3d eye(2.6870057685088806 * std::cos(a), 2.6870057685088806 * std::sin(a), 1.95);
    sensors.push_back(range_camera(eye, {0, 0, 0.5}, "s" + std::to_string(i)));
  }
  const StaticAnalysis statics = analyse_static(scene, g, kSides);
  const LayoutObservations obs = evaluate_layout(fixed_scene(scene), statics, sensors, std::vector<RobotSample>(1));
  Grid<uint8_t> count;
  min_count_grid(obs, count);
  int64_t asym = 0, total = 0;
  for (int64_t i = 0; i < g.voxel_count(); ++i) {
    const Vec3i v = g.coords(i);
    ++total;
    if (count.at(v) != count.at(rotate90(g, v))) ++asym;
  }
  // Tolerance: voxel centres that lie exactly on a frustum plane of one sensor and not of its
  // rotated twin may round differently; allow 0.05 % of the voxels.
  EXPECT_LE(asym, total / 2000) << asym << " of " << total;
  // Static occupancy and accessibility are symmetric too.
  int64_t static_asym = 0;
  for (int64_t i = 0; i < g.voxel_count(); ++i) {
    const Vec3i v = g.coords(i);
    static_asym += statics.static_occupied.test(v) != statics.static_occupied.test(rotate90(g, v));
  }
  EXPECT_EQ(static_asym, 0);
}

TEST(Coverage, MirrorLayoutGivesMirrorCounts) {
  const GridGeometry g = cell_grid(0.1);
  BoxScene scene;
  add_floor(scene);
  scene.add_aabb({-0.5, -0.2, 0.0}, {0.5, 0.2, 1.0});
  const std::vector<SensorView> sensors = {range_camera({-1.9, 1.5, 1.9}, {-0.3, 0.0, 0.4}),
                                           range_camera({1.9, 1.5, 1.9}, {0.3, 0.0, 0.4})};
  const StaticAnalysis statics = analyse_static(scene, g, kSides);
  const LayoutObservations obs = evaluate_layout(fixed_scene(scene), statics, sensors, std::vector<RobotSample>(1));
  Grid<uint8_t> count;
  min_count_grid(obs, count);
  int64_t asym = 0;
  for (int64_t i = 0; i < g.voxel_count(); ++i) {
    const Vec3i v = g.coords(i);
    asym += count.at(v) != count.at(Vec3i(g.nx() - 1 - v.x(), v.y(), v.z()));
  }
  EXPECT_LE(asym, g.voxel_count() / 2000) << asym;
}

// Random scenes, random layouts, random robot samples: removing any sensor never raises
// any coverage share and never lowers any unobserved volume.
TEST(Coverage, RemovingASensorNeverIncreasesCoverage) {
  const GridGeometry g = cell_grid(0.1);
  std::mt19937 rng(20261212);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 12; ++trial) {
    BoxScene scene;
    add_floor(scene);
    for (int b = 0; b < 3; ++b) {
      const Vec3d c(1.5 * U(rng), 1.5 * U(rng), 0.0);
      const Vec3d h(0.1 + 0.3 * std::abs(U(rng)), 0.1 + 0.3 * std::abs(U(rng)), 0.3 + 0.6 * std::abs(U(rng)));
      scene.add_aabb(c - Vec3d(h.x(), h.y(), 0), c + Vec3d(h.x(), h.y(), 2 * h.z()));
    }
    std::vector<SensorView> sensors;
    const int n = 2 + int(rng() % 4);
    for (int s = 0; s < n; ++s)
      sensors.push_back(range_camera({1.9 * U(rng), 1.9 * U(rng), 1.5 + 0.45 * std::abs(U(rng))},
                                     {0.8 * U(rng), 0.8 * U(rng), 0.3 * std::abs(U(rng))}));
    // Two robot samples: random blocks with a warning shell around them.
    std::vector<RobotSample> samples(2);
    for (RobotSample& r : samples) {
      r.robots = BitGrid(g);
      r.warning = BitGrid(g);
      const Vec3i c(10 + int(rng() % 20), 10 + int(rng() % 20), 3 + int(rng() % 10));
      for (int z = -5; z <= 5; ++z)
        for (int y = -5; y <= 5; ++y)
          for (int x = -5; x <= 5; ++x) {
            const Vec3i v = c + Vec3i(x, y, z);
            if (!g.contains(v)) continue;
            r.warning.set(v);
            if (std::abs(x) <= 1 && std::abs(y) <= 2 && std::abs(z) <= 3) r.robots.set(v);
          }
    }
    const StaticAnalysis statics = analyse_static(scene, g, kSides);
    std::vector<OccluderScene> scenes;
    for (const RobotSample& r : samples) scenes.emplace_back(scene, r.robots);
    EvaluateOptions every_other_pixel;  // keeps the sanitizer run short; monotonicity holds at any stride
    every_other_pixel.pixel_stride = 2;
    const LayoutObservations obs = evaluate_layout(
        [&](int k) -> const RayScene& { return scenes[size_t(k)]; }, statics, sensors, samples, every_other_pixel);
    const CoverageStats all = coverage_stats(obs);
    for (const SensorContribution& c : single_fault_view(obs, all)) {
      for (int k = 1; k <= kMaxRedundancy; ++k) {
        EXPECT_LE(c.without.share_ge[k], all.share_ge[k]) << trial << " " << k;
        EXPECT_LE(c.without.warning_share_ge[k], all.warning_share_ge[k]) << trial << " " << k;
      }
      EXPECT_GE(c.without.unobserved_accessible_m3, all.unobserved_accessible_m3);
      EXPECT_GE(c.without.unobserved_m3, all.unobserved_m3);
      EXPECT_GE(c.without.warning_unobserved_accessible_m3_mean, all.warning_unobserved_accessible_m3_mean);
      EXPECT_GE(c.exclusive_m3, 0.0);
      ++checked;
    }
    // Monotone in k as well.
    EXPECT_GE(all.share_ge[1], all.share_ge[2]);
    EXPECT_GE(all.share_ge[2], all.share_ge[3]);
  }
  EXPECT_GT(checked, 30);
}

TEST(Coverage, StatisticsOfAHandMadeCase) {
  // One observed voxel set, one sample, no robots: shares are plain counts.
  const GridGeometry g(Vec3d::Zero(), Vec3d(1.0, 1.0, 1.0), 0.1);
  LayoutObservations obs;
  obs.static_occupied = BitGrid(g);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) obs.static_occupied.set(x, y, 0);  // floor layer
  obs.accessible = BitGrid(g);
  obs.accessible.fill_all();
  obs.accessible.and_not(obs.static_occupied);
  PoseSample p;
  p.robots = BitGrid(g);
  p.warning = BitGrid(g);
  BitGrid a(g), b(g);
  for (int z = 1; z < 10; ++z)
    for (int y = 0; y < 10; ++y)
      for (int x = 0; x < 10; ++x) {
        if (x < 6) a.set(x, y, z);
        if (x >= 4) b.set(x, y, z);
        if (x < 2 && y < 2) p.warning.set(x, y, z);
      }
  p.observed = {a, b};
  obs.poses.push_back(p);
  const CoverageStats st = coverage_stats(obs);
  EXPECT_NEAR(st.domain_m3, 0.9, 1e-9);
  EXPECT_NEAR(st.share_ge[1], 1.0, 1e-12);
  EXPECT_NEAR(st.share_ge[2], 0.2, 1e-12);
  EXPECT_NEAR(st.share_ge[3], 0.0, 1e-12);
  EXPECT_NEAR(st.unobserved_accessible_m3, 0.0, 1e-12);
  EXPECT_NEAR(st.warning_share_ge[1], 1.0, 1e-12);
  EXPECT_NEAR(st.warning_share_ge[2], 0.0, 1e-12);
  const auto faults = single_fault_view(obs, st);
  EXPECT_NEAR(faults[0].without.share_ge[1], 0.6, 1e-12);  // b alone covers x >= 4
  EXPECT_NEAR(faults[0].exclusive_m3, 0.4 * 0.9, 1e-9);
  EXPECT_NEAR(faults[0].without.warning_unobserved_accessible_m3_mean, 36 * 0.001, 1e-9);
}

TEST(Coverage, HaltCheckIsTheSafetyRadiusBetweenPossiblyAPersonAndTheDangerZone) {
  // Unobserved block U at x < 0.3 m (a grounded person could stand there); the danger zone
  // a block starting k voxels along x. The halt check must say "halts" exactly when the
  // cube gap between them, (k - 3) voxels, is within the safety radius, and report it.
  const GridGeometry g(Vec3d::Zero(), Vec3d(2.0, 1.0, 1.0), 0.1);
  for (int k = 1; k <= 9; ++k) {
    LayoutObservations obs;
    obs.static_occupied = BitGrid(g);
    obs.accessible = BitGrid(g);
    obs.accessible.fill_all();
    obs.people = PeopleConfig{};
    obs.safety_radius_m = 0.35;
    PoseSample p;
    p.robots = BitGrid(g);
    p.warning = BitGrid(g);
    p.danger = BitGrid(g);
    BitGrid seen(g);
    for (int z = 0; z < 10; ++z)
      for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 20; ++x) {
          if (x >= 3) seen.set(x, y, z);
          if (x >= k && x < k + 2 && y >= 4 && y < 6 && z >= 4 && z < 6) p.danger.set(x, y, z);
        }
    p.observed = {seen};
    obs.poses.push_back(p);
    const CoverageStats st = coverage_stats(obs);
    const int gap = std::max(0, k - 3);
    EXPECT_EQ(st.halt.samples, gap * 0.1 <= 0.35 + 1e-9 ? 1 : 0) << k;
    EXPECT_NEAR(st.halt.separation_m, gap * 0.1, 1e-9) << k;
    EXPECT_EQ(st.halt.sample, 0);
    EXPECT_LT(st.halt.person_m.x(), 0.3) << k;
    EXPECT_GT(st.halt.danger_m.x(), 0.1 * k - 1e-9) << k;
  }
}

// An unobserved pocket at x < 0.3 m next to a danger zone 0.2 m away; the rest of the cell is
// seen, apart from (at the samples in `corridor_open`) a corridor of unobserved voxels from the
// pocket to the x_max access face.
LayoutObservations pocket_cell(const std::vector<bool>& corridor_open) {
  const GridGeometry g(Vec3d::Zero(), Vec3d(2.0, 1.0, 1.0), 0.1);
  LayoutObservations obs;
  obs.static_occupied = BitGrid(g);
  obs.accessible = BitGrid(g);
  obs.accessible.fill_all();
  obs.people = PeopleConfig{};
  obs.access_faces = {AccessFace::x_max};
  obs.safety_radius_m = 0.35;
  for (bool open : corridor_open) {
    PoseSample p{{}, BitGrid(g), BitGrid(g), BitGrid(g)};
    BitGrid seen(g);
    for (int z = 0; z < 10; ++z)
      for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 20; ++x) {
          const bool corridor = open && y == 8 && z >= 1 && z <= 2 && x >= 3;
          if (x >= 3 && !corridor) seen.set(x, y, z);
          if (x >= 5 && x < 7 && y >= 4 && y < 6 && z >= 4 && z < 6) p.danger.set(x, y, z);
        }
    p.observed = {seen};
    obs.poses.push_back(p);
  }
  return obs;
}

TEST(Coverage, FromAnEmptyStartAPocketNoUnobservedPathJoinsToAnAccessFaceHoldsNobody) {
  // The static check counts the pocket (a person could stand there); from an empty start
  // nobody can get into it without being seen, so the robot runs.
  const CoverageStats closed = coverage_stats(pocket_cell({false}));
  EXPECT_EQ(closed.halt.samples, 1);
  EXPECT_EQ(closed.empty_start.samples, 0);
  EXPECT_NEAR(closed.empty_start_person_m3, 0.0, 1e-12);
  // An unobserved corridor to the access face lets someone in: the pocket halts the robot.
  const CoverageStats open = coverage_stats(pocket_cell({true}));
  EXPECT_EQ(open.empty_start.samples, 1);
  EXPECT_NEAR(open.empty_start.separation_m, 0.2, 1e-9);
  EXPECT_LT(open.empty_start.person_m.x(), 0.3);
  // Someone who got in while the corridor was open is still in the pocket once it closes
  // (the pocket is never seen): both samples halt, whichever comes first in the cycle.
  EXPECT_EQ(coverage_stats(pocket_cell({true, false})).empty_start.samples, 2);
  EXPECT_EQ(coverage_stats(pocket_cell({false, true})).empty_start.samples, 2);
  EXPECT_EQ(coverage_stats(pocket_cell({false, false})).empty_start.samples, 0);
  // The danger block spans x = 5..6 of 20 voxels: 13 voxels to the x_max face.
  EXPECT_NEAR(closed.face_separation_m, 1.3, 1e-9);
  EXPECT_EQ(closed.face_nearest, AccessFace::x_max);
  EXPECT_EQ(closed.face_sample, 0);
}

TEST(Coverage, HaltCheckIsOffWithoutASafetyRadius) {
  LayoutObservations obs;
  const GridGeometry g(Vec3d::Zero(), Vec3d(1.0, 1.0, 1.0), 0.1);
  obs.static_occupied = BitGrid(g);
  obs.accessible = BitGrid(g);
  obs.people = PeopleConfig{};
  PoseSample p{{BitGrid(g)}, BitGrid(g), BitGrid(g), BitGrid(g)};
  obs.poses.push_back(p);
  EXPECT_EQ(coverage_stats(obs).halt.samples, -1);
  EXPECT_EQ(coverage_stats(obs).empty_start.samples, -1);
}

}  // namespace
}  // namespace cellguard::placement
