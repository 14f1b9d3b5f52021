#include "people/tracker.hpp"

#include <gtest/gtest.h>

namespace cellguard::people {
namespace {

Component at(double x, double y) {
  Component c;
  c.centroid_m = {x, y, 1.0};
  c.voxel_count = 100;
  return c;
}

TEST(Tracker, KeepsIdsOfPeopleWalkingAndStartsNewOnes) {
  Tracker t(0.8);
  std::vector<Component> cs = {at(0, 0), at(2, 0)};
  t.update(0.0, cs);
  EXPECT_EQ(cs[0].track_id, 0);
  EXPECT_EQ(cs[1].track_id, 1);
  // Both walk 8 cm per cycle for a while; the component order flips halfway.
  for (int k = 1; k <= 20; ++k) {
    std::vector<Component> next = {at(0.08 * k, 0), at(2 - 0.08 * k, 0.5)};
    if (k > 10) std::swap(next[0], next[1]);
    t.update(0.05 * k, next);
    const Component& a = k > 10 ? next[1] : next[0];
    const Component& b = k > 10 ? next[0] : next[1];
    EXPECT_EQ(a.track_id, 0) << "cycle " << k;
    EXPECT_EQ(b.track_id, 1) << "cycle " << k;
  }
  ASSERT_EQ(t.tracks().size(), 2u);
  EXPECT_DOUBLE_EQ(t.tracks()[0].first_seen_s, 0.0);
  // A jump beyond the gate is a new person; the lost track ends.
  std::vector<Component> jump = {at(-1.5, -1.5)};
  t.update(1.1, jump);
  EXPECT_EQ(jump[0].track_id, 2);
  ASSERT_EQ(t.tracks().size(), 1u);
  // Ids are never reused.
  std::vector<Component> none;
  t.update(1.15, none);
  std::vector<Component> back = {at(0, 0)};
  t.update(1.2, back);
  EXPECT_EQ(back[0].track_id, 3);
}

TEST(Tracker, ClosestPairWinsWhenTwoComponentsCompete) {
  Tracker t(0.8);
  std::vector<Component> cs = {at(0, 0)};
  t.update(0.0, cs);
  // The person splits (an arm detaches): the nearer part keeps the id.
  std::vector<Component> split = {at(0.5, 0), at(0.1, 0)};
  t.update(0.05, split);
  EXPECT_EQ(split[1].track_id, 0);
  EXPECT_EQ(split[0].track_id, 1);
}

TEST(Tracker, RejectsNonPositiveGate) { EXPECT_THROW(Tracker(0.0), std::invalid_argument); }

}  // namespace
}  // namespace cellguard::people
