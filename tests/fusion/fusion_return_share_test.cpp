// The projective rule's return share (fusion.free_min_return_share): pixels without a
// return stop vetoing free space, but a footprint without any return (the inside of an
// all-black object's shadow) is never freed, and nearer returns still veto.
#include <gtest/gtest.h>

#include <random>

#include "core/config_error.hpp"
#include "fusion_test_util.hpp"

namespace cellguard {
namespace {

// A wall at 3 m seen with a random `valid` share of its pixels (the rest: no return, as
// stereo holes on a texture-less wall), and a 0.4 m black box at 2 m.
struct Sparse {
  WorkcellConfig cell;
  fusion_test::Frames frames;
};

Sparse sparse_wall(double valid, double share, uint32_t seed) {
  Sparse s{fusion_test::wall_cell(0.05), {}};
  s.cell.fusion.free_min_return_share = share;
  auto scene = fusion_test::wall_scene(3.0);
  scene.black_boxes.push_back({{1.8, -0.2, -0.2}, {2.2, 0.2, 0.2}});
  s.frames = fusion_test::render_all(s.cell, scene);
  std::mt19937 rng(seed);
  std::bernoulli_distribution keep(valid);
  for (auto& f : s.frames.frames)
    for (int v = 0; v < f.depth_m.height(); ++v)
      for (int u = 0; u < f.depth_m.width(); ++u)
        if (!keep(rng)) f.depth_m.at(u, v) = 0.0f;
  return s;
}

int64_t free_count(const fusion::FusedGrid& g, const FusionConfig& f) {
  int64_t n = 0;
  for (int64_t i = 0; i < g.log_odds.size(); ++i) n += g.log_odds.data()[i] <= f.free_threshold;
  return n;
}

TEST(ReturnShare, SparseReturnsFreeTheSpaceInFrontOfThemButNeverAShadowWithoutReturns) {
  for (double share : {1.0, 0.5, 0.25}) {
    const Sparse s = sparse_wall(0.5, share, 7);
    const auto proj = fusion_test::fuse_once(s.cell, s.frames.span(), Integrator::projective);
    const auto ray = fusion_test::fuse_once(s.cell, s.frames.span(), Integrator::raycast);
    const GridGeometry& geo = proj.geometry();
    int64_t shadow = 0, proj_only = 0;
    for (int z = 0; z < geo.nz(); ++z)
      for (int y = 0; y < geo.ny(); ++y)
        for (int x = 0; x < geo.nx(); ++x) {
          const Vec3d lo = geo.min_corner_of({x, y, z}), hi = lo + Vec3d::Constant(0.05);
          const bool pf = proj.log_odds.at(x, y, z) <= s.cell.fusion.free_threshold;
          proj_only += pf && !(ray.log_odds.at(x, y, z) <= s.cell.fusion.free_threshold);
          // The black box and its shadow cone up to the wall (inner part): no return there.
          if (lo.x() < 1.8 || hi.x() > 3.0) continue;
          const double lim = 0.2 * lo.x() / 2.2;
          if (std::max(std::abs(lo.y()), std::abs(hi.y())) > lim || std::max(std::abs(lo.z()), std::abs(hi.z())) > lim)
            continue;
          ++shadow;
          EXPECT_FALSE(pf) << "share " << share << " at " << lo.transpose();
        }
    EXPECT_GT(shadow, 20);
    EXPECT_EQ(proj_only, 0) << "share " << share;  // never freer than ray casting here
    if (share < 1.0) {
      const auto strict = [&] {
        Sparse t = sparse_wall(0.5, 1.0, 7);
        return fusion_test::fuse_once(t.cell, t.frames.span(), Integrator::projective);
      }();
      // With half the pixels missing, the strict rule frees little; a share well below the
      // valid share frees most of what ray casting frees.
      EXPECT_GT(free_count(proj, s.cell.fusion), 3 * free_count(strict, s.cell.fusion)) << "share " << share;
      if (share <= 0.25) {
        EXPECT_GT(double(free_count(proj, s.cell.fusion)), 0.5 * double(free_count(ray, s.cell.fusion))) << share;
      }
    }
  }
}

TEST(ReturnShare, NearerReturnsStillVeto) {
  // A thin bar in front of the wall: with every pixel valid, no voxel overlapping the bar is
  // free under the share rule either.
  WorkcellConfig c = fusion_test::wall_cell(0.05);
  c.fusion.free_min_return_share = 0.25;
  auto scene = fusion_test::wall_scene(3.0);
  scene.boxes.push_back({{1.98, -0.02, -0.5}, {2.02, 0.02, 0.5}});
  const auto frames = fusion_test::render_all(c, scene);
  const auto g = fusion_test::fuse_once(c, frames.span(), Integrator::projective);
  const GridGeometry& geo = g.geometry();
  const Vec3i lo = geo.voxel_of({1.98, -0.02, -0.4}), hi = geo.voxel_of({2.02, 0.02, 0.4});
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) EXPECT_GT(g.log_odds.at(x, y, z), c.fusion.free_threshold);
}

TEST(ReturnShare, ConfigRejectsSharesOutsideTheUnitInterval) {
  const std::string base = "version: 1\nname: t\nbounds_m: {min: [0, 0, 0], max: [1, 1, 1]}\nvoxel_size_m: 0.05\n";
  for (const char* bad : {"0", "1.5", "-0.2"}) {
    const std::string text = base + "fusion: {free_min_return_share: " + bad + "}\n";
    try {
      load_workcell_text(text, "t.yaml", ".");
      ADD_FAILURE() << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("free_min_return_share"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace cellguard
