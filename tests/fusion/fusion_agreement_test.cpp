// The projective integrator against the ray-cast reference, the block shortcuts against
// the per-voxel rule, and order independence / determinism of the fusion.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include <random>

#include "fusion/internal/integrators.hpp"
#include "agreement.hpp"
#include "fusion_test_util.hpp"

namespace cellguard {
namespace {

using fusion_test::Agreement;
using fusion_test::compare;

// The testbed workcell's four sensors on the synthetic scene (measured figures in
// docs/fusion.md). The projective integrator is the ray-cast result minus a conservative
// margin: it finds the same occupied voxels, never frees a voxel ray casting does not
// free, and leaves unknown the free voxels next to surfaces, to pixels without a return
// and at the edge of the field of view, which ray casting frees because some ray passes
// them. Tolerances: >= 98% of ray-cast hits also projective hits, projective free a
// subset of ray-cast free (<= 0.1% exceptions), >= 60% of ray-cast free also free.
TEST(IntegratorAgreement, ProjectiveAgreesWithRaycastOnTheDefaultCell) {
  const WorkcellConfig c = testbed_workcell();
  const auto& frames = fusion_test::default_frames();
  const auto proj = fusion_test::fuse_once(c, frames.span(), Integrator::projective);
  const auto ray = fusion_test::fuse_once(c, frames.span(), Integrator::raycast);
  const Agreement a = compare(proj, ray, c.fusion);
  std::printf("same state: %.4f of %lld observed voxels; hits found %.4f of %lld; free found %.4f of %lld; "
              "proj-free/ray-not-free %lld; proj-occ/ray-free %lld\n",
              a.share(), (long long)a.observed_by_either, double(a.both_occ) / double(a.ray_occ), (long long)a.ray_occ,
              double(a.both_free) / double(a.ray_free), (long long)a.ray_free, (long long)a.proj_free_ray_not_free,
              (long long)a.proj_occ_ray_free);
  EXPECT_GT(a.observed_by_either, 50000);
  EXPECT_GE(double(a.both_occ), 0.98 * double(a.ray_occ));
  EXPECT_LE(double(a.proj_free_ray_not_free), 1e-3 * double(a.observed_by_either));
  EXPECT_LE(double(a.proj_occ_ray_free), 1e-3 * double(a.observed_by_either));
  EXPECT_GE(double(a.both_free), 0.60 * double(a.ray_free));
}

// Whole-block decisions are the fast path of the per-voxel rule: they may only turn
// per-voxel "unknown" into "free" where the block's footprint proves it, never anything else.
TEST(ProjectiveIntegrator, BlockShortcutsMatchThePerVoxelRule) {
  for (double voxel : {0.1, 0.02})  // 4^3 blocks at both (at 2 cm since session 12)
  for (double share : {1.0, 0.25}) {
    WorkcellConfig c = testbed_workcell();
    set_voxel_size(c, voxel);
    c.fusion.free_min_return_share = share;  // the shortcuts use the strict rule: valid for both
    const auto& frames = fusion_test::default_frames();
    const fusion::FusionModel model(c);
    fusion::FusionBuffers fast(model), slow(model);
    std::vector<int> active{0, 1, 2, 3};
    for (int i = 0; i < 4; ++i) {
      fusion::internal::preprocess(model.sensor(i), frames.frames[size_t(i)], fast.sensors[size_t(i)]);
      fusion::internal::preprocess(model.sensor(i), frames.frames[size_t(i)], slow.sensors[size_t(i)]);
    }
    fusion::internal::integrate_projective(model, active, fast, {.block_shortcuts = true});
    fusion::internal::integrate_projective(model, active, slow, {.block_shortcuts = false});
    for (int i = 0; i < 4; ++i) {
      int64_t differ = 0, free_slow = 0;
      const auto& a = fast.evidence(i);
      const auto& b = slow.evidence(i);
      for (int64_t k = 0; k < a.size(); ++k) {
        free_slow += b[k] < 0;
        if (a[k] == b[k]) continue;
        ++differ;
        ASSERT_TRUE(a[k] < 0 && b[k] == 0) << "sensor " << i << " voxel " << k << " share " << share << " size " << voxel;
      }
      EXPECT_LE(double(differ), 0.02 * double(free_slow)) << "sensor " << i << " share " << share << " size " << voxel;
    }
  }
}

// Fusing the same scene with the sensors listed in any order gives the same bits, and
// running twice (other thread schedules) too.
TEST(Fusion, OrderIndependentAndDeterministic) {
  WorkcellConfig c = testbed_workcell();
  set_voxel_size(c, 0.1);
  const auto& frames = fusion_test::default_frames();
  const auto ref = fusion_test::fuse_once(c, frames.span(), Integrator::projective);
  const fusion::FusionModel model(c);
  fusion::FusionBuffers buffers(model);
  fusion::FusedGrid again(model);
  for (int rep = 0; rep < 3; ++rep) {
    fusion::fuse(model, frames.span(), buffers, again);
    ASSERT_EQ(again.log_odds.values(), ref.log_odds.values());
  }
  std::mt19937 rng(42);
  std::vector<int> perm{0, 1, 2, 3};
  for (int trial = 0; trial < 6; ++trial) {
    std::shuffle(perm.begin(), perm.end(), rng);
    WorkcellConfig p = c;
    fusion_test::Frames pf;
    for (int i = 0; i < 4; ++i) {
      p.sensors[size_t(i)] = c.sensors[size_t(perm[size_t(i)])];
      pf.frames.push_back(frames.frames[size_t(perm[size_t(i)])]);
      pf.frames.back().sensor = i;
    }
    for (auto& f : pf.frames) pf.ptrs.push_back(&f);
    const auto g = fusion_test::fuse_once(p, pf.span(), Integrator::projective);
    EXPECT_EQ(g.log_odds.values(), ref.log_odds.values()) << "trial " << trial;
    EXPECT_EQ(g.observed_count.values(), ref.observed_count.values());
  }
}

TEST(Fusion, ClassifyPartitionsTheVolume) {
  const WorkcellConfig c = testbed_workcell();
  const auto& frames = fusion_test::default_frames();
  const auto g = fusion_test::fuse_once(c, frames.span(), Integrator::projective);
  const GridGeometry& geo = g.geometry();
  BitGrid occ(geo), fr(geo), unk(geo);
  fusion::classify(g, c.fusion, occ, fr, unk);
  EXPECT_EQ(occ.count() + fr.count() + unk.count(), geo.voxel_count());
  EXPECT_FALSE(occ.intersects(fr));
  EXPECT_FALSE(occ.intersects(unk));
  EXPECT_FALSE(fr.intersects(unk));
  for (int z = 0; z < geo.nz(); ++z) for (int y = 0; y < geo.ny(); ++y) for (int x = 0; x < geo.nx(); ++x) {
    const float l = g.log_odds.at(x, y, z);
    ASSERT_EQ(occ.test(x, y, z), l >= c.fusion.occupied_threshold);
    ASSERT_EQ(fr.test(x, y, z), l <= c.fusion.free_threshold);
  }
  EXPECT_GT(occ.count(), 1000);
  EXPECT_GT(fr.count(), 50000);
}

// The SSE classification gives the bits of its one-voxel-at-a-time twin: rows of whole and
// partial words, values at the thresholds, NaN, unobserved voxels with evidence.
TEST(Fusion, ClassifyMatchesItsReference) {
  std::mt19937 rng(8);
  FusionConfig config;
  config.occupied_threshold = 0.5;
  config.free_threshold = -0.3;
  const std::vector<float> special{0.5f, -0.3f, 0.0f, std::nextafter(0.5f, 0.0f), std::nextafter(-0.3f, 0.0f),
                                   std::numeric_limits<float>::quiet_NaN(), 3.5f, -2.0f};
  std::uniform_real_distribution<float> value(-2.0f, 3.5f);
  std::uniform_int_distribution<int> pick(0, 15), count(0, 3);
  for (int nx : {1, 63, 64, 65, 130, 200}) {
    const GridGeometry geo(Vec3d::Zero(), Vec3d(nx * 0.1, 0.7, 0.3), 0.1);
    fusion::FusedGrid g(geo);
    for (int64_t i = 0; i < geo.voxel_count(); ++i) {
      const int p = pick(rng);
      g.log_odds.data()[i] = p < int(special.size()) ? special[size_t(p)] : value(rng);
      g.observed_count.data()[i] = uint8_t(count(rng));
    }
    BitGrid occ(geo), fr(geo), unk(geo), occ_ref(geo), fr_ref(geo), unk_ref(geo);
    fusion::classify(g, config, occ, fr, unk);
    fusion::classify_reference(g, config, occ_ref, fr_ref, unk_ref);
    EXPECT_TRUE(occ == occ_ref && fr == fr_ref && unk == unk_ref) << "nx " << nx;
    EXPECT_GT(occ.count(), 0) << "nx " << nx;
    EXPECT_GT(fr.count(), 0) << "nx " << nx;
  }
}

TEST(Fusion, WrongSizedFramesAreIgnored) {
  const WorkcellConfig c = fusion_test::wall_cell(0.1, 1);
  DepthFrame f;
  f.sensor = 0;
  f.depth_m = Image<float>(10, 10, 2.0f);
  const DepthFrame* ptr = &f;
  const fusion::FusionModel model(c);
  fusion::FusionBuffers buffers(model);
  fusion::FusedGrid out(model);
  fusion::fuse(model, std::span<const DepthFrame* const>(&ptr, 1), buffers, out);
  EXPECT_EQ(buffers.input(0), fusion::SensorInput::bad_size);
  for (float l : out.log_odds.values()) ASSERT_EQ(l, 0.0f);
}

// The DDA visits a contiguous chain of face-adjacent voxels from start to end.
TEST(RaycastTraversal, VisitsAFaceConnectedChain) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-2.0, 12.0), dir(-1.0, 1.0);
  const Vec3i dims(10, 8, 6);
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec3d o(pos(rng), pos(rng), pos(rng));
    const Vec3d d(dir(rng), dir(rng), dir(rng));
    std::vector<Vec3i> seen;
    double last_out = -1;
    fusion::internal::traverse_voxels(dims, o, d, 0.0, 30.0, [&](int x, int y, int z, double t_in, double t_out) {
      ASSERT_LE(t_in, t_out + 1e-12);
      ASSERT_GE(t_in + 1e-9, last_out < 0 ? t_in : last_out);
      last_out = t_out;
      const Vec3d mid = o + d * (0.5 * (t_in + std::min(t_out, 30.0)));
      EXPECT_NEAR(mid.x(), x + 0.5, 0.5 + 1e-6);
      EXPECT_NEAR(mid.y(), y + 0.5, 0.5 + 1e-6);
      EXPECT_NEAR(mid.z(), z + 0.5, 0.5 + 1e-6);
      seen.push_back({x, y, z});
    });
    for (size_t i = 1; i < seen.size(); ++i) ASSERT_EQ((seen[i] - seen[i - 1]).cwiseAbs().sum(), 1);
  }
}

}  // namespace
}  // namespace cellguard
