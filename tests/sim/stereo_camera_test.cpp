// Stereo artifacts against their model: no depth without texture (all black fails,
// camouflage succeeds), sigma_z = z^2 sigma_d / (f b), invalid where only one camera sees.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sensors/noise_model.hpp"
#include "sim/simulator.hpp"
#include "sim_test_util.hpp"

namespace cellguard::sim {
namespace {

using test::box_object;
using test::no_artifacts;
using test::one_sensor_cell;

// Share of the person's clothed pixels (top and pants) with a valid depth.
double clothed_valid_share(const std::string& sensor, const std::string& clothing, double yaw_rad) {
  Scenario s = empty_scenario(one_sensor_cell(sensor, {0, -2.8, 1.9}, {0, 0, 0.9}));
  s.people.push_back(test::standing_person("p", {0, 0}, yaw_rad, Action::stand, clothing));
  Simulator sim(std::move(s));
  DepthFrame f;
  FrameTruth truth;
  sim.render_frame(0, 1.0, 11, f, &truth);
  int n = 0, valid = 0;
  for (int64_t i = 0; i < f.depth_m.size(); ++i) {
    if (!is_person(truth.label[i])) continue;
    const BodyRegion r = region_of(BodyPart(label_part(truth.label[i])));
    if (r != BodyRegion::top && r != BodyRegion::pants) continue;
    ++n;
    valid += f.depth_m[i] > 0;
  }
  EXPECT_GT(n, 1000);
  return n ? double(valid) / n : 0.0;
}

TEST(StereoCamera, FailsOnAllBlackAndSucceedsOnCamouflage) {
  const double facing = 3.14159265358979 / 2;  // the person faces the camera (-y)
  const double black = clothed_valid_share("stereo_nw", "all_black", -facing);
  const double camo = clothed_valid_share("stereo_nw", "camouflage", -facing);
  const double navy = clothed_valid_share("stereo_nw", "navy_uniform", -facing);
  EXPECT_LT(black, 0.3);
  EXPECT_GT(camo, 0.8);
  EXPECT_GT(navy, black);
  EXPECT_LT(navy, camo);
  // The range camera does not care about the visible texture (Fig. 8a).
  const double range_black = clothed_valid_share("range_ne", "all_black", -facing);
  const double range_camo = clothed_valid_share("range_ne", "camouflage", -facing);
  EXPECT_GT(range_black, 0.8);
  EXPECT_GT(range_camo, 0.8);
  RecordProperty("stereo_black_navy_camo", std::to_string(black) + " " + std::to_string(navy) + " " + std::to_string(camo));
}

Scenario stereo_wall(double distance_m, const Artifacts& art, const std::string& material = "concrete",
                     double image_scale = 0.5) {
  Scenario s = empty_scenario(one_sensor_cell("stereo_nw", {0, -distance_m, 1.0}, {0, 0, 1.0}, image_scale));
  s.artifacts = art;
  s.environment.frame = false;
  s.environment.floor = false;
  s.objects.push_back(box_object("wall", {12.0, 0.1, 12.0}, {0, 0.05, -5.0}, material));
  return s;
}

TEST(StereoCamera, DepthSigmaGrowsAsZSquared) {
  Artifacts art = no_artifacts();
  art.noise = true;
  std::vector<double> sigma;
  for (double z : {1.5, 3.0, 4.5}) {
    Simulator sim(stereo_wall(z, art));
    const SensorConfig& s = sim.world().workcell().sensors[0];
    DepthFrame f;
    FrameTruth truth;
    sim.render_frame(0, 0.0, 5, f, &truth);
    double sum2 = 0;
    int n = 0;
    for (int64_t i = 0; i < f.depth_m.size(); ++i) {
      if (f.depth_m[i] <= 0) continue;
      const double e = f.depth_m[i] - truth.depth_m[i];
      sum2 += e * e;
      ++n;
    }
    ASSERT_GT(n, 30000);
    sigma.push_back(std::sqrt(sum2 / n));
    EXPECT_NEAR(sigma.back() / depth_sigma_m(s, z), 1.0, 0.05) << "at z = " << z;
  }
  EXPECT_NEAR(sigma[1] / sigma[0], 4.0, 0.3);
  EXPECT_NEAR(sigma[2] / sigma[0], 9.0, 0.7);
}

TEST(StereoCamera, TextureTestIsLocalContrastOfThePattern) {
  Artifacts art = no_artifacts();
  art.stereo_texture = true;
  DepthFrame f;
  const auto valid = [&](const std::string& material) {
    Simulator sim(stereo_wall(2.5, art, material, 1.0));
    sim.render_frame(0, 0.0, 0, f);
    int64_t n = 0;
    for (int64_t i = 0; i < f.depth_m.size(); ++i) n += f.depth_m[i] > 0;
    return double(n) / double(f.depth_m.size());
  };
  // A vertical wall is lit at a grazing angle (darker, less contrast than the floor).
  EXPECT_GT(valid("concrete"), 0.8);
  EXPECT_GT(valid("camouflage"), 0.6);
  EXPECT_LT(valid("khaki"), valid("camouflage"));
  EXPECT_LT(valid("white_paint"), 0.02);
  EXPECT_LT(valid("black_fabric"), 0.02);
}

// Active stereo: the dot projector gives a texture-less wall depth up to about its range
// (contrast falls as 1 / d^2), and nothing changes without it. A black surface stays
// undetected: the dots do not show on it either.
TEST(StereoCamera, ProjectorTexturesPlainSurfacesUpToItsRange) {
  Artifacts art = no_artifacts();
  art.stereo_texture = true;
  DepthFrame f;
  const auto valid = [&](const std::string& material, double distance_m, double projector_m) {
    Scenario sc = stereo_wall(distance_m, art, material, 0.5);
    for (auto& sensor : sc.workcell.sensors) sensor.stereo.projector_range_m = projector_m;
    Simulator sim(std::move(sc));
    sim.render_frame(0, 0.0, 0, f);
    int64_t n = 0;
    for (int64_t i = 0; i < f.depth_m.size(); ++i) n += f.depth_m[i] > 0;
    return double(n) / double(f.depth_m.size());
  };
  EXPECT_LT(valid("white_paint", 2.0, 0.0), 0.02);  // passive: no texture, no depth
  EXPECT_GT(valid("white_paint", 2.0, 4.0), 0.9);   // albedo 0.85 at 2 m: 6.8x min_texture
  EXPECT_LT(valid("white_paint", 5.8, 4.0), 0.1);   // at 5.8 m (in range) the dots are too faint
  EXPECT_LT(valid("black_fabric", 2.0, 4.0), 0.1);
}

TEST(StereoCamera, PointsSeenByOneCameraOnlyHaveNoDepth) {
  // A post in front of a textured wall. The second camera sits baseline_m to the right, so
  // in the reference image the wall strip just left of the post, and the image's left border,
  // are seen by one camera only: no depth there; the wall right of the post is valid.
  Artifacts art = no_artifacts();
  art.stereo_occlusion = true;
  Scenario s = stereo_wall(3.0, art);
  s.objects.push_back(box_object("post", {0.1, 0.1, 3.0}, {0, -1.5, 0.0}, "concrete"));
  Simulator sim(std::move(s));
  const SensorConfig& sc = sim.world().workcell().sensors[0];
  DepthFrame f;
  FrameTruth truth;
  sim.render_frame(0, 0.0, 0, f, &truth);
  const int v = sc.height_px / 2;
  int post_left = -1, post_right = -1;
  for (int u = 0; u < sc.width_px; ++u)
    if (label_object(truth.label.at(u, v)) == 1) {
      if (post_left < 0) post_left = u;
      post_right = u;
    }
  ASSERT_GT(post_left, 40);
  const double fx = sc.intrinsics.fx, b = sc.stereo.baseline_m;
  const double shadow_px = fx * b * (1.0 / 1.5 - 1.0 / 3.0);
  int invalid = 0;
  for (int u = post_left - 1; u >= std::max(0, post_left - int(1.6 * shadow_px)); --u) invalid += f.depth_m.at(u, v) == 0;
  EXPECT_GT(invalid, 0.7 * shadow_px);
  EXPECT_LT(invalid, 1.3 * shadow_px);
  for (int u = post_right + 1; u < sc.width_px; ++u) EXPECT_GT(f.depth_m.at(u, v), 0) << u;
  const double border_px = fx * b / 3.0;
  for (int u = 0; u < int(border_px) - 1; ++u) EXPECT_EQ(f.depth_m.at(u, v), 0) << u;
  for (int u = int(border_px) + 2; u < post_left - int(1.3 * shadow_px); ++u) EXPECT_GT(f.depth_m.at(u, v), 0) << u;
}

TEST(StereoCamera, WrongMatchesOnRepeatedPatternsAreOnePeriodOff) {
  Artifacts art = no_artifacts();
  art.wrong_matches = true;
  art.wrong_match_rate = 0.3;
  Simulator sim(stereo_wall(2.0, art, "striped"));
  DepthFrame f;
  FrameTruth truth;
  sim.render_frame(0, 0.0, 0, f, &truth);
  int wrong = 0, n = 0;
  for (int64_t i = 0; i < f.depth_m.size(); ++i) {
    if (f.depth_m[i] <= 0) continue;
    ++n;
    wrong += std::abs(f.depth_m[i] - truth.depth_m[i]) > 0.05;
  }
  EXPECT_NEAR(double(wrong) / n, 0.3, 0.03);
}

}  // namespace
}  // namespace cellguard::sim
