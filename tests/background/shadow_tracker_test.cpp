#include "background/shadow_tracker.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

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
  WorkcellConfig cfg = testbed_workcell();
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

// Property: people enter through the x_min access face after an empty-cell start and walk at up
// to people.max_speed_m_s to random places, also right next to the box and the screen (in the
// background's surface shell), while the arm swings lowered; every cycle each voxel of their
// body is seen occupied or hidden (unknown) at random. Every body voxel that is not the floor,
// static structure or the robot's removal mask is foreground in every cycle.
TEST(ShadowTracker, RandomPeopleWalkingAtMaxSpeedAreAlwaysForeground) {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double step_vox = 1.6 * kDt / 0.05;  // max speed per cycle, in voxels
  int64_t checked = 0, in_shell = 0;
  for (int trial = 0; trial < 12; ++trial) {
    Fixture t;
    t.step(t.cell.frame(ArmPose{0.0, true}));
    t.tracker.assume_empty_cell();
    // Two people of 6 x 6 x 34 voxels (0.3 x 0.3 x 1.7 m), starting just outside x_min.
    struct Walker { Vec2d at, target; };
    std::vector<Walker> people(2);
    auto pick = [&] {  // anywhere at least 0.85 m (in x or y) from the robot's column axis
      for (;;) {
        const Vec2d p(1 + 72 * u(rng), 1 + 72 * u(rng));
        if (std::abs(p.x() + 3 - 40) > 17 || std::abs(p.y() + 3 - 40) > 17) return p;
      }
    };
    for (auto& w : people) w = {Vec2d(-6, 5 + 65 * u(rng)), pick()};  // just outside
    auto box_of = [](const Vec2d& at) {
      return std::pair<Vec3i, Vec3i>{Vec3i(int(std::floor(at.x())), int(std::floor(at.y())), 1),
                                     Vec3i(int(std::floor(at.x())) + 5, int(std::floor(at.y())) + 5, 34)};
    };
    auto overlaps_static = [&](const Vec2d& at) {
      const auto [lo, hi] = box_of(at);
      for (int z = t.model.floor_layers(); z <= hi.z(); ++z)
        for (int y = std::max(0, lo.y()); y <= std::min(79, hi.y()); ++y)
          for (int x = std::max(0, lo.x()); x <= std::min(79, hi.x()); ++x)
            if (t.model.background().test(x, y, z)) return true;
      return false;
    };
    for (int cycle = 0; cycle < 50; ++cycle) {
      const ArmPose pose{0.15 * cycle, false};
      CellFrame f = t.cell.frame(pose);
      BitGrid want(t.cfg.grid());
      for (auto& w : people) {
        const Vec2d d = w.target - w.at;
        const double len = d.norm();
        const Vec2d next = len <= step_vox ? w.target : Vec2d(w.at + d * (step_vox * u(rng) / len));
        if (!overlaps_static(next)) w.at = next;  // bodies do not walk through structure
        if (len <= step_vox || overlaps_static(next)) w.target = pick();
        const auto [lo, hi] = box_of(w.at);
        for (int z = lo.z(); z <= hi.z(); ++z)
          for (int y = std::max(0, lo.y()); y <= std::min(79, hi.y()); ++y)
            for (int x = std::max(0, lo.x()); x <= std::min(79, hi.x()); ++x) {
              if (u(rng) < 0.5) f.occupied.set(x, y, z);
              else f.unknown.set(x, y, z);
              f.free.reset(x, y, z);
              want.set(x, y, z);
            }
      }
      f.unknown.and_not(f.occupied);
      t.step(f);
      want.and_not(t.model.background());  // the floor's hit band and static structure
      want.and_not(t.mask);
      BitGrid lost(want);
      lost.and_not(t.fg.all);
      ASSERT_FALSE(lost.any()) << "trial " << trial << " cycle " << cycle << ": " << lost.count() << " of "
                               << want.count() << " body voxels are not foreground";
      checked += want.count();
      in_shell += want.count_and(t.model.surface_shell());
    }
  }
  EXPECT_GT(checked, 12 * 50 * 1000);
  EXPECT_GT(in_shell, 0) << "the walks must also touch surfaces";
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

// Seed gate: a speck of observed noise beside a pocket no sensor sees free, far from every
// possible person, seeds nothing (without the gate it would fill the pocket for good); the
// same speck next to an access face, where someone may be, does seed.
TEST(ShadowTracker, ObservedNoiseFarFromEveryPossiblePersonSeedsNothing) {
  for (bool gated : {true, false}) {
    for (bool at_face : {false, true}) {
      Fixture t;
      ShadowTrackerOptions o{t.cfg.people.max_speed_m_s, t.cfg.people.min_blob_voxels, true,
                             gated ? kHiddenLayer_m + t.cfg.safety.robot_margin_m : 0.0};
      t.tracker = ShadowTracker(t.cfg.grid(), o);
      t.step(t.cell.frame(ArmPose{0.0, true}));
      t.tracker.assume_empty_cell();
      // Every face but the floor is an access face in the testbed cell; (22..28, 45..50) lies
      // more than 1 m from all of them, x = 3 lies next to x_min.
      const int x0 = at_face ? 3 : 22;
      ASSERT_GT(22, t.tracker.last_dilation_vox() + t.tracker.seed_gate_vox());
      BitGrid pocket(t.cfg.grid()), speck(t.cfg.grid());
      testing::set_box(pocket, {x0, 45, 3}, {x0 + 5, 50, 8});     // 6 x 6 x 6, never seen free
      testing::set_box(speck, {x0 + 6, 47, 5}, {x0 + 6, 48, 6});  // 4 voxels beside it, once
      for (int cycle = 0; cycle < 8; ++cycle) {
        CellFrame f = t.cell.frame(ArmPose{0.0, true});
        f.unknown |= pocket;
        f.free.and_not(pocket);
        if (cycle == 0) {
          f.occupied |= speck;
          f.free.and_not(speck);
          f.unknown.and_not(speck);
        }
        t.step(f);
      }
      const bool expect_seeded = !gated || at_face;
      EXPECT_EQ(t.fg.unobserved.count_and(pocket) > 0, expect_seeded) << "gated " << gated << " at face " << at_face;
    }
  }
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
