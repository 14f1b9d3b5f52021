// The projective integrator against the ray-cast reference on the simulator's frames (the
// fusion tests use analytic frames): the testbed scenario's four sensors with every artifact,
// the worker next to the robot. Tolerances as IntegratorAgreement on the analytic cell except
// for the hits: measured 96.8 % of ray-cast hits are projective hits here (98 % on the analytic
// frames; noise and the edge pixels make the two splat bands differ), and every one of the
// rest is unknown to the projective integrator, never free: that is the property that matters.
#include <gtest/gtest.h>

#include <cstdio>

#include "../fusion/agreement.hpp"
#include "fusion/fuse.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace cellguard {
namespace {

TEST(IntegratorAgreementOnSimulatorFrames, ProjectiveAgreesWithRaycast) {
  const sim::Scenario sc = sim::testbed_scenario();
  sim::Simulator sim(sc);
  std::vector<DepthFrame> frames(sc.workcell.sensors.size());
  std::vector<const DepthFrame*> ptrs;
  for (size_t i = 0; i < frames.size(); ++i) {
    sim.render_frame(int(i), 14.0, 3, frames[i]);
    ptrs.push_back(&frames[i]);
  }
  const fusion::FusionModel model(sc.workcell);
  fusion::FusionBuffers buffers(model);
  fusion::FusedGrid proj(model), ray(model);
  fusion::fuse(model, ptrs, buffers, proj, Integrator::projective);
  fusion::fuse(model, ptrs, buffers, ray, Integrator::raycast);
  const fusion_test::Agreement a = fusion_test::compare(proj, ray, sc.workcell.fusion);
  std::printf("same state: %.4f of %lld observed voxels; ray-cast hits also projective %.4f of %lld; ray-cast free "
              "also projective %.4f of %lld; projective free, ray-cast not %lld; projective occupied, ray-cast "
              "free %lld\n",
              a.share(), (long long)a.observed_by_either, double(a.both_occ) / double(a.ray_occ), (long long)a.ray_occ,
              double(a.both_free) / double(a.ray_free), (long long)a.ray_free, (long long)a.proj_free_ray_not_free,
              (long long)a.proj_occ_ray_free);
  // Where a ray-cast hit is not a projective hit, is it unknown (conservative) or free?
  int64_t occ_to_free = 0, occ_to_unknown = 0;
  for (int64_t i = 0; i < ray.log_odds.size(); ++i) {
    using fusion_test::State;
    const State sr = fusion_test::state_of(ray.log_odds[i], sc.workcell.fusion);
    const State sp = fusion_test::state_of(proj.log_odds[i], sc.workcell.fusion);
    if (sr != State::occupied || sp == State::occupied) continue;
    (sp == State::free_ ? occ_to_free : occ_to_unknown) += 1;
  }
  std::printf("ray-cast hits not projective hits: %lld unknown, %lld free\n", (long long)occ_to_unknown,
              (long long)occ_to_free);
  EXPECT_GT(a.observed_by_either, 50000);
  EXPECT_GE(double(a.both_occ), 0.95 * double(a.ray_occ));
  EXPECT_EQ(occ_to_free, 0);
  EXPECT_LE(double(a.proj_free_ray_not_free), 1e-3 * double(a.observed_by_either));
  EXPECT_LE(double(a.proj_occ_ray_free), 1e-3 * double(a.observed_by_either));
  EXPECT_GE(double(a.both_free), 0.60 * double(a.ray_free));
}

}  // namespace
}  // namespace cellguard
