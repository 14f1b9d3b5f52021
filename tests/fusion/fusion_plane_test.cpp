// Inverse sensor model and fusion arithmetic on a wall at known range (paper §III-C).
#include <gtest/gtest.h>

#include "core/config_error.hpp"
#include "fusion_test_util.hpp"
#include "sensors/noise_model.hpp"

namespace cellguard {
namespace {

using fusion_test::units;

class WallTest : public ::testing::TestWithParam<Integrator> {};

// Along the optical axis: free in front of the wall, occupied at it, exactly unknown behind.
TEST_P(WallTest, PlaneIsOccupiedAtRangeFreeInFrontUnknownBehind) {
  const WorkcellConfig c = fusion_test::wall_cell(0.05);
  const auto frames = fusion_test::render_all(c, fusion_test::wall_scene(3.0));
  const fusion::FusedGrid g = fusion_test::fuse_once(c, frames.span(), GetParam());
  const GridGeometry& geo = g.geometry();
  // Voxel rows around the axis y = z = 0 (voxel edges lie on 0).
  for (int jy : {-1, 0}) for (int jz : {-1, 0}) {
    const int y = geo.voxel_of({0, 0.025 + 0.05 * jy, 0}).y(), z = geo.voxel_of({0, 0, 0.025 + 0.05 * jz}).z();
    for (int x = 0; x < geo.nx(); ++x) {
      const double x0 = geo.min_corner_of({x, y, z}).x(), x1 = x0 + 0.05;
      const float l = g.log_odds.at(x, y, z);
      SCOPED_TRACE(testing::Message() << "voxel x in [" << x0 << ", " << x1 << ")");
      if (x0 >= 0.3 && x1 <= 2.95) {  // nearer voxels overlap the edge of the view
        EXPECT_EQ(l, units(c.fusion.log_odds_free));
      } else if (x0 >= 2.95 && x1 <= 3.05) {
        EXPECT_EQ(l, units(c.fusion.log_odds_occupied));
        EXPECT_EQ(g.observed_count.at(x, y, z), 1);
      } else if (x0 >= 3.1) {
        EXPECT_EQ(l, 0.0f);
        EXPECT_EQ(g.observed_count.at(x, y, z), 0);
      }
    }
  }
}

TEST_P(WallTest, TwoAgreeingSensorsReinforce) {
  const WorkcellConfig c1 = fusion_test::wall_cell(0.05, 1), c2 = fusion_test::wall_cell(0.05, 2);
  const auto scene = fusion_test::wall_scene(3.0);
  const auto g1 = fusion_test::fuse_once(c1, fusion_test::render_all(c1, scene).span(), GetParam());
  const auto g2 = fusion_test::fuse_once(c2, fusion_test::render_all(c2, scene).span(), GetParam());
  int64_t checked = 0;
  for (int64_t i = 0; i < g1.log_odds.size(); ++i) {
    EXPECT_EQ(g2.log_odds[i], std::clamp(2 * g1.log_odds[i], float(c2.fusion.clamp_min), float(c2.fusion.clamp_max)));
    EXPECT_EQ(g2.observed_count[i], 2 * g1.observed_count[i]);
    checked += g1.log_odds[i] != 0.0f;
  }
  EXPECT_GT(checked, 1000);
}

// One sensor sees the wall at 3 m, the other (same pose) a wall at 2 m: where one says
// occupied and the other free the sum cancels; with |l_occ| = |l_free| it is unknown.
TEST_P(WallTest, DisagreeingSensorsCancelTowardsUnknown) {
  WorkcellConfig c = fusion_test::wall_cell(0.05, 2);
  c.fusion.log_odds_occupied = 0.5;
  c.fusion.log_odds_free = -0.5;
  fusion_test::Frames f;
  f.frames.push_back(synthetic::render(c.sensors[0], 0, fusion_test::wall_scene(3.0)).frame);
  f.frames.push_back(synthetic::render(c.sensors[1], 1, fusion_test::wall_scene(2.0)).frame);
  for (auto& fr : f.frames) f.ptrs.push_back(&fr);
  const auto g = fusion_test::fuse_once(c, f.span(), GetParam());
  const GridGeometry& geo = g.geometry();
  const Vec3i v = geo.voxel_of({2.025, 0.025, 0.025});  // voxel [2.0, 2.05): sensor 1's wall
  EXPECT_EQ(g.log_odds.at(v), 0.0f);
  EXPECT_EQ(g.observed_count.at(v), 2);
  BitGrid occ(geo), fr(geo), unk(geo);
  fusion::classify(g, c.fusion, occ, fr, unk);
  EXPECT_TRUE(unk.test(v));
  // Between the walls only sensor 0 sees: free, with one observer.
  const Vec3i w = geo.voxel_of({2.525, 0.025, 0.025});
  EXPECT_EQ(g.log_odds.at(w), -0.5f);
  EXPECT_EQ(g.observed_count.at(w), 1);
}

TEST_P(WallTest, ClampingBoundsTheSum) {
  WorkcellConfig c = fusion_test::wall_cell(0.1, 6);
  c.fusion.clamp_max = 2.0;
  c.fusion.clamp_min = -1.0;
  const auto g = fusion_test::fuse_once(c, fusion_test::render_all(c, fusion_test::wall_scene(3.0)).span(), GetParam());
  float lo = 0, hi = 0;
  for (int64_t i = 0; i < g.log_odds.size(); ++i) lo = std::min(lo, g.log_odds[i]), hi = std::max(hi, g.log_odds[i]);
  EXPECT_EQ(hi, 2.0f);   // 6 x 0.84375 clamped
  EXPECT_EQ(lo, -1.0f);  // 6 x -0.40625 clamped
}

// A missing sensor contributes nothing, and what nobody sees is exactly 0 with count 0.
TEST_P(WallTest, UnobservedVoxelsStayExactlyUnknown) {
  WorkcellConfig c = fusion_test::wall_cell(0.05, 2);
  c.sensors[1].T_world_sensor = look_at({4.1, 0, 0}, {0, 0, 0});  // looks back down the corridor
  auto frames = fusion_test::render_all(c, fusion_test::wall_scene(3.0));
  const fusion::FusionModel model(c);
  fusion::FusionBuffers buffers(model);
  fusion::FusedGrid both(model), only0(model);
  fusion::fuse(model, frames.span(), buffers, both, GetParam());
  frames.ptrs[1] = nullptr;
  fusion::fuse(model, frames.span(), buffers, only0, GetParam());
  EXPECT_EQ(buffers.input(1), fusion::SensorInput::missing);
  const auto one = fusion_test::fuse_once(fusion_test::wall_cell(0.05, 1),
                                          std::span<const DepthFrame* const>(frames.ptrs.data(), 1), GetParam());
  EXPECT_EQ(only0.log_odds.values(), one.log_odds.values());
  // Inside the wall (x in [3.1, 3.25)) no sensor can see: both views leave it at 0.
  const GridGeometry& geo = both.geometry();
  int64_t inside = 0;
  for (int z = 0; z < geo.nz(); ++z) for (int y = 0; y < geo.ny(); ++y) for (int x = 0; x < geo.nx(); ++x) {
    const double x0 = geo.min_corner_of({x, y, z}).x();
    if (x0 < 3.1 || x0 + 0.05 > 3.25) continue;
    EXPECT_EQ(both.log_odds.at(x, y, z), 0.0f);
    EXPECT_EQ(both.observed_count.at(x, y, z), 0);
    ++inside;
  }
  EXPECT_GT(inside, 0);
  int64_t unseen = 0;
  for (int64_t i = 0; i < both.log_odds.size(); ++i)
    if (both.observed_count[i] == 0) {
      ASSERT_EQ(both.log_odds[i], 0.0f);
      ++unseen;
    }
  EXPECT_GT(unseen, 0);
}

// A black object returns nothing: the rays through it must not free the space it is in.
TEST_P(WallTest, PixelsWithoutReturnNeverFreeSpace) {
  const WorkcellConfig c = fusion_test::wall_cell(0.05);
  auto scene = fusion_test::wall_scene(3.0);
  scene.black_boxes.push_back({{1.8, -0.3, -0.3}, {2.2, 0.3, 0.3}});
  const auto frames = fusion_test::render_all(c, scene);
  const auto g = fusion_test::fuse_once(c, frames.span(), GetParam());
  const GridGeometry& geo = g.geometry();
  // Every voxel overlapping the black box's cone of rays between it and the wall, and
  // the box itself: never free.
  int64_t checked = 0;
  for (int z = 0; z < geo.nz(); ++z) for (int y = 0; y < geo.ny(); ++y) for (int x = 0; x < geo.nx(); ++x) {
    const Vec3d lo = geo.min_corner_of({x, y, z}), hi = lo + Vec3d::Constant(0.05);
    if (lo.x() < 1.8 || hi.x() > 3.0) continue;
    // The box's shadow cone from the origin: |y|, |z| < 0.3 * x / 2.2 (inner part).
    const double lim = 0.3 * lo.x() / 2.2;
    if (std::max(std::abs(lo.y()), std::abs(hi.y())) > lim || std::max(std::abs(lo.z()), std::abs(hi.z())) > lim) continue;
    EXPECT_GE(g.log_odds.at(x, y, z), 0.0f) << lo.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

INSTANTIATE_TEST_SUITE_P(Integrators, WallTest, ::testing::Values(Integrator::projective, Integrator::raycast),
                         [](const auto& info) { return info.param == Integrator::projective ? "projective" : "raycast"; });

TEST(FusionModel, RejectsUnrepresentableEvidence) {
  WorkcellConfig c = fusion_test::wall_cell(0.05);
  c.fusion.log_odds_occupied = 9.0;
  EXPECT_THROW(fusion::FusionModel m(c), ConfigError);
  c.fusion.log_odds_occupied = 0.001;
  EXPECT_THROW(fusion::FusionModel m(c), ConfigError);
}

TEST(FusionModel, BandFollowsTheNoiseModel) {
  const WorkcellConfig c = testbed_workcell();
  const fusion::FusionModel m(c);
  for (int i = 0; i < m.sensor_count(); ++i) {
    const SensorConfig& s = c.sensors[size_t(i)];
    for (double d = s.min_range_m; d <= s.max_range_m; d += 0.0137) {
      const double want = std::max(c.voxel_size_m / 2, 2.0 * depth_sigma_m(s, d));
      EXPECT_GE(m.sensor(i).band(float(d)), want - 1e-6);
      EXPECT_LE(m.sensor(i).band(float(d)), std::max(c.voxel_size_m / 2, 2.0 * depth_sigma_m(s, d + 0.004)) + 1e-6);
    }
  }
}

}  // namespace
}  // namespace cellguard
