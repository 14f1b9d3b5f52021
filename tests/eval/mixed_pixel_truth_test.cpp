// The mixed-pixel filter measured on the simulator's frames (issue 4: "measure it against the
// simulator's ground truth"): range frames of the testbed scenario with the worker in view,
// every valid pixel classified by the surfaces really inside its footprint.
// The classes come from the same frame rendered without depth noise (same seed, so the same
// phasor sums), the filter runs on the noisy frame as fusion does:
//   phantom: the noise-free range is more than 5 cm from every surface the footprint sees
//            (5 x 5 rays across the pixel at mid-exposure): no surface exists where it puts a
//            point;
//   good:    the noise-free range is within 5 cm of the surface at the pixel centre.
// With motion blur off the phantoms are the mixed pixels of depth edges, which is what the
// filter is for; with blur on they also hold points smeared by motion over the exposure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sensors/mixed_pixel_filter.hpp"
#include "sim/camera_rays.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace cellguard {
namespace {

struct FilterCounts {
  int64_t phantom = 0, phantom_removed = 0, good = 0, good_removed = 0;
  int64_t far = 0, far_removed = 0;  // phantoms more than 20 cm from every surface
  double far_share() const { return far ? double(far_removed) / double(far) : 0.0; }
  double phantom_share() const { return phantom ? double(phantom_removed) / double(phantom) : 0.0; }
  double good_lost() const { return good ? double(good_removed) / double(good) : 0.0; }
};

void count_frame(const sim::Simulator& sim, int sensor, const DepthFrame& f, const DepthFrame& clean,
                 const sim::FrameTruth& truth, FilterCounts& c) {
  const SensorConfig& s = sim.world().workcell().sensors[size_t(sensor)];
  const sim::CameraRays rays(s);
  const sim::Scene& scene = sim.world().scene();
  Image<float> filtered(f.depth_m.width(), f.depth_m.height());
  Image<uint8_t> removed(f.depth_m.width(), f.depth_m.height());
  filter_mixed_pixels(s, MixedPixelFilterParams{}, f.depth_m, filtered, &removed);
  for (int v = 0; v < s.height_px; ++v)
    for (int u = 0; u < s.width_px; ++u) {
      const int px = v * s.width_px + u;
      if (!(f.depth_m[px] > 0) || !(clean.depth_m[px] > 0)) continue;
      const double zc = double(rays.centre(px).z());
      const double measured = clean.depth_m[px] / zc;  // noise-free range along the centre ray
      const double tol = 0.05;
      double nearest = 1e9;
      for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j) {
          const Vec3d d = s.T_world_sensor.linear() * rays.ray(u, v, i / 4.0 - 0.5, j / 4.0 - 0.5);
          float r = 0;
          sim::Label l;
          if (scene.intersect_distance(s.T_world_sensor.translation(), d, 0.02, 10.0, 0.5f, r, l))
            nearest = std::min(nearest, std::abs(double(r) - measured));
        }
      const bool gone = removed[px] != 0;
      if (nearest > tol) {
        ++c.phantom;
        c.phantom_removed += gone;
        if (nearest > 0.2) ++c.far, c.far_removed += gone;
      } else if (truth.depth_m[px] > 0 && std::abs(truth.depth_m[px] / zc - measured) <= tol) {
        ++c.good;
        c.good_removed += gone;
      }
    }
}

FilterCounts measure(bool motion_blur) {
  sim::Scenario sc = sim::testbed_scenario();
  sc.artifacts.motion_blur = motion_blur;
  sim::Simulator sim(sc);
  sc.artifacts.noise = false;
  sim::Simulator noise_free(sc);
  FilterCounts c;
  uint64_t seq = 1;
  for (double t : {8.0, 10.0, 12.0, 14.0, 16.0, 20.0})
    for (int i = 0; i < int(sc.workcell.sensors.size()); ++i) {
      if (sc.workcell.sensors[size_t(i)].modality != Modality::range) continue;
      DepthFrame f, clean;
      sim::FrameTruth truth;
      sim.render_frame(i, t, seq, f, &truth);
      noise_free.render_frame(i, t, seq++, clean);
      count_frame(sim, i, f, clean, truth, c);
    }
  return c;
}

TEST(MixedPixelFilterOnSimulatorFrames, RemovesMostPhantomsAndFewGoodPoints) {
  const FilterCounts edges = measure(false);
  const FilterCounts all = measure(true);
  for (const auto& [name, c] : {std::pair{"mixed pixels only", edges}, std::pair{"every artifact", all}})
    std::printf("%s: %lld phantoms, %.1f %% removed (%lld more than 20 cm off, %.1f %% removed); %lld good points, "
                "%.2f %% lost\n",
                name, (long long)c.phantom, 100.0 * c.phantom_share(), (long long)c.far, 100.0 * c.far_share(),
                (long long)c.good, 100.0 * c.good_lost());
  EXPECT_GT(edges.phantom, 200);
  EXPECT_GT(edges.good, 100000);
  // Measured (docs/fusion.md): 79.8 % / 77.6 % of all phantoms, 94.6 % / 96.2 % of those more
  // than 20 cm off, 1.61 % / 1.70 % of good points. Phantoms within a few centimetres of a
  // surface are below the filter's jump threshold by design (a slanted surface looks alike).
  for (const FilterCounts* c : {&edges, &all}) {
    EXPECT_GT(c->far, 500);
    EXPECT_GE(c->far_share(), 0.9);
    EXPECT_GE(c->phantom_share(), 0.7);
    EXPECT_LE(c->good_lost(), 0.03);
  }
}

}  // namespace
}  // namespace cellguard
