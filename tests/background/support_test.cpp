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
