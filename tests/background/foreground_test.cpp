#include "background/foreground.hpp"

#include <gtest/gtest.h>

#include "background/synthetic_cell.hpp"

namespace cellguard::background {
namespace {

using testing::ArmPose;
using testing::Person;
using testing::SyntheticCell;

struct Fixture {
  WorkcellConfig cfg = testbed_workcell();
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
  // The part inside the screen's shadow, above the floor's hit band (layers 0-1 are the floor).
  testing::set_box(body, {63, 10, t.model.floor_layers()}, {68, 15, 30});
  EXPECT_EQ(t.fg.unobserved.count_and(body), body.count());
  EXPECT_FALSE(t.fg.observed.intersects(body));
  BitGrid feet(t.cfg.grid());
  testing::set_box(feet, hidden.lo, {68, 15, t.model.floor_layers() - 1});
  EXPECT_FALSE(t.fg.all.intersects(feet));
}

TEST(ComputeForeground, OccupiedWallsBlockAccessEveryCycle) {
  Fixture t;
  // A new closed crate (foreground) in the open: its inside is unknown and sealed by occupied
  // voxels now, so it is inaccessible this cycle and no part of the foreground.
  auto f = t.cell.frame(ArmPose{});
  const Vec3i lo{48, 52, 3}, hi{56, 60, 10};
  BitGrid inside(t.cfg.grid()), walls(t.cfg.grid());
  testing::set_box(walls, lo, hi);
  testing::set_box(inside, lo + Vec3i::Ones(), hi - Vec3i::Ones());
  walls.and_not(inside);
  f.occupied |= walls;
  f.free.and_not(walls);
  f.free.and_not(inside);
  f.unknown.and_not(walls);
  f.unknown |= inside;
  t.removal.build(f.robot, t.mask);
  compute_foreground(t.model, f.occupied, f.unknown, t.mask, t.buffers, t.fg);
  EXPECT_FALSE(t.fg.unobserved.intersects(inside));
  EXPECT_TRUE(t.fg.observed.test(hi.x(), 55, 6));  // the crate's walls are observed foreground
  // One voxel of the wall missing (unknown now): the inside is reachable, so foreground.
  f.occupied.reset(hi.x(), 55, 6);
  f.unknown.set(hi.x(), 55, 6);
  compute_foreground(t.model, f.occupied, f.unknown, t.mask, t.buffers, t.fg);
  EXPECT_EQ(t.fg.unobserved.count_and(inside), inside.count());
}

// An occupied reading right next to a static surface is as likely the surface's own noise:
// it is unknown (possibly a person where one could have got to), never an observed person.
// The same reading away from every surface is observed foreground.
TEST(ComputeForeground, ReadingsInTheSurfaceShellAreUnknownNotObserved) {
  Fixture t;
  auto f = t.cell.frame(ArmPose{});
  const Vec3i near_screen{59, 20, 10}, in_the_open{50, 55, 10};
  ASSERT_TRUE(t.model.surface_shell().test(near_screen));
  ASSERT_FALSE(t.model.surface_shell().test(in_the_open));
  for (const Vec3i& v : {near_screen, in_the_open}) {
    f.occupied.set(v);
    f.free.reset(v.x(), v.y(), v.z());
  }
  t.removal.build(f.robot, t.mask);
  compute_foreground(t.model, f.occupied, f.unknown, t.mask, t.buffers, t.fg);
  EXPECT_FALSE(t.fg.observed.test(near_screen));
  EXPECT_TRUE(t.fg.unobserved.test(near_screen));  // accessible from the open side
  EXPECT_TRUE(t.fg.observed.test(in_the_open));
  EXPECT_FALSE(t.fg.unobserved.test(in_the_open));
}

// The floor's hit band (the model's floor layers): never foreground, and nobody moves through it.
TEST(ComputeForeground, FloorLayersAreNeverForegroundAndNotPassable) {
  Fixture t;
  auto f = t.cell.frame(ArmPose{});
  f.occupied.set(50, 55, 1);  // noise in the band
  f.free.reset(50, 55, 1);
  f.occupied.set(50, 55, 3);  // above it: observed
  f.free.reset(50, 55, 3);
  t.removal.build(f.robot, t.mask);
  ASSERT_EQ(t.model.floor_layers(), 2);  // people.floor_clearance_m 0.1 m at 5 cm
  compute_foreground(t.model, f.occupied, f.unknown, t.mask, t.buffers, t.fg);
  EXPECT_FALSE(t.fg.observed.test(50, 55, 1));
  EXPECT_TRUE(t.fg.observed.test(50, 55, 3));
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < t.cfg.grid().ny(); ++y)
      for (int x = 0; x < t.cfg.grid().nx(); ++x) {
        ASSERT_FALSE(t.buffers.passable.test(x, y, z));
        ASSERT_FALSE(t.fg.all.test(x, y, z));
      }
}

}  // namespace
}  // namespace cellguard::background
