#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "eval/accuracy.hpp"

namespace cellguard::eval {
namespace {

std::vector<Vec3i> random_set(std::mt19937& rng, int n, int extent) {
  std::uniform_int_distribution<int> c(0, extent - 1);
  std::vector<Vec3i> s;
  for (int i = 0; i < n; ++i) s.emplace_back(c(rng), c(rng), c(rng));
  return s;
}

TEST(PaperScore, MatchesThePaperFormula) {
  EXPECT_DOUBLE_EQ(paper_score(0.0), 1.0);
  EXPECT_NEAR(paper_score(1.0), 0.95, 1e-12);  // "one voxel away is 95 % as good"
  EXPECT_NEAR(paper_score(2.0), std::exp(std::log(0.95) * 16.0), 1e-12);
  EXPECT_NEAR(paper_score(std::sqrt(2.0)), std::exp(std::log(0.95) * 4.0), 1e-12);
  EXPECT_EQ(paper_score(INFINITY), 0.0);
}

// The exact EDT agrees with brute force on many random sparse and dense sets, including
// elongated boxes and far-apart sets.
TEST(NearestDistance, ExactTransformMatchesBruteForce) {
  std::mt19937 rng(7);
  for (int rep = 0; rep < 300; ++rep) {
    const int extent = 2 + int(rng() % 20);
    auto a = random_set(rng, 1 + int(rng() % 60), extent);
    auto b = random_set(rng, 1 + int(rng() % 60), extent);
    if (rep % 5 == 0)
      for (auto& v : b) v += Vec3i(40, -3, int(rng() % 7));  // far apart
    const auto fast = nearest_dist2(a, b);
    const auto ref = nearest_dist2_reference(a, b);
    ASSERT_EQ(fast.size(), ref.size());
    for (size_t i = 0; i < fast.size(); ++i) ASSERT_NEAR(fast[i], ref[i], 1e-9) << "rep " << rep << " i " << i;
    ASSERT_NEAR(accuracy(a, b), accuracy_reference(a, b), 1e-12);
  }
}

TEST(Accuracy, EmptySetConventionsAndIdentity) {
  const std::vector<Vec3i> none;
  const std::vector<Vec3i> one = {Vec3i(1, 2, 3)};
  EXPECT_EQ(accuracy(none, one), 1.0);
  EXPECT_EQ(accuracy(one, none), 0.0);
  EXPECT_EQ(accuracy(one, one), 1.0);
  const FpFn r = paper_fp_fn(none, one);
  EXPECT_EQ(r.false_positive, 0.0);
  EXPECT_EQ(r.false_negative, 1.0);
}

// A slab shifted by one voxel scores 0.95 everywhere: 5 % FP and FN; by two voxels 1 - 0.95^16.
TEST(Accuracy, ShiftedSlab) {
  std::vector<Vec3i> model, one, two;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) {
      model.emplace_back(x, y, 5);
      one.emplace_back(x, y, 6);
      two.emplace_back(x, y, 7);
    }
  const FpFn r1 = paper_fp_fn(one, model);
  EXPECT_NEAR(r1.false_positive, 0.05, 1e-12);
  EXPECT_NEAR(r1.false_negative, 0.05, 1e-12);
  const FpFn r2 = paper_fp_fn(two, model);
  EXPECT_NEAR(r2.false_positive, 1.0 - std::pow(0.95, 16.0), 1e-12);
}

// Extra sensor voxels far from the model raise FP only; missing model voxels raise FN only.
TEST(Accuracy, FalsePositivesAndNegativesSeparate) {
  std::vector<Vec3i> model;
  for (int x = 0; x < 10; ++x) model.emplace_back(x, 0, 0);
  std::vector<Vec3i> sensor = model;
  sensor.emplace_back(0, 20, 0);  // one stray voxel of 11
  FpFn r = paper_fp_fn(sensor, model);
  EXPECT_NEAR(r.false_positive, 1.0 / 11.0, 1e-9);
  EXPECT_NEAR(r.false_negative, 0.0, 1e-12);
  sensor.assign(model.begin(), model.begin() + 5);  // the half x < 5 seen
  r = paper_fp_fn(sensor, model);
  EXPECT_NEAR(r.false_positive, 0.0, 1e-12);
  // x = 5..9 are 1..5 voxels from the seen half.
  double expected = 0;
  for (int d = 1; d <= 5; ++d) expected += 1.0 - paper_score(d);
  EXPECT_NEAR(r.false_negative, expected / 10.0, 1e-12);
}

}  // namespace
}  // namespace cellguard::eval
