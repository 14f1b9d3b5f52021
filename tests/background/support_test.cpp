// The grounded-person filter against its reference twin, and its two defining cases.
#include <gtest/gtest.h>

#include <random>

#include "background/support.hpp"

using namespace cellguard;
using namespace cellguard::background;

TEST(SupportFilter, MatchesReferenceOnRandomGrids) {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 40; ++trial) {
    std::uniform_int_distribution<int> dim(3, 90);
    const GridGeometry g(Vec3d::Zero(), Vec3d(dim(rng), dim(rng), 12) * 0.05, 0.05);
    PeopleConfig people;
    people.max_reach_m = std::uniform_real_distribution<double>(0.05, 0.8)(rng);
    people.foot_height_m = std::uniform_real_distribution<double>(0.05, 0.3)(rng);
    BitGrid feet(g), unobserved(g);
    std::bernoulli_distribution sparse(0.01), dense(0.4);
    for (int z = 0; z < g.nz(); ++z)
      for (int y = 0; y < g.ny(); ++y)
        for (int x = 0; x < g.nx(); ++x) {
          if (sparse(rng)) feet.set(x, y, z);
          if (dense(rng)) unobserved.set(x, y, z);
        }
    BitGrid fast = unobserved, ref = unobserved;
    SupportFilter f(g, people);
    f.apply(feet, fast);
    support_filter_reference(feet, people, ref);
    ASSERT_EQ(fast, ref) << "trial " << trial;
  }
}

TEST(SupportFilter, KeepsSpaceWithinReachOfAPossibleFootOnly) {
  const GridGeometry g(Vec3d(-2, -2, 0), Vec3d(2, 2, 1.8), 0.05);
  PeopleConfig people;  // foot 0.3 m, reach 1.2 m
  BitGrid feet(g), unobserved(g);
  unobserved.fill_all();
  feet.set(g.voxel_of(Vec3d(0, 0, 0.1)));  // one possible foot at the centre
  SupportFilter f(g, people);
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
  SupportFilter f(g, people);
  f.apply(possible, fast);
  support_filter_reference(possible, people, ref);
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
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const GridGeometry g(Vec3d::Zero(), Vec3d(30, 25, 14) * 0.05, 0.05);
    PeopleConfig people;
    people.max_reach_m = std::uniform_real_distribution<double>(0.05, 0.8)(rng);
    people.foot_height_m = std::uniform_real_distribution<double>(0.05, 0.2)(rng);
    people.max_body_path_m = std::uniform_real_distribution<double>(0.05, 1.0)(rng);
    BitGrid feet(g), unobserved(g);
    std::bernoulli_distribution sparse(0.02), dense(0.6);
    for (int z = 0; z < g.nz(); ++z)
      for (int y = 0; y < g.ny(); ++y)
        for (int x = 0; x < g.nx(); ++x) {
          if (sparse(rng)) feet.set(x, y, z);
          if (dense(rng)) unobserved.set(x, y, z);
        }
    BitGrid fast = unobserved, ref = unobserved;
    SupportFilter f(g, people);
    f.apply(feet, fast);
    support_filter_reference(feet, people, ref);
    ASSERT_EQ(fast, ref) << "trial " << trial;
  }
}
