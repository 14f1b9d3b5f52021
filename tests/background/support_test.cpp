// The grounded-person filter against its reference twin, and its two defining cases.
#include <gtest/gtest.h>

#include <random>

#include "background/support.hpp"

using namespace cellguard;
using namespace cellguard::background;

namespace {

// Random possible-feet and unobserved grids; the fast kernel must equal its twin. Odd trials
// without the legs rule and with sparse feet, even trials with it and dense feet. Returns
// the voxels kept over all trials (so that no comparison is between empty results).
int64_t compare_on_random_grids(uint32_t seed, int trials, double max_foot_height_m, double unobserved_share,
                                bool random_dims, bool random_body_path) {
  std::mt19937 rng(seed);
  int64_t kept = 0;
  for (int trial = 0; trial < trials; ++trial) {
    std::uniform_int_distribution<int> dim(3, 90);
    const Vec3d size = random_dims ? Vec3d(dim(rng), dim(rng), 12) : Vec3d(30, 25, 14);
    const GridGeometry g(Vec3d::Zero(), size * 0.05, 0.05);
    PeopleConfig people;
    people.max_reach_m = std::uniform_real_distribution<double>(0.05, 0.8)(rng);
    people.foot_height_m = std::uniform_real_distribution<double>(0.05, max_foot_height_m)(rng);
    if (random_body_path) people.max_body_path_m = std::uniform_real_distribution<double>(0.05, 1.0)(rng);
    people.floor_clearance_m = std::uniform_real_distribution<double>(0.0, people.foot_height_m - 0.01)(rng);
    people.min_leg_diameter_m = trial % 2 ? 0.0 : 0.08;
    BitGrid feet(g), unobserved(g);
    std::bernoulli_distribution sparse(trial % 2 ? 0.02 : 0.5), dense(unobserved_share);
    for (int z = 0; z < g.nz(); ++z)
      for (int y = 0; y < g.ny(); ++y)
        for (int x = 0; x < g.nx(); ++x) {
          if (sparse(rng)) feet.set(x, y, z);
          if (dense(rng)) unobserved.set(x, y, z);
        }
    BitGrid fast = unobserved, ref = unobserved;
    SupportFilter f(g, people, {});
    f.apply(feet, fast);
    support_filter_reference(feet, people, {}, ref);
    EXPECT_EQ(fast, ref) << "seed " << seed << " trial " << trial;
    kept += fast.count();
  }
  return kept;
}

}  // namespace

TEST(SupportFilter, MatchesReferenceOnRandomGrids) {
  EXPECT_GT(compare_on_random_grids(21, 20, 0.3, 0.4, true, false), 0);
}

TEST(SupportFilter, KeepsSpaceWithinReachOfAPossibleFootOnly) {
  const GridGeometry g(Vec3d(-2, -2, 0), Vec3d(2, 2, 1.8), 0.05);
  PeopleConfig people;  // foot 0.3 m, reach 1.2 m
  people.min_leg_diameter_m = 0.0;  // a single voxel may be a foot here (no legs rule)
  BitGrid feet(g), unobserved(g);
  unobserved.fill_all();
  feet.set(g.voxel_of(Vec3d(0, 0, 0.2)));  // one possible foot at the centre
  SupportFilter f(g, people, {});
  f.apply(feet, unobserved);
  EXPECT_TRUE(unobserved.test(g.voxel_of(Vec3d(1.1, 0.0, 1.7))));   // within reach, overhead
  EXPECT_TRUE(unobserved.test(g.voxel_of(Vec3d(0.8, 0.8, 1.0))));
  EXPECT_FALSE(unobserved.test(g.voxel_of(Vec3d(1.4, 0.0, 1.7))));  // beyond reach
  EXPECT_FALSE(unobserved.test(g.voxel_of(Vec3d(-1.9, 1.9, 1.5))));
  // No possible foot anywhere: no unobserved space can hold a person.
  BitGrid none(g), all(g);
  all.fill_all();
  f.apply(none, all);
  EXPECT_FALSE(all.any());
}

TEST(SupportFilter, BodyPathsRunThroughPossiblyOccupiedSpaceOnly) {
  // A person hidden in a booth behind a 1.9 m wall: the space beyond the wall is unobserved,
  // but the only body paths from the booth's floor go up and over the wall (the wall and the
  // observed-free floor beyond it are not passable), so a hand can reach just over the wall.
  const GridGeometry g(Vec3d(-2, -1, 0), Vec3d(2, 1, 2.0), 0.05);
  PeopleConfig people;  // foot 0.3 m, reach 1.2 m, body path 2.5 m
  BitGrid possible(g), unobserved(g);
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x) {
        const Vec3d c = g.center_of(Vec3i(x, y, z));
        const bool wall = std::abs(c.x() + 1.0) < 0.05 && c.z() < 1.9;
        const bool booth = c.x() < -1.0;
        const bool upper_beyond = c.x() > -1.0 && c.z() > 0.5;  // unobserved upper volume
        if (!wall && (booth || upper_beyond)) unobserved.set(x, y, z);
      }
  possible.copy_from(unobserved);
  BitGrid fast = unobserved, ref = unobserved;
  SupportFilter f(g, people, {});
  f.apply(possible, fast);
  support_filter_reference(possible, people, {}, ref);
  EXPECT_EQ(fast, ref);
  EXPECT_TRUE(fast.test(g.voxel_of(Vec3d(-1.5, 0.0, 1.0))));   // inside the booth
  EXPECT_TRUE(fast.test(g.voxel_of(Vec3d(-0.85, 0.0, 1.85))));  // just over the wall
  // 1 m beyond the wall at 0.7 m: within horizontal reach of the booth, but every body
  // path goes over the wall (from a foot at most 0.3 m up: 1.6 m up, then 1.2 m down) and
  // is longer than 2.5 m.
  EXPECT_FALSE(fast.test(g.voxel_of(Vec3d(0.02, 0.0, 0.72))));
  EXPECT_FALSE(fast.test(g.voxel_of(Vec3d(0.5, 0.0, 1.5))));   // beyond reach
}

TEST(SupportFilter, MatchesReferenceWithShortBodyPaths) {
  EXPECT_GT(compare_on_random_grids(5, 20, 0.2, 0.6, false, true), 0);
}

TEST(SupportFilter, LegsNeedATwoByTwoBlockAndFeetStartAboveTheFloorBand) {
  const GridGeometry g(Vec3d(0, 0, 0), Vec3d(1, 1, 1), 0.05);
  BitGrid possible(g), feet(g);
  for (int y = 0; y < 20; ++y) possible.set(5, y, 3);  // a one-voxel skin along a wall
  for (int y = 3; y < 5; ++y)
    for (int x = 10; x < 12; ++x) possible.set(x, y, 3);  // a 2 x 2 block
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) possible.set(x, y, 1);  // the floor's hit band
  select_feet(possible, 2, 6, true, feet);
  EXPECT_EQ(feet.count(), 4);
  EXPECT_TRUE(feet.test(10, 3, 3) && feet.test(11, 4, 3));
  select_feet(possible, 2, 6, false, feet);
  EXPECT_EQ(feet.count(), 24);  // without the rule every possible voxel of the layers
  // Through the filter: the skin alone supports nothing; the default clearance (0.1 m)
  // skips the band layers; the legs rule applies at 5 cm (0.08 m >= sqrt(2) * 0.05 m).
  PeopleConfig people;
  SupportFilter f(g, people, {});
  EXPECT_EQ(f.first_foot_layer(), 2);
  EXPECT_EQ(f.foot_layers(), 6);
  BitGrid skin(g), upper(g);
  for (int y = 0; y < 20; ++y) skin.set(5, y, 3);
  upper.set(5, 10, 4);
  BitGrid u = upper;
  u |= skin;
  f.apply(skin, u);
  EXPECT_FALSE(u.any());
}

TEST(SupportFilter, SomeoneJustOutsideAnAccessFaceCanReachIn) {
  // Nobody inside and no possible foot anywhere, but people may stand beyond x_min: the
  // unobserved space within reach of that face stays possible (arms come in through it);
  // farther in, or with no access face, it does not. Fast kernel and twin agree.
  const GridGeometry g(Vec3d(0, 0, 0), Vec3d(3, 1, 2), 0.05);
  PeopleConfig people;  // reach 1.2 m
  BitGrid none(g), upper(g);
  for (int z = 30; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x) upper.set(x, y, z);  // unobserved above 1.5 m
  const std::vector<AccessFace> faces{AccessFace::x_min};
  BitGrid fast = upper, ref = upper;
  SupportFilter f(g, people, faces);
  f.apply(none, fast);
  support_filter_reference(none, people, faces, ref);
  EXPECT_EQ(fast, ref);
  EXPECT_TRUE(fast.test(g.voxel_of(Vec3d(1.0, 0.5, 1.8))));
  EXPECT_FALSE(fast.test(g.voxel_of(Vec3d(1.6, 0.5, 1.8))));
  BitGrid closed = upper;
  SupportFilter(g, people, {}).apply(none, closed);
  EXPECT_FALSE(closed.any());
}

// The safety property of the rule, on random people: a person made of two legs (discs of at
// least min_leg_diameter_m from the floor to the hip), a torso and an arm reaching in any
// direction within max_reach_m of a foot, with a body path shorter than max_body_path_m,
// hidden entirely (every voxel the body overlaps is unobserved), among random other unknown
// space and background, is never dropped, wherever it stands and with or without an access
// face next to it.
TEST(SupportFilter, RandomHiddenGroundedPeopleAreNeverDropped) {
  const GridGeometry g(Vec3d(0, 0, 0), Vec3d(3, 3, 2), 0.05);
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PeopleConfig people;  // defaults: foot 0.3, clearance 0.1, reach 1.2, body path 2.5, leg 0.08
  int64_t body_voxels = 0;
  for (int trial = 0; trial < 40; ++trial) {
    // Half the trials with the default cell's clearance (config/default_workcell.yaml).
    people.floor_clearance_m = trial % 4 < 2 ? 0.1 : 0.15;
    const double leg_r = 0.5 * (people.min_leg_diameter_m + 0.02 * u(rng));  // >= 8 cm across
    const Vec2d stand(0.4 + 2.2 * u(rng), 0.4 + 2.2 * u(rng));
    const double yaw = 2 * M_PI * u(rng), hip = 0.75 + 0.2 * u(rng), shoulder = hip + 0.5;
    const Vec2d side(-std::sin(yaw), std::cos(yaw));
    const Vec2d foot_a = stand + 0.1 * side, foot_b = stand - 0.1 * side;
    // Arm: from the shoulder to a hand at most 0.75 m away, within reach of a foot
    // (path: hip + torso + arm <= 0.95 + 0.5 + 0.75 = 2.2 m).
    const double arm_yaw = 2 * M_PI * u(rng), arm_pitch = (u(rng) - 0.5) * M_PI;
    const Vec3d sh(stand.x(), stand.y(), shoulder);
    const Vec3d hand = sh + 0.75 * Vec3d(std::cos(arm_pitch) * std::cos(arm_yaw),
                                         std::cos(arm_pitch) * std::sin(arm_yaw), std::sin(arm_pitch));
    // Exact overlap of each voxel box with the shapes: distance from the box to a leg's or
    // the torso's axis (with the height ranges), and to points 1 cm apart along the arm.
    auto box_dist = [](const Vec3d& lo, const Vec3d& hi, const Vec3d& p) {
      return (lo - p).cwiseMax(p - hi).cwiseMax(Vec3d::Zero()).norm();
    };
    auto flat = [](const Vec3d& v) { return Vec3d(v.x(), v.y(), 0); };
    auto overlaps = [&](const Vec3d& lo, const Vec3d& hi) {
      const Vec3d flo = flat(lo), fhi = flat(hi);
      if (lo.z() <= hip && (box_dist(flo, fhi, Vec3d(foot_a.x(), foot_a.y(), 0)) <= leg_r ||
                            box_dist(flo, fhi, Vec3d(foot_b.x(), foot_b.y(), 0)) <= leg_r))
        return true;
      if (hi.z() >= hip && lo.z() <= shoulder && box_dist(flo, fhi, Vec3d(stand.x(), stand.y(), 0)) <= 0.15)
        return true;
      for (int k = 0; k <= 75; ++k)
        if (box_dist(lo, hi, sh + (hand - sh) * (k / 75.0)) <= 0.04) return true;
      return false;
    };
    BitGrid body(g), unobserved(g);
    for (int z = 0; z < g.nz(); ++z)
      for (int y = 0; y < g.ny(); ++y)
        for (int x = 0; x < g.nx(); ++x) {
          const Vec3d lo = g.min_corner_of({x, y, z}), hi = lo + Vec3d::Constant(0.05);
          const bool near = std::abs(lo.x() + 0.025 - stand.x()) < 1.0 && std::abs(lo.y() + 0.025 - stand.y()) < 1.0;
          if (near && overlaps(lo, hi)) body.set(x, y, z);
          else if (u(rng) < 0.2) unobserved.set(x, y, z);  // other unknown space
        }
    unobserved |= body;
    const std::vector<AccessFace> faces =
        trial % 2 ? std::vector<AccessFace>{} : std::vector<AccessFace>{AccessFace::x_min, AccessFace::y_max};
    BitGrid kept = unobserved;
    SupportFilter(g, people, faces).apply(unobserved, kept);
    BitGrid lost = body;
    lost.and_not(kept);
    ASSERT_FALSE(lost.any()) << "trial " << trial << ": " << lost.count() << " of " << body.count()
                             << " body voxels dropped";
    body_voxels += body.count();
  }
  EXPECT_GT(body_voxels, 40 * 100);
}
