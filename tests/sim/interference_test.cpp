// Interference between range cameras: spurious ranges where the other camera's light falls
// while both expose; none when the exposures are time-multiplexed.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/simulator.hpp"
#include "sim_test_util.hpp"

namespace cellguard::sim {
namespace {

int corrupted_pixels(bool interference, double phase_sw_s) {
  Scenario sc = testbed_scenario();
  sc.people.clear();
  sc.artifacts = test::no_artifacts();
  sc.artifacts.interference = interference;
  // Time multiplexing needs exposures of at most half a period: 15 ms at 30 Hz.
  sc.workcell.sensors[0].range.exposure_s = 0.015;
  sc.workcell.sensors[1].range.exposure_s = 0.015;
  sc.workcell.sensors[1].phase_s = phase_sw_s;  // range_sw; range_ne has phase 0
  Simulator sim(std::move(sc), SimulatorOptions{false, true});
  DepthFrame f;
  FrameTruth truth;
  sim.render_frame(0, sim.capture_time_s(0, 3), 3, f, &truth);
  int n = 0;
  for (int64_t i = 0; i < f.depth_m.size(); ++i)
    if (f.depth_m[i] > 0 && std::abs(f.depth_m[i] - truth.depth_m[i]) > 0.05) ++n;
  return n;
}

TEST(Interference, SpuriousRangesOnlyWhileBothRangeCamerasExpose) {
  const int off = corrupted_pixels(false, 0.005);
  const int overlapping = corrupted_pixels(true, 0.005);   // the 15 ms exposures overlap by 10 ms
  const int multiplexed = corrupted_pixels(true, 0.0166);  // half a period apart: no overlap
  EXPECT_GT(overlapping, off + 500);
  EXPECT_EQ(multiplexed, off);
}

}  // namespace
}  // namespace cellguard::sim
