#include "background/foreground.hpp"

#include <gtest/gtest.h>

#include "background/synthetic_cell.hpp"

namespace cellguard::background {
namespace {

using testing::ArmPose;
using testing::Person;
using testing::SyntheticCell;

struct Fixture {
  WorkcellConfig cfg = default_workcell();
  SyntheticCell cell{cfg};
  BackgroundModel model;
  RobotRemovalMask removal{cfg};
  ForegroundBuffers buffers{cfg.grid()};
  Foreground fg{cfg.grid()};
  BitGrid mask{cfg.grid()};
  Fixture() {
    BackgroundLearner learner(cfg);
    const auto f = cell.frame(ArmPose{});
    for (int i = 0; i < 10; ++i) learner.add_frame(f.occupied, f.free);
    model = learner.finish(cell.robot_moving(ArmPose{}), cell.robot_fixed());
  }
  void run(const ArmPose& pose, const std::vector<Person>& people) {
    const auto f = cell.frame(pose, people);
    removal.build(f.robot, mask);
    compute_foreground(model, f.occupied, f.unknown, mask, buffers, fg);
  }
};

TEST(ComputeForeground, EmptyCellHasOnlyTheScreenShadowAndTheArmShadow) {
  Fixture t;
  t.run(ArmPose{}, {});
  EXPECT_FALSE(t.fg.observed.any());
  // Behind the screen: accessible unknown, i.e. foreground (a person could stand there).
  EXPECT_TRUE(t.fg.unobserved.test(65, 20, 10));
  EXPECT_FALSE(t.fg.unobserved.test(15, 15, 4));  // inside the closed box: background
  // The arm's own shadow outside the removal margin is accessible unknown, too: this is
  // the self-occlusion the ShadowTracker deals with.
  BitGrid arm_shadow = t.cell.shadow(ArmPose{});
  arm_shadow.and_not(t.mask);
  EXPECT_GT(arm_shadow.count(), 0);
  EXPECT_EQ(t.fg.unobserved.count_and(arm_shadow), arm_shadow.count());
  BitGrid all(t.fg.observed);
  all |= t.fg.unobserved;
  EXPECT_EQ(all, t.fg.all);
}

TEST(ComputeForeground, RobotIsRemovedAPersonNextToItIsNot) {
  Fixture t;
  const ArmPose pose{0.5, false};
  // A person standing at 10 cm (2 voxels) from the column's side; the removal margin is 6 cm.
  const Person person{{30, 38, 1}, {35, 43, 34}};
  t.run(pose, {person});
  EXPECT_FALSE(t.fg.all.intersects(t.cell.robot(pose)));
  EXPECT_TRUE(t.fg.observed.test(35, 40, 20));  // the person's face towards the robot
  EXPECT_TRUE(t.fg.observed.test(30, 40, 20));
  BitGrid body(t.cfg.grid());
  testing::set_box(body, person.lo, person.hi);
  const int64_t seen = t.fg.observed.count_and(body);
  EXPECT_GT(seen, 500);
}

TEST(ComputeForeground, HiddenPersonBehindTheScreenIsUnobservedForeground) {
  Fixture t;
  const Person hidden{{63, 10, 1}, {68, 15, 34}, true};  // invisible to every sensor
  t.run(ArmPose{}, {hidden});
  BitGrid body(t.cfg.grid());
  testing::set_box(body, hidden.lo, {68, 15, 30});  // the part inside the screen's shadow
  EXPECT_EQ(t.fg.unobserved.count_and(body), body.count());
  EXPECT_FALSE(t.fg.observed.intersects(body));
}

TEST(ComputeForeground, OccupiedWallsBlockAccessEveryCycle) {
  Fixture t;
  // A person standing in a doorway-like gap is fine; here we close the screen's ends with
  // two new (foreground) panels so the space behind it is sealed now: still unobserved
  // foreground? No: sealed by occupied voxels, it is inaccessible this cycle.
  auto f = t.cell.frame(ArmPose{});
  testing::set_box(f.occupied, {61, 4, 0}, {72, 4, 31});
  testing::set_box(f.occupied, {61, 31, 0}, {72, 31, 31});
  testing::set_box(f.occupied, {71, 5, 0}, {71, 30, 31});
  testing::set_box(f.occupied, {61, 5, 31}, {70, 30, 31});
  f.unknown.and_not(f.occupied);
  t.removal.build(f.robot, t.mask);
  compute_foreground(t.model, f.occupied, f.unknown, t.mask, t.buffers, t.fg);
  EXPECT_FALSE(t.fg.unobserved.test(65, 20, 10));
  EXPECT_TRUE(t.fg.observed.test(71, 20, 10));  // the new panels are observed foreground
}

}  // namespace
}  // namespace cellguard::background
