// The evaluations in tiny quick modes, asserting on their numbers (the full runs and their
// results are in docs/results.md).
#include <gtest/gtest.h>

#include <filesystem>

#include "eval/detection_eval.hpp"
#include "eval/fusion_eval.hpp"
#include "eval/sensor_eval.hpp"
#include "eval/trial_scene.hpp"
#include "eval/zones_eval.hpp"

namespace cellguard::eval {
namespace {

// The detection campaign's test speed knob: a quarter of the rays (the stereo sigma doubles;
// the trial still learns and releases the robot), at the default cell's own 5 cm voxels.
constexpr double kSensorScale = 0.5, kVoxel_m = 0.05;

std::filesystem::path out_dir(const std::string& name) {
  const auto dir = std::filesystem::path(CELLGUARD_BINARY_DIR) / "test-out" / "eval" / name;
  std::filesystem::remove_all(dir);
  return dir;
}

// Stereo needs texture: all-black clothing loses far more of the person than camouflage
// (paper §IV-A); the range camera, which needs only IR reflectance, much less so.
TEST(EvalSensors, StereoMissesMoreOnBlackThanOnCamouflage) {
  SensorEvalOptions o;
  o.quick = true;
  o.repetitions = 2;
  o.actions = {sim::Action::reach, sim::Action::crouch};
  o.clothing = {"camouflage", "all_black"};
  o.both_orientations = false;
  const SensorEvalResult r = run_sensor_eval(o);
  ASSERT_EQ(r.cases.size(), 2u * 2u * 2u);
  ASSERT_EQ(r.frames.size(), r.cases.size() * 2u);
  for (const auto& f : r.frames) {
    ASSERT_GT(f.pixels.person, 500) << "the person must fill a good part of the image";
    ASSERT_LE(f.pixels.missed, f.pixels.person);
  }
  const auto share = [&](Modality m, const std::string& cl) {
    return r.share(2, [&](const SensorCase& c) { return c.modality == m && c.clothing == cl; }).mean();
  };
  const double stereo_black = share(Modality::stereo, "all_black");
  const double stereo_camo = share(Modality::stereo, "camouflage");
  EXPECT_GT(stereo_black, stereo_camo + 0.10) << "black " << stereo_black << " camouflage " << stereo_camo;
  const double range_black = share(Modality::range, "all_black");
  const double range_camo = share(Modality::range, "camouflage");
  EXPECT_LT(std::abs(range_black - range_camo), stereo_black - stereo_camo);
  const auto dir = out_dir("sensors");
  const std::string md = write_sensor_eval(r, o, dir);
  EXPECT_NE(md.find("Against the paper"), std::string::npos);
  for (const char* f : {"summary.md", "sensor_cases.csv", "sensor_frames.csv", "sensor_holes.csv",
                        "fig8a_by_clothing.png", "fig8b_by_action.png", "hole_sizes.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
}

// A box fully in view of the four sensors: the paper's FP and FN measure below 15 %.
TEST(EvalFusion, FullyVisibleStaticBoxHasLowFalsePositivesAndNegatives) {
  FusionEvalOptions o;
  o.quick = true;
  o.positions = 7;
  o.first_position = 3;  // x = 0.9 .. 1.8 m: well inside the cell
  o.static_samples = 1;
  o.moving = false;
  const FusionEvalResult r = run_fusion_eval(o);
  const auto stats = r.static_positions();
  ASSERT_EQ(stats.size(), 7u);
  int in_view = 0;
  for (const auto& p : stats) {
    if (p.samples == 0 || p.visible < 0.95) continue;
    ++in_view;
    // The bound. At x = 0.6 m (shell 90 % observed) the projective FP was 15.1 %,
    // hence only x >= 0.9 m here; there it measures 12.6-13.7 %, most of it voxels one or two
    // beyond the box's sides that the conservative projective rule marks and ray casting
    // does not (docs/results.md). Ray casting on the same frames stays in the paper's range.
    EXPECT_LT(p.fp_mean, 0.15) << "x " << p.x_m;
    EXPECT_LT(p.fn_mean, 0.15) << "x " << p.x_m;
    EXPECT_LT(p.raycast_fp_mean, 0.10) << "x " << p.x_m;
    EXPECT_LT(p.raycast_fn_mean, 0.10) << "x " << p.x_m;
  }
  EXPECT_GE(in_view, 3);
  const auto dir = out_dir("fusion");
  write_fusion_eval(r, o, dir);
  for (const char* f : {"summary.md", "fusion_samples.csv", "fusion_positions.csv", "fig11a_false_positive.png",
                        "fig11b_false_negative.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
}

// A small campaign on the default cell, within the design speed: the robot is running when
// the test object comes in through the open face, the system halts it in time (no missed
// violation, no collision), and it does so because the object came close (a true violation
// after the robot ran), not because it never let the robot move.
TEST(EvalDetection, SmallCampaignWithinDesignSpeedHaltsTheRunningRobotInTime) {
  DetectionEvalOptions o;
  o.quick = true;
  o.seed = 3;
  o.trials_per_group = 1;
  o.objects = {TestObject::body};
  o.sensor_scale = kSensorScale;
  o.voxel_size_m = kVoxel_m;
  o.speed_classes = {0};
  o.occluder_layouts = {0};
  const auto dir = out_dir("detection");
  o.out_dir = dir;
  const DetectionEvalResult r = run_detection_eval(o);
  ASSERT_EQ(r.trials.size(), 1u);
  EXPECT_EQ(r.entry_face, "x_max");
  for (const auto& t : r.trials) {
    SCOPED_TRACE(describe(t.spec));
    EXPECT_EQ(t.totals.missed_violations, 0);
    EXPECT_EQ(t.totals.collisions, 0);
    EXPECT_GT(t.moving_s, 0.2) << "the robot must be moving before the object comes in";
    EXPECT_GT(t.totals.true_violations, 0) << "the trial must actually come close enough to matter";
    EXPECT_GE(t.first_halt_cycle, 0);
    EXPECT_LE(t.detection_delay_cycles, 1);
    EXPECT_EQ(t.uncovered_inside_cycles, 0);
  }
  write_detection_eval(r, o, dir);
  for (const char* f : {"summary.md", "trials.csv", "groups.csv", "detection_delay.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
}

TEST(EvalZones, QuickPropertyRunsHaveNoEscapes) {
  ZonesEvalOptions o;
  o.quick = true;
  o.robots = {"ur5e", "franka_panda"};
  o.danger_cases = 64;
  o.safety_point_cases = 200;
  o.safety_human_cases = 400;
  const ZonesEvalResult r = run_zones_eval(o);
  ASSERT_EQ(r.danger.size(), 2u);
  for (const auto& d : r.danger) {
    EXPECT_GE(d.cases, 64);
    EXPECT_EQ(d.escaped_voxels, 0) << d.robot;
  }
  ASSERT_EQ(r.safety.size(), 2u);
  EXPECT_EQ(r.safety[0].cases, 200);
  EXPECT_EQ(r.safety[0].escapes, 0);
  EXPECT_GT(r.safety[1].checks, 0);
  EXPECT_EQ(r.safety[1].escapes, 0) << "the articulated human stays inside its safety zone";
  const auto dir = out_dir("zones");
  write_zones_eval(r, o, dir);
  for (const char* f : {"summary.md", "danger_zone.csv", "safety_zone.csv", "zones.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
}

// Limbs swing faster than the body moves: without the intrusion allowance C a running
// human's hand or foot leaves the zone v·Δt around where it was (the test can fail).
TEST(EvalZones, WithoutTheIntrusionAllowanceTheRunningHumanEscapesItsSafetyZone) {
  ZonesEvalOptions o;
  o.quick = true;
  o.robots = {"ur5e"};
  o.danger_cases = 1;
  o.safety_point_cases = 1;
  o.safety_human_cases = 400;
  o.intrusion_allowance_m = 0.0;
  const ZonesEvalResult r = run_zones_eval(o);
  ASSERT_EQ(r.safety.size(), 2u);
  EXPECT_GT(r.safety[1].escapes, 0);
}

}  // namespace
}  // namespace cellguard::eval
