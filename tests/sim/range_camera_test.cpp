// Range camera artifacts against their model: mixed pixels only at depth discontinuities and
// between the two surfaces, IR dropouts, noise as sensors/noise_model.hpp, motion blur that
// grows with speed.
#include <gtest/gtest.h>

#include <cmath>

#include "sensors/noise_model.hpp"
#include "sim/simulator.hpp"
#include "sim_test_util.hpp"

namespace cellguard::sim {
namespace {

using test::box_object;
using test::no_artifacts;
using test::one_sensor_cell;

// A range camera 2.5 m in front of a tall box, with a wall 1.6 m behind the box.
Scenario box_before_wall(const Artifacts& art, double image_scale = 0.5) {
  Scenario s = empty_scenario(one_sensor_cell("range_ne", {0, -2.5, 1.0}, {0, 0, 1.0}, image_scale));
  s.artifacts = art;
  s.environment.frame = false;
  s.objects.push_back(box_object("box", {0.6, 0.3, 2.0}, {0, 0, 0}, "matte_grey"));
  s.objects.push_back(box_object("wall", {6.0, 0.1, 3.0}, {0, 1.5, 0}, "matte_grey"));
  return s;
}

TEST(RangeCamera, MixedPixelsOnlyAtDiscontinuitiesAndBetweenTheSurfaces) {
  Artifacts art = no_artifacts();
  art.mixed_pixels = true;
  Simulator sim(box_before_wall(art));
  DepthFrame f;
  FrameTruth truth;
  sim.render_frame(0, 1.0, 7, f, &truth);
  const SensorConfig& s = sim.world().workcell().sensors[0];
  const CameraRays rays(s);
  const Scene& scene = sim.world().scene();
  int mixed = 0, phantom = 0, checked = 0;
  for (int v = 0; v < s.height_px; ++v)
    for (int u = 0; u < s.width_px; ++u) {
      const int px = v * s.width_px + u;
      if (f.depth_m[px] <= 0) continue;
      // Dense reference: the range of 9 x 9 points across the pixel footprint, borders included.
      double lo = 1e9, hi = 0;
      for (int i = 0; i <= 8; ++i)
        for (int j = 0; j <= 8; ++j) {
          const Vec3d d = s.T_world_sensor.linear() * rays.ray(u, v, i / 8.0 - 0.5, j / 8.0 - 0.5);
          float r = 0;
          Label l;
          ASSERT_TRUE(scene.intersect_distance(s.T_world_sensor.translation(), d, 0.02, 10.0, 0.5f, r, l));
          lo = std::min(lo, double(r));
          hi = std::max(hi, double(r));
        }
      const double measured = f.depth_m[px] / double(rays.centre(px).z());
      const double centre = truth.depth_m[px] / double(rays.centre(px).z());
      ++checked;
      EXPECT_GE(measured, lo - 2e-3) << u << "," << v;
      EXPECT_LE(measured, hi + 2e-3) << u << "," << v;
      if (std::abs(measured - centre) > 0.05) {
        ++mixed;
        EXPECT_GT(hi - lo, 0.05) << "a mixed pixel without a discontinuity at " << u << "," << v;
      }
      if (hi - lo > 0.5 && measured > lo + 0.05 && measured < hi - 0.05) ++phantom;
    }
  EXPECT_GT(checked, s.width_px * s.height_px / 2);
  EXPECT_GT(mixed, 10);
  EXPECT_GT(phantom, 5) << "edge pixels should land between box and wall (phantom points)";
}

TEST(RangeCamera, WithoutFootprintSamplingThereAreNoMixedPixels) {
  Simulator sim(box_before_wall(no_artifacts()));
  DepthFrame f;
  FrameTruth truth;
  sim.render_frame(0, 1.0, 7, f, &truth);
  for (int64_t i = 0; i < f.depth_m.size(); ++i) EXPECT_NEAR(f.depth_m[i], truth.depth_m[i], 1e-4);
}

Scenario wall_of(const std::string& material, double distance_m, const Artifacts& art) {
  Scenario s = empty_scenario(one_sensor_cell("range_ne", {0, -distance_m, 1.0}, {0, 0, 1.0}, 0.5));
  s.artifacts = art;
  s.environment.frame = false;
  s.environment.floor = false;
  s.objects.push_back(box_object("wall", {8.0, 0.1, 8.0}, {0, 0.05, -3.0}, material));
  return s;
}

double valid_fraction(const DepthFrame& f) {
  int64_t n = 0;
  for (int64_t i = 0; i < f.depth_m.size(); ++i) n += f.depth_m[i] > 0;
  return double(n) / double(f.depth_m.size());
}

TEST(RangeCamera, NoReturnFromIrAbsorbingOrSaturatingSurfaces) {
  Artifacts art = no_artifacts();
  art.ir_dropouts = true;
  DepthFrame f;
  {
    Simulator sim(wall_of("matte_grey", 2.5, art));
    sim.render_frame(0, 0.0, 0, f);
    EXPECT_GT(valid_fraction(f), 0.99);
  }
  {
    Simulator sim(wall_of("ir_absorbing", 2.5, art));
    sim.render_frame(0, 0.0, 0, f);
    EXPECT_EQ(valid_fraction(f), 0.0);
  }
  {
    // Metal: a weak diffuse return everywhere, a saturating highlight where it faces the camera.
    Simulator sim(wall_of("metal", 2.5, art));
    sim.render_frame(0, 0.0, 0, f);
    EXPECT_LT(valid_fraction(f), 0.05) << "valid only in a thin ring around the highlight";
    const int w = f.depth_m.width(), h = f.depth_m.height();
    EXPECT_EQ(f.intensity.at(w / 2, h / 2), 255) << "the highlight saturates";
  }
  {
    art.ir_dropouts = false;
    Simulator sim(wall_of("ir_absorbing", 2.5, art));
    sim.render_frame(0, 0.0, 0, f);
    EXPECT_GT(valid_fraction(f), 0.99) << "the switch turns the dropout off";
  }
}

TEST(RangeCamera, NoiseFollowsTheSharedNoiseModel) {
  Artifacts art = no_artifacts();
  art.noise = true;
  for (double dist : {1.5, 3.0, 4.5}) {
    Simulator sim(wall_of("matte_grey", dist, art));
    const SensorConfig& s = sim.world().workcell().sensors[0];
    const RangeCamera cam(s, art, sim.world().materials());
    const Material& grey = sim.world().materials()[sim.world().materials().index_of("matte_grey")];
    DepthFrame f;
    FrameTruth truth;
    double sum2 = 0, expected2 = 0;
    int n = 0;
    for (uint64_t frame = 0; frame < 4; ++frame) {
      sim.render_frame(0, 0.0, frame, f, &truth);
      for (int v = 0; v < s.height_px; ++v)
        for (int u = 0; u < s.width_px; ++u) {
          const int px = v * s.width_px + u;
          if (f.depth_m[px] <= 0) continue;
          const double cz = cam.rays().centre(px).z();
          const double r = truth.depth_m[px] / cz;
          const double e = (f.depth_m[px] - truth.depth_m[px]) / cz;
          const double a = cam.return_amplitude(grey, cz, r);  // wall normal = optical axis
          const double sigma = depth_sigma_m(s, r, std::min(a, 1.0));
          sum2 += e * e;
          expected2 += sigma * sigma;
          ++n;
        }
    }
    ASSERT_GT(n, 10000);
    EXPECT_NEAR(std::sqrt(sum2 / n) / std::sqrt(expected2 / n), 1.0, 0.05) << "at " << dist << " m";
  }
}

// One frame of `sensor` looking at a box crossing its view on a track at speed_m_s (at
// rest: 0), in front of a wall, with the given artifacts; the frame is centred on the
// moment the box passes the middle.
struct CrossingBoxFrame {
  DepthFrame frame;
  FrameTruth truth;
  bool on_box(int64_t i) const {
    return label_kind(truth.label[i]) == LabelKind::static_object && label_object(truth.label[i]) == 0;
  }
};

CrossingBoxFrame crossing_box_frame(const std::string& sensor, double speed_m_s, const Artifacts& art,
                                    double image_scale) {
  Scenario s = empty_scenario(one_sensor_cell(sensor, {0, -2.5, 1.0}, {0, 0, 1.0}, image_scale));
  s.artifacts = art;
  s.environment.frame = false;
  SceneObject box = box_object("box", {0.5, 0.5, 0.8}, {0, 0, 0.6}, "cardboard");
  double t = 0;
  if (speed_m_s > 0) {
    box.track = Track{{{-1.5, 0, 0.6}, {1.5, 0, 0.6}}, speed_m_s, 0.0};
    t = 1.5 / speed_m_s;
  }
  s.objects.push_back(box);
  s.objects.push_back(box_object("wall", {6.0, 0.1, 3.0}, {0, 1.5, 0}, "matte_grey"));
  Simulator sim(std::move(s));
  CrossingBoxFrame out;
  sim.render_frame(0, t, 3, out.frame, &out.truth);
  return out;
}

// The pixels whose measured depth is off the mid-exposure truth by more than 10 cm (or
// missing), anywhere in the image (the box's blurred edges smear onto the wall), per pixel
// of the box.
double blur_share(const std::string& sensor, double speed_m_s, double image_scale) {
  Artifacts art = no_artifacts();
  art.motion_blur = true;
  art.mixed_pixels = sensor.rfind("range", 0) == 0;
  const CrossingBoxFrame c = crossing_box_frame(sensor, speed_m_s, art, image_scale);
  int box_px = 0, bad = 0;
  for (int64_t i = 0; i < c.frame.depth_m.size(); ++i) {
    box_px += c.on_box(i);
    if (std::abs(c.frame.depth_m[i] - c.truth.depth_m[i]) > 0.1) ++bad;
  }
  return box_px > 0 ? double(bad) / box_px : 1.0;
}

// Share of the box's pixels (mid-exposure truth) without a return, for the range camera with
// blur, mixed pixels and the confidence filter switched as given.
double missing_share(double speed_m_s, bool confidence) {
  Artifacts art = no_artifacts();
  art.motion_blur = art.mixed_pixels = true;
  art.motion_confidence = confidence;
  const CrossingBoxFrame c = crossing_box_frame("range_ne", speed_m_s, art, 0.5);
  int box_px = 0, missing = 0;
  for (int64_t i = 0; i < c.frame.depth_m.size(); ++i)
    if (c.on_box(i)) {
      ++box_px;
      missing += c.frame.depth_m[i] == 0.0f;
    }
  return box_px > 0 ? double(missing) / box_px : 1.0;
}

// Paper Fig. 8b: the range camera misses more pixels of fast-moving people (its long exposure
// blurs them and its confidence filter drops the blurred pixels). A static box loses none to
// the filter; a moving one loses its leading and trailing edges, more the faster it moves.
TEST(MotionConfidence, TheRangeCameraDropsPixelsThatMovedDuringTheExposure) {
  EXPECT_EQ(missing_share(0.0, true), missing_share(0.0, false));
  const double m1 = missing_share(1.0, true), m3 = missing_share(3.0, true);
  EXPECT_GT(m1, missing_share(1.0, false));
  EXPECT_GT(m3, m1);
  EXPECT_GT(m3, 0.05);
  RecordProperty("missing_1_3", std::to_string(m1) + " " + std::to_string(m3));
}

TEST(MotionBlur, GrowsWithSpeedForTheRangeCameraAndStaysSmallForStereo) {
  const double r0 = blur_share("range_ne", 0.0, 0.5);
  const double r1 = blur_share("range_ne", 1.0, 0.5);
  const double r3 = blur_share("range_ne", 3.0, 0.5);
  const double s3 = blur_share("stereo_nw", 3.0, 0.5);
  EXPECT_LT(r0, r1);
  EXPECT_LT(r1, r3);
  EXPECT_GT(r3, 0.1);
  EXPECT_LT(s3, 0.25 * r3) << "stereo's short exposure keeps blur small";
  RecordProperty("range_blur_0_1_3", std::to_string(r0) + " " + std::to_string(r1) + " " + std::to_string(r3));
  RecordProperty("stereo_blur_3", std::to_string(s3));
}

}  // namespace
}  // namespace cellguard::sim

namespace cellguard::sim {
namespace {

// Adaptive footprint sampling: a pixel rendered from its centre alone (its 3 x 3 centres saw
// one flat surface at every tap) must give what its whole footprint would: here the phase
// combination of a dense 6 x 6 grid of footprint points on the static scene, noise off, in
// the testbed scenario with the worker at the robot. Pixels with a discontinuity must still
// be sub-sampled, and the flat share is large (that is where the time is saved).
TEST(RangeCamera, PixelsRenderedFromTheirCentreMatchTheirWholeFootprint) {
  Scenario sc = testbed_scenario();
  sc.artifacts.noise = false;
  Simulator sim(sc, SimulatorOptions{false, false});
  DepthFrame f;
  sim.render_frame(0, 14.0, 5, f);  // poses the scene
  const SensorConfig& s = sim.world().workcell().sensors[0];
  const RangeCamera cam(s, sc.artifacts, sim.world().materials());
  RangeCamera::Scratch scratch;
  cam.render(sim.world().scene(), s.T_world_sensor, 5, {}, scratch, f);
  const Scene& scene = sim.world().scene();
  const Mat3d R = s.T_world_sensor.linear();
  const Vec3d org = s.T_world_sensor.translation();
  int flat = 0, checked = 0, discontinuities = 0, sampled_at_discontinuities = 0;
  double worst = 0;
  for (int v = 0; v < s.height_px; ++v)
    for (int u = 0; u < s.width_px; ++u) {
      const int px = v * s.width_px + u;
      flat += scratch.flat[size_t(px)];
      // The dense footprint at mid-exposure, full scene.
      double I = 0, Q = 0, lo = 1e9, hi = 0;
      bool all_hit = true, all_static = true;
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
          const Vec3d d = R * cam.rays().ray(u, v, (i + 0.5) / 6 - 0.5, (j + 0.5) / 6 - 0.5);
          Hit hit;
          if (!scene.intersect(org, d, 0.02, 15.0, 0.5f, hit, false)) {
            all_hit = false;
            continue;
          }
          all_static &= label_kind(hit.label) == LabelKind::static_object;
          const Material& m = sim.world().materials()[hit.material];
          const double a = cam.return_amplitude(m, std::abs(hit.normal_world.dot(d)), hit.distance_m);
          const double phi = 6.283185307179586 * hit.distance_m / s.max_range_m;
          I += a * std::cos(phi);
          Q += a * std::sin(phi);
          lo = std::min(lo, double(hit.distance_m));
          hi = std::max(hi, double(hit.distance_m));
        }
      if (all_hit && hi - lo > 0.1) {
        ++discontinuities;
        sampled_at_discontinuities += !scratch.flat[size_t(px)];
      }
      if (!scratch.flat[size_t(px)] || !all_hit || !all_static || f.depth_m[px] <= 0) continue;
      double phi = std::atan2(Q, I);
      if (phi < 0) phi += 6.283185307179586;
      const double footprint_range = phi / 6.283185307179586 * s.max_range_m;
      const double measured = f.depth_m[px] / double(cam.rays().centre(px).z());
      worst = std::max(worst, std::abs(measured - footprint_range) / RangeCamera::flat_tolerance_m(footprint_range));
      ++checked;
    }
  EXPECT_GT(checked, s.width_px * s.height_px / 3);
  EXPECT_LT(worst, 1.0) << "a flat pixel is off its footprint's range by more than the flatness tolerance";
  EXPECT_GT(discontinuities, 500);
  EXPECT_GT(sampled_at_discontinuities, 0.98 * discontinuities)
      << "pixels whose footprint spans a step of over 10 cm are sub-sampled";
  RecordProperty("flat_share", std::to_string(double(flat) / (s.width_px * s.height_px)));
  RecordProperty("worst_over_tolerance", std::to_string(worst));
  RecordProperty("sampled_at_discontinuities",
                 std::to_string(sampled_at_discontinuities) + " of " + std::to_string(discontinuities));
}

}  // namespace
}  // namespace cellguard::sim
