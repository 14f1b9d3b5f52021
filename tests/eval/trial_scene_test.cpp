// The detection campaign's scenes (src/eval/trial_scene.cpp), without simulating: where
// trials start and stop, and what the occluded layout adds. The campaign itself runs in
// eval_quick_test.cpp.
#include "eval/trial_scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/scenario.hpp"

namespace cellguard::eval {
namespace {

const FixtureConfig* find_fixture(const WorkcellConfig& w, const std::string& id) {
  for (const auto& f : w.fixtures)
    if (f.id == id) return &f;
  return nullptr;
}

// Is a point of the straight path start -> stop within r of a box footprint (xy)?
double clearance_m(const Vec2d& a, const Vec2d& b, const Vec2d& lo, const Vec2d& hi) {
  double best = 1e9;
  for (int i = 0; i <= 200; ++i) {
    const Vec2d p = a + (b - a) * (i / 200.0);
    best = std::min(best, (p - p.cwiseMax(lo).cwiseMin(hi)).norm());
  }
  return best;
}

TEST(TrialScene, TheOpenLayoutIsTheDefaultSceneWithoutItsPeople) {
  const sim::Scenario def = sim::default_scenario();
  const sim::Scenario open = layout_scenario(def, false);
  EXPECT_TRUE(open.people.empty());
  EXPECT_EQ(open.objects.size(), def.objects.size());
  EXPECT_EQ(open.workcell.fixtures.size(), def.workcell.fixtures.size());
  EXPECT_EQ(entry_face(open.workcell), AccessFace::x_max);
}

// The occluded layout's cabinet is declared, and the workcell text says so too (recordings
// store that text; replaying it must give the same config).
TEST(TrialScene, TheOccludedLayoutDeclaresItsCabinetInTheWorkcellText) {
  const sim::Scenario def = sim::default_scenario();
  const sim::Scenario occ = layout_scenario(def, true);
  ASSERT_EQ(occ.workcell.fixtures.size(), def.workcell.fixtures.size() + 1);
  const FixtureConfig* cab = find_fixture(occ.workcell, "cabinet");
  ASSERT_NE(cab, nullptr);
  EXPECT_NEAR(cab->at_m.x() + 0.5 * cab->size_m.x(), def.workcell.bounds_max_m.x(), 1e-9) << "flush with x_max";
  EXPECT_NEAR(cab->at_m.y() - 0.5 * cab->size_m.y(), def.workcell.bounds_min_m.y(), 1e-9) << "at one end of it";
  EXPECT_EQ(std::count_if(occ.objects.begin(), occ.objects.end(), [](const auto& o) { return o.id == "cabinet"; }), 1);
  const WorkcellConfig reread = load_workcell_text(occ.workcell.source_text, "reread", occ.workcell.base_dir);
  ASSERT_NE(find_fixture(reread, "cabinet"), nullptr);
  EXPECT_EQ(reread.sensors.size(), def.workcell.sensors.size());
  EXPECT_EQ(reread.access_faces, def.workcell.access_faces);
  EXPECT_EQ(reread.people.floor_clearance_m, def.workcell.people.floor_clearance_m);
}

// Every drawn trial comes in from beyond the entry face, stops around the robot base on that
// side, inside the cell, and its straight path keeps clear of the cabinet and the fixtures
// its object would meet.
TEST(TrialScene, TrialsComeInThroughTheEntryFaceAndStopAroundTheRobot) {
  const sim::Scenario occ = layout_scenario(sim::default_scenario(), true);
  const WorkcellConfig& w = occ.workcell;
  const Vec2d base = w.robots.at(0).T_world_base.translation().head<2>();
  int index = 0;
  for (TestObject obj : {TestObject::body, TestObject::arm, TestObject::human})
    for (int speed_class : {0, 1})
      for (int i = 0; i < 40; ++i, ++index) {
        const TrialSpec t = sample_trial(occ, obj, speed_class, true, 1.6, index, 1000 + uint64_t(index));
        SCOPED_TRACE(describe(t));
        EXPECT_GT(t.start_m.x(), w.bounds_max_m.x()) << "starts outside the cell, beyond x_max";
        EXPECT_GT(t.start_m.y(), w.bounds_min_m.y());
        EXPECT_LT(t.start_m.y(), w.bounds_max_m.y());
        const Vec2d from_base = t.stop_m - base;
        EXPECT_GE(from_base.x(), std::cos(80.0 * M_PI / 180.0) * from_base.norm() - 1e-9)
            << "stops on the entry face's side of the robot";
        EXPECT_GE(from_base.norm(), 0.15 - 1e-9);
        EXPECT_LE(from_base.norm(), 1.0 + 1e-9);
        EXPECT_GT(t.move_start_s, w.safety.resume_hold_s) << "sets off after the start-up hold";
        EXPECT_GT(t.duration_s, t.move_start_s + (t.stop_m - t.start_m).norm() / t.speed_m_s);
        if (speed_class == 0)
          EXPECT_LE(t.speed_m_s, 1.6);
        else
          EXPECT_GE(t.speed_m_s, 1.6);
        if (obj != TestObject::arm) {
          const FixtureConfig* cab = find_fixture(w, "cabinet");
          const Vec2d lo = cab->at_m.head<2>() - 0.5 * cab->size_m.head<2>();
          const Vec2d hi = cab->at_m.head<2>() + 0.5 * cab->size_m.head<2>();
          const double r = obj == TestObject::body ? 0.10 : 0.3;
          EXPECT_GE(clearance_m(t.start_m, t.stop_m, lo, hi), r) << "the path meets the cabinet";
        }
      }
}

// Another entry face: the same rules turned to it (the workcell re-read with y_min open
// instead of x_max, its fence taken away).
TEST(TrialScene, AnotherEntryFaceTurnsTheTrialsAndTheCabinet) {
  sim::Scenario s = sim::default_scenario();
  std::string text = s.workcell.source_text;
  const std::string from = "access_faces: [x_max]";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "access_faces: [y_min]");
  s.workcell = load_workcell_text(text, "y_min variant", s.workcell.base_dir);
  // The default cell's south fence stands along y_min (the draw would rightly find no path).
  std::erase_if(s.objects, [](const sim::SceneObject& o) { return o.id == "fence_s"; });
  const sim::Scenario occ = layout_scenario(s, true);
  EXPECT_EQ(entry_face(occ.workcell), AccessFace::y_min);
  const FixtureConfig* cab = find_fixture(occ.workcell, "cabinet");
  ASSERT_NE(cab, nullptr);
  EXPECT_NEAR(cab->at_m.y() - 0.5 * cab->size_m.y(), s.workcell.bounds_min_m.y(), 1e-9) << "flush with y_min";
  EXPECT_NEAR(cab->at_m.x() - 0.5 * cab->size_m.x(), s.workcell.bounds_min_m.x(), 1e-9) << "at one end of it";
  const Vec2d base = occ.workcell.robots.at(0).T_world_base.translation().head<2>();
  for (int i = 0; i < 40; ++i) {
    const TrialSpec t = sample_trial(occ, TestObject::human, 0, true, 1.6, i, 50 + uint64_t(i));
    SCOPED_TRACE(describe(t));
    EXPECT_LT(t.start_m.y(), s.workcell.bounds_min_m.y());
    EXPECT_LE(t.stop_m.y() - base.y(), -std::cos(80.0 * M_PI / 180.0) * (t.stop_m - base).norm() + 1e-9);
  }
}

// A cell whose only way in is blocked wall to wall gives a clear error, not a trial that
// walks through the wall.
TEST(TrialScene, NoClearPathIsAnError) {
  sim::Scenario s = layout_scenario(sim::default_scenario(), false);
  sim::SceneObject wall;
  wall.id = "wall";
  wall.shape = sim::ObjectShape::box;
  wall.size_m = Vec3d(0.1, 3.0, 2.0);
  wall.T_world_object.translation() = Vec3d(1.3, 0.0, 0.0);
  s.objects.push_back(wall);
  EXPECT_THROW(sample_trial(s, TestObject::body, 0, false, 1.6, 0, 7), std::runtime_error);
}

}  // namespace
}  // namespace cellguard::eval
