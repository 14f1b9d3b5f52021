// The projective integrator's fast kernels against their simple twins: the same bits.
// ProjectiveOptions::fast_kernels = false runs the reference block classification
// (geometry every cycle), the reference per-voxel rule and the reference splat.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <random>

#include "core/cpu_features.hpp"
#include "fusion/internal/depth_pyramid.hpp"
#include "fusion/internal/integrators.hpp"
#include "fusion_test_util.hpp"

namespace cellguard {
namespace {

using fusion::internal::ProjectiveOptions;

// Preprocesses `frames` into both buffers and integrates with the fast kernels into one and
// the reference twins into the other; the evidence grids and block states must be equal.
// avx2: the AVX2 preprocessing, per-voxel pass and splat where the CPU has AVX2, else the
// SSE / scalar ones.
void integrate_both(const fusion::FusionModel& model, const std::vector<DepthFrame>& frames,
                    fusion::FusionBuffers& fast, fusion::FusionBuffers& slow, bool shortcuts, bool avx2) {
  std::vector<int> active;
  for (int i = 0; i < model.sensor_count(); ++i) {
    fusion::internal::preprocess(model.sensor(i), frames[size_t(i)], fast.sensors[size_t(i)], avx2);
    fusion::internal::preprocess(model.sensor(i), frames[size_t(i)], slow.sensors[size_t(i)], false);
    active.push_back(i);
  }
  fusion::internal::integrate_projective(model, active, fast,
                                         {.block_shortcuts = shortcuts, .fast_kernels = true, .avx2 = avx2});
  fusion::internal::integrate_projective(model, active, slow, {.block_shortcuts = shortcuts, .fast_kernels = false});
}

void expect_same(const fusion::FusionModel& model, const fusion::FusionBuffers& fast,
                 const fusion::FusionBuffers& slow, const std::string& what) {
  int64_t observed = 0;
  for (int i = 0; i < model.sensor_count(); ++i) {
    const auto& a = fast.evidence(i);
    const auto& b = slow.evidence(i);
    int64_t differ = 0;
    for (int64_t k = 0; k < a.size(); ++k) {
      differ += a[k] != b[k];
      observed += b[k] != 0;
    }
    EXPECT_EQ(differ, 0) << what << ", sensor " << i;
    EXPECT_EQ(fast.sensors[size_t(i)].block_state, slow.sensors[size_t(i)].block_state) << what << ", sensor " << i;
  }
  EXPECT_GT(observed, 1000) << what;  // the comparison saw something
}

// Random boxes (some black), random holes in the depth images: stereo-like dropouts.
synthetic::Scene random_scene(std::mt19937& rng) {
  std::uniform_real_distribution<double> xy(-1.8, 1.8), size(0.03, 0.8), height(0.05, 1.9);
  synthetic::Scene s;
  const int boxes = std::uniform_int_distribution<int>(2, 9)(rng);
  for (int i = 0; i < boxes; ++i) {
    const Vec3d lo(xy(rng), xy(rng), 0.0);
    const Vec3d hi = lo + Vec3d(size(rng), size(rng), height(rng));
    (i % 4 == 3 ? s.black_boxes : s.boxes).push_back({lo, hi});
  }
  return s;
}

std::vector<DepthFrame> render_with_holes(const WorkcellConfig& c, const synthetic::Scene& scene, double hole_share,
                                          std::mt19937& rng) {
  std::vector<DepthFrame> frames;
  std::bernoulli_distribution hole(hole_share);
  for (size_t i = 0; i < c.sensors.size(); ++i) {
    frames.push_back(synthetic::render(c.sensors[i], int(i), scene).frame);
    Image<float>& depth = frames.back().depth_m;
    for (int64_t k = 0; k < depth.size(); ++k)
      if (hole(rng)) depth.data()[k] = 0.0f;
  }
  return frames;
}

TEST(FastKernels, SameBitsAsTheReferenceOnTheDefaultCell) {
  const auto& frames = fusion_test::default_frames();
  for (double voxel : {0.05, 0.02, 0.1})
    for (double share : {0.25, 1.0}) {
      WorkcellConfig c = testbed_workcell();
      set_voxel_size(c, voxel);
      c.fusion.free_min_return_share = share;
      const fusion::FusionModel model(c);
      fusion::FusionBuffers fast(model), slow(model);
      for (bool shortcuts : {true, false})
        for (bool avx2 : {true, false}) {
          integrate_both(model, frames.frames, fast, slow, shortcuts, avx2);
          expect_same(model, fast, slow,
                      "voxel " + std::to_string(voxel) + " share " + std::to_string(share) + " shortcuts " +
                          std::to_string(shortcuts) + " avx2 " + std::to_string(avx2));
        }
    }
}

// Several cycles of random scenes through the same buffers (blocks keep their state from
// one cycle to the next), other block sizes, random sensor poses and holes.
TEST(FastKernels, SameBitsAsTheReferenceOverRandomCycles) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> pos(-2.5, 2.5), up(0.3, 2.6), look(-1.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    WorkcellConfig c = testbed_workcell();
    set_voxel_size(c, trial % 2 ? 0.05 : 0.08);
    c.fusion.free_min_return_share = trial % 3 == 0 ? 1.0 : 0.25;
    for (size_t i = 0; i < c.sensors.size(); ++i)
      if ((trial + int(i)) % 2)  // half the sensors elsewhere, some of them inside the cell
        c.sensors[i].T_world_sensor = look_at({pos(rng), pos(rng), up(rng)}, {look(rng), look(rng), 0.3});
    fusion::FusionModelOptions opt;
    opt.block_voxels = std::array{0, 1, 2, 8, 16, 4}[size_t(trial)];
    const fusion::FusionModel model(c, opt);
    fusion::FusionBuffers fast(model), slow(model);
    for (int cycle = 0; cycle < 3; ++cycle) {
      const auto frames = render_with_holes(c, random_scene(rng), cycle == 1 ? 0.0 : 0.3, rng);
      // Alternate the AVX2 and SSE passes over the cycles of one pair of buffers.
      const bool avx2 = (trial + cycle) % 2 == 0;
      integrate_both(model, frames, fast, slow, true, avx2);
      expect_same(model, fast, slow,
                  "trial " + std::to_string(trial) + " cycle " + std::to_string(cycle) + " avx2 " + std::to_string(avx2));
    }
  }
}

// Byte-equal float arrays (so -0 and +0 differ; empty ones are equal).
bool same_bits(const float* a, const float* b, int64_t na, int64_t nb) {
  return na == nb && (na == 0 || std::memcmp(a, b, size_t(na) * sizeof(float)) == 0);
}
bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return same_bits(a.data(), b.data(), int64_t(a.size()), int64_t(b.size()));
}

// preprocess's AVX2 per-pixel loops (rectification, range test, band lookup) against the
// scalar ones on random depths: no return, NaN, inf, negative, beyond either range limit,
// exactly at them, and image widths that are not a multiple of 8 lanes; with a distorted
// lens (rectify map) and without, under both freeing rules.
TEST(FastKernels, PreprocessAvx2MatchesTheScalarLoops) {
  if (!cpu_has_avx2()) GTEST_SKIP() << "no AVX2 on this CPU: both runs would be the scalar loops";
  std::mt19937 rng(77);
  std::uniform_real_distribution<float> depth(0.0f, 12.0f);
  std::uniform_int_distribution<int> kind(0, 9);
  for (int trial = 0; trial < 8; ++trial) {
    WorkcellConfig c = testbed_workcell();
    c.fusion.free_min_return_share = trial % 2 ? 1.0 : 0.25;
    for (auto& sc : c.sensors) {
      sc.width_px -= trial;  // 0..7 pixels short of a multiple of 8
      sc.intrinsics.cx -= 0.5 * trial;
      if (trial >= 4) sc.intrinsics.distortion = {-0.2, 0.05, 0.001, -0.001, 0.0};
    }
    const fusion::FusionModel model(c);
    fusion::FusionBuffers vec(model), ref(model);
    for (int i = 0; i < model.sensor_count(); ++i) {
      const SensorConfig& sc = c.sensors[size_t(i)];
      DepthFrame f;
      f.depth_m = Image<float>(sc.width_px, sc.height_px);
      for (int64_t k = 0; k < f.depth_m.size(); ++k) {
        const std::array<float, 10> special{0.0f, std::numeric_limits<float>::quiet_NaN(),
                                            std::numeric_limits<float>::infinity(), -1.0f, float(sc.min_range_m),
                                            float(sc.max_range_m), float(sc.max_range_m) * 1.01f,
                                            float(sc.min_range_m) * 0.99f, depth(rng), depth(rng)};
        f.depth_m.data()[k] = special[size_t(kind(rng))];
      }
      auto& a = vec.sensors[size_t(i)];
      auto& b = ref.sensors[size_t(i)];
      fusion::internal::preprocess(model.sensor(i), f, a, true);
      fusion::internal::preprocess(model.sensor(i), f, b, false);
      const std::string what = "trial " + std::to_string(trial) + " sensor " + std::to_string(i);
      EXPECT_EQ(a.valid_pixels, b.valid_pixels) << what;
      EXPECT_GT(b.valid_pixels, 0) << what;
      EXPECT_TRUE(same_bits(a.depth_m.data(), b.depth_m.data(), a.depth_m.size(), b.depth_m.size())) << what;
      EXPECT_TRUE(same_bits(a.free_limit, b.free_limit)) << what;
      EXPECT_TRUE(same_bits(a.occ_limit, b.occ_limit)) << what;
      EXPECT_TRUE(same_bits(a.free_limit_returns, b.free_limit_returns)) << what;  // empty unless share < 1
      EXPECT_EQ(a.returns_sat, b.returns_sat) << what;
    }
  }
}

// The four cells footprint_cells names are the ones reduce() reads.
TEST(FastKernels, FootprintCellsAreTheCellsReduceReads) {
  const fusion::FusionModel model(testbed_workcell());
  const fusion::PyramidLayout& L = model.sensor(2).pyramid;  // 512 x 320
  std::vector<float> cells(size_t(L.cells));
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> val(0.0f, 10.0f);
  for (float& v : cells) v = val(rng);
  const fusion::internal::PyramidView view{&L, cells.data()};
  std::uniform_int_distribution<int> ui(0, L.width[0] - 1), vj(0, L.height[0] - 1), span(0, 80);
  for (int trial = 0; trial < 20000; ++trial) {
    const int i0 = ui(rng), j0 = vj(rng);
    const int i1 = std::min(L.width[0] - 1, i0 + (trial % 3 ? span(rng) % 9 : span(rng)));
    const int j1 = std::min(L.height[0] - 1, j0 + (trial % 3 ? span(rng) % 9 : span(rng)));
    const auto c = fusion::internal::PyramidView::footprint_cells(L, i0, i1, j0, j1);
    const float mn = std::min(std::min(cells[size_t(c[0])], cells[size_t(c[1])]), std::min(cells[size_t(c[2])], cells[size_t(c[3])]));
    const float mx = std::max(std::max(cells[size_t(c[0])], cells[size_t(c[1])]), std::max(cells[size_t(c[2])], cells[size_t(c[3])]));
    ASSERT_EQ(mn, view.min(i0, i1, j0, j1)) << i0 << " " << i1 << " " << j0 << " " << j1;
    ASSERT_EQ(mx, view.max(i0, i1, j0, j1)) << i0 << " " << i1 << " " << j0 << " " << j1;
  }
}

// build_pyramid_fast gives build_pyramid's bits, for min and max, on odd and tiny sizes,
// with no-return (0) and +inf cells.
TEST(FastKernels, PyramidMatchesTheReference) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> val(0.1f, 6.0f);
  std::uniform_int_distribution<int> kind(0, 9);
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {1, 7}, {7, 1}, {2, 3}, {33, 17}, {176, 144}, {512, 320}}) {
    WorkcellConfig c = fusion_test::wall_cell(0.1, 1);
    c.sensors[0].width_px = w;
    c.sensors[0].height_px = h;
    const fusion::FusionModel model(c);
    const fusion::PyramidLayout& L = model.sensor(0).pyramid;
    std::vector<float> a(size_t(L.cells), -1.0f);
    for (int64_t i = 0; i < int64_t(w) * h; ++i) {
      const int k = kind(rng);
      a[size_t(i)] = k == 0 ? 0.0f : k == 1 ? std::numeric_limits<float>::infinity() : val(rng);
    }
    for (int op = 0; op < 2; ++op) {
      std::vector<float> ref = a, fast = a;
      if (op == 0) {
        fusion::internal::build_pyramid(L, ref.data(), [](float x, float y) { return std::min(x, y); });
        fusion::internal::build_pyramid_fast(L, fast.data(), [](float x, float y) { return std::min(x, y); });
      } else {
        fusion::internal::build_pyramid(L, ref.data(), [](float x, float y) { return std::max(x, y); });
        fusion::internal::build_pyramid_fast(L, fast.data(), [](float x, float y) { return std::max(x, y); });
      }
      EXPECT_EQ(ref, fast) << w << " x " << h << " op " << op;
    }
  }
}

}  // namespace
}  // namespace cellguard
