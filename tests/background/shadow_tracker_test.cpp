#include "background/shadow_tracker.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "background/support.hpp"
#include "background/synthetic_cell.hpp"

namespace cellguard::background {
namespace {

using testing::ArmPose;
using testing::CellFrame;
using testing::Person;
using testing::SyntheticCell;

constexpr double kDt = 0.05;  // 20 Hz cycle: k = ceil(1.6 * 0.05 / 0.05) = 2 voxels

// The layers the tracker keeps P in: from the first foot layer up (below it lies the floor's
// hit band, where P never is).
void clear_band(const WorkcellConfig& cfg, BitGrid& g) {
  for (int z = 0; z < first_foot_layer(cfg.people, cfg.grid()); ++z)
    for (int y = 0; y < g.geometry().ny(); ++y)
      for (int x = 0; x < g.geometry().nx(); ++x) g.reset(x, y, z);
}

struct Fixture {
  WorkcellConfig cfg = default_workcell();
  SyntheticCell cell{cfg};
  BackgroundModel model;
  RobotRemovalMask removal{cfg};
  ShadowTracker tracker{cfg};
  Foreground fg{cfg.grid()};
  BitGrid mask{cfg.grid()};
  Fixture() {
    BackgroundLearner learner(cfg);
    const auto f = cell.frame(ArmPose{0.0, true});
    for (int i = 0; i < 10; ++i) learner.add_frame(f.occupied, f.free);
    model = learner.finish(cell.robot_moving(ArmPose{0.0, true}), cell.robot_fixed());
  }
  void step(const CellFrame& f) {
    removal.build(f.robot, mask);
    tracker.update(model, f.occupied, f.free, f.unknown, mask, kDt, fg);
  }
  BitGrid behind_screen() const {
    BitGrid b(cfg.grid());
    testing::set_box(b, SyntheticCell::behind_screen_lo(), SyntheticCell::behind_screen_hi());
    return b;
  }
  // Foreground outside the screen's hidden space (which is rightly foreground all along).
  int64_t largest_outside_screen(const BitGrid& fg_all) const {
    BitGrid rest(fg_all);
    rest.and_not(behind_screen());
    return testing::largest_component(rest);
  }
};

// (a) The arm swings a full turn, lowered (casting a shadow of 72 voxels outside the
// removal margin), with nobody present: no foreground component of N_p voxels or more
// appears, although the paper's untracked foreground has the whole shadow in it.
TEST(ShadowTracker, RobotMovingAloneMakesNoForegroundBlob) {
  Fixture t;
  const int n_p = t.cfg.people.min_blob_voxels;
  t.step(t.cell.frame(ArmPose{0.0, true}));
  int64_t largest_tracked = 0, largest_untracked = 0;
  for (int i = 0; i <= 64; ++i) {
    t.step(t.cell.frame(ArmPose{2 * std::numbers::pi * i / 64, false}));
    largest_tracked = std::max(largest_tracked, t.largest_outside_screen(t.fg.all));
    largest_untracked = std::max(largest_untracked, t.largest_outside_screen(t.tracker.untracked().all));
  }
  EXPECT_LT(largest_tracked, n_p);
  EXPECT_EQ(largest_tracked, 0);
  EXPECT_GE(largest_untracked, 50);  // the problem the tracker solves
  EXPECT_EQ(t.tracker.last_dilation_vox(), 2);
}

// (b) An object of 18 voxels (a forearm) moves at 1 m/s under the arm into its shadow,
// where no sensor sees it; it stays foreground for as long as it stays there.
TEST(ShadowTracker, PersonWalkingIntoTheRobotShadowStaysForeground) {
  Fixture t;
  const ArmPose pose{0.0, false};
  t.step(t.cell.frame(ArmPose{0.0, true}));
  t.step(t.cell.frame(pose));
  const BitGrid shadow = t.cell.shadow(pose);
  for (int cycle = 0; cycle < 30; ++cycle) {
    const int a = std::max(47, 58 - cycle);
    BitGrid body(t.cfg.grid());
    testing::set_box(body, {a, 39, 19}, {a + 2, 41, 20});
    CellFrame f = t.cell.frame(pose);
    BitGrid hidden(body), seen(body);
    hidden &= shadow;
    seen.and_not(shadow);
    f.occupied |= seen;
    f.unknown |= hidden;
    f.free.and_not(body);
    t.step(f);
    BitGrid want(body);
    want.and_not(t.mask);
    ASSERT_EQ(t.fg.all.count_and(want), want.count()) << "cycle " << cycle << " x " << a;
    if (a == 47) {
      ASSERT_EQ(t.fg.observed.count_and(body), 0);  // wholly hidden now
    }
  }
  EXPECT_GE(t.fg.unobserved.count_and(shadow), 18);
}

// (c) A person standing behind the screen at start-up, invisible to every sensor, stays
// foreground while the robot works.
TEST(ShadowTracker, PersonHiddenBehindTheScreenAtStartUpStaysForeground) {
  Fixture t;
  const Person hidden{{63, 10, 1}, {68, 15, 30}, true};
  BitGrid body(t.cfg.grid());
  testing::set_box(body, hidden.lo, hidden.hi);
  clear_band(t.cfg, body);
  ASSERT_GT(body.count(), 0);
  for (int i = 0; i <= 40; ++i) {
    t.step(t.cell.frame(ArmPose{0.1 * i, i == 0}, {hidden}));
    ASSERT_EQ(t.fg.unobserved.count_and(body), body.count()) << "cycle " << i;
  }
}

// A visible person leaves: what they occupied is seen free again and stops being
// possible; the arm's shadow they were never near never becomes foreground.
TEST(ShadowTracker, PossibleSpaceIsClearedWhenSeenFree) {
  Fixture t;
  const Person person{{20, 60, 1}, {25, 65, 34}};
  t.step(t.cell.frame(ArmPose{0.0, false}, {person}));  // start-up: the shadow is possible
  BitGrid shadow = t.cell.shadow(ArmPose{0.0, false});
  shadow.and_not(t.mask);
  EXPECT_EQ(t.fg.unobserved.count_and(shadow), shadow.count());
  t.step(t.cell.frame(ArmPose{0.0, true}, {person}));  // arm up: the shadow is seen free
  t.step(t.cell.frame(ArmPose{0.0, false}, {person}));  // arm down again: a fresh shadow
  EXPECT_EQ(t.fg.unobserved.count_and(shadow), 0);
  BitGrid body(t.cfg.grid());
  testing::set_box(body, person.lo, person.hi);
  EXPECT_GT(t.fg.all.count_and(body), 0);
  for (int i = 0; i < 3; ++i) t.step(t.cell.frame(ArmPose{0.0, false}));  // person gone
  EXPECT_FALSE(t.fg.all.intersects(body));
  EXPECT_FALSE(t.tracker.possible_people().intersects(body));
}

// A blind corridor opens at the x_min face (space seen free before): possible-person
// space grows into it from the face at exactly k voxels per cycle, not faster.
TEST(ShadowTracker, PossibleSpaceEntersFromTheAccessFacesAtHumanSpeed) {
  Fixture t;
  t.step(t.cell.frame(ArmPose{0.0, true}));
  for (int n = 1; n <= 6; ++n) {
    CellFrame f = t.cell.frame(ArmPose{0.0, true});
    BitGrid corridor(t.cfg.grid());
    testing::set_box(corridor, {0, 70, 1}, {30, 74, 5});
    f.unknown |= corridor;
    f.free.and_not(corridor);
    t.step(f);
    for (int x = 0; x <= 30; ++x)
      ASSERT_EQ(t.fg.unobserved.test(x, 72, 3), x <= 2 * n) << "cycle " << n << " x " << x;
  }
}

// Pruning: a startup shadow too small to hold a person (fewer than N_p voxels) is dropped.
TEST(ShadowTracker, TinyShadowsTouchingTheRobotArePruned) {
  Fixture t;
  CellFrame f = t.cell.frame(ArmPose{0.0, true});
  BitGrid tiny(t.cfg.grid());
  testing::set_box(tiny, {40, 40, 38}, {41, 41, 39});  // 2x2x2 unknown above the raised arm
  f.unknown |= tiny;
  f.free.and_not(tiny);
  t.step(f);
  BitGrid outside(tiny);
  outside.and_not(t.mask);
  ASSERT_GT(outside.count(), 0);
  EXPECT_FALSE(t.fg.all.intersects(tiny));
  EXPECT_EQ(t.tracker.last_pruned_voxels(), outside.count());
  EXPECT_TRUE(t.tracker.untracked().all.intersects(tiny));
}

TEST(ShadowTracker, BadTimeStepResetsToTheConservativeStart) {
  Fixture t;
  t.step(t.cell.frame(ArmPose{0.0, true}));
  const CellFrame f = t.cell.frame(ArmPose{0.0, false});
  t.removal.build(f.robot, t.mask);
  t.tracker.update(t.model, f.occupied, f.free, f.unknown, t.mask, std::nan(""), t.fg);
  BitGrid conservative = t.tracker.untracked().all;
  clear_band(t.cfg, conservative);
  BitGrid all = t.fg.all;
  clear_band(t.cfg, all);  // observed foreground in the band is still reported as observed
  EXPECT_EQ(all, conservative);
}

}  // namespace
}  // namespace cellguard::background
