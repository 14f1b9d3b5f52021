#include "people/components.hpp"

#include <gtest/gtest.h>

#include <random>

namespace cellguard::people {
namespace {

GridGeometry small_grid(int nx, int ny, int nz, double voxel_m = 0.05) {
  return GridGeometry(Vec3d::Zero(), Vec3d(nx, ny, nz) * voxel_m, voxel_m);
}

// Random blobs: a few random boxes plus salt noise, so components touch diagonally,
// cross 64-bit word boundaries and include single-voxel noise.
void random_scene(std::mt19937& rng, BitGrid& fg, BitGrid& observed) {
  const GridGeometry& g = fg.geometry();
  fg.clear();
  observed.clear();
  std::uniform_int_distribution<int> nboxes(0, 6);
  const int boxes = nboxes(rng);
  for (int b = 0; b < boxes; ++b) {
    Vec3i lo, hi;
    for (int k = 0; k < 3; ++k) {
      std::uniform_int_distribution<int> p(0, g.dims()[k] - 1);
      const int a = p(rng), c = p(rng);
      lo[k] = std::min(a, c);
      hi[k] = std::min(std::max(a, c), lo[k] + 12);
    }
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) fg.set(x, y, z);
  }
  std::uniform_real_distribution<double> u(0, 1);
  const double salt = u(rng) * 0.25;
  for (int64_t i = 0; i < g.voxel_count(); ++i) {
    const Vec3i v = g.coords(i);
    if (u(rng) < salt) fg.set(v);
    if (fg.test(v) && u(rng) < 0.6) observed.set(v);
  }
}

void expect_same(const std::vector<Component>& fast, const std::vector<Component>& ref) {
  ASSERT_EQ(fast.size(), ref.size());
  for (size_t i = 0; i < fast.size(); ++i) {
    EXPECT_EQ(fast[i].id, ref[i].id);
    EXPECT_EQ(fast[i].voxel_count, ref[i].voxel_count);
    EXPECT_EQ(fast[i].observed_voxels, ref[i].observed_voxels);
    EXPECT_EQ(fast[i].unobserved_voxels, ref[i].unobserved_voxels);
    EXPECT_EQ(fast[i].bbox_min, ref[i].bbox_min);
    EXPECT_EQ(fast[i].bbox_max, ref[i].bbox_max);
    EXPECT_NEAR((fast[i].centroid_m - ref[i].centroid_m).norm(), 0.0, 1e-12);
    EXPECT_EQ(fast[i].track_id, -1);
  }
}

TEST(Components, MatchesBfsReferenceOnRandomScenes) {
  std::mt19937 rng(1234);
  // Buffers reused across cases and geometries: tests the incremental label clearing too.
  ComponentBuffers buffers;
  std::vector<Component> fast, ref;
  Grid<int32_t> ref_labels;
  const GridGeometry grids[] = {small_grid(70, 9, 8), small_grid(64, 7, 6), small_grid(130, 5, 4),
                                small_grid(3, 11, 9)};
  int cases = 0;
  for (const GridGeometry& g : grids) {
    BitGrid fg(g), observed(g);
    for (int rep = 0; rep < 25; ++rep)
      for (int connectivity : {6, 18, 26}) {
        random_scene(rng, fg, observed);
        const int min_blob = std::uniform_int_distribution<int>(1, 12)(rng);
        find_components(fg, observed, connectivity, min_blob, buffers, fast);
        find_components_reference(fg, observed, connectivity, min_blob, ref_labels, ref);
        SCOPED_TRACE(testing::Message() << "case " << cases << " connectivity " << connectivity);
        expect_same(fast, ref);
        ASSERT_TRUE(buffers.labels.values() == ref_labels.values());
        ++cases;
      }
  }
  EXPECT_EQ(cases, 4 * 25 * 3);
}

TEST(Components, ConnectivityDecidesDiagonalContact) {
  const GridGeometry g = small_grid(10, 10, 10);
  BitGrid fg(g), observed(g);
  fg.set(2, 2, 2);
  fg.set(3, 3, 2);  // edge neighbour: 18 and 26
  fg.set(4, 4, 3);  // corner neighbour of (3,3,2): 26 only
  ComponentBuffers b;
  std::vector<Component> out;
  find_components(fg, observed, 6, 1, b, out);
  EXPECT_EQ(out.size(), 3u);
  find_components(fg, observed, 18, 1, b, out);
  EXPECT_EQ(out.size(), 2u);
  find_components(fg, observed, 26, 1, b, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].voxel_count, 3);
}

TEST(Components, PersonBehindScreenIsOneComponentWithBothParts) {
  const GridGeometry g = small_grid(40, 40, 40);
  BitGrid fg(g), observed(g);
  // A 4×4×30 "person": the half with x < 20 is seen, the rest is hidden (unobserved).
  for (int z = 2; z < 32; ++z)
    for (int y = 10; y < 14; ++y)
      for (int x = 18; x < 22; ++x) {
        fg.set(x, y, z);
        if (x < 20) observed.set(x, y, z);
      }
  ComponentBuffers b;
  std::vector<Component> out;
  find_components(fg, observed, 26, 10, b, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].voxel_count, 4 * 4 * 30);
  EXPECT_EQ(out[0].observed_voxels, 2 * 4 * 30);
  EXPECT_EQ(out[0].unobserved_voxels, 2 * 4 * 30);
  EXPECT_EQ(out[0].bbox_min, Vec3i(18, 10, 2));
  EXPECT_EQ(out[0].bbox_max, Vec3i(21, 13, 31));
  EXPECT_NEAR(out[0].centroid_m.x(), 20 * 0.05, 1e-12);
  EXPECT_NEAR(out[0].centroid_m.z(), 17 * 0.05, 1e-12);
  EXPECT_EQ(b.label_at({19, 11, 5}), 0);
  EXPECT_EQ(b.label_at({0, 0, 0}), kNoLabel);
}

TEST(Components, SmallBlobsAreDroppedAndUnlabelled) {
  const GridGeometry g = small_grid(20, 20, 20);
  BitGrid fg(g), observed(g);
  for (int x = 0; x < 9; ++x) fg.set(x, 0, 0);     // 9 voxels: noise at N_p = 10
  for (int x = 0; x < 10; ++x) fg.set(x, 10, 10);  // 10 voxels: a potential person
  ComponentBuffers b;
  std::vector<Component> out;
  find_components(fg, observed, 26, 10, b, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].voxel_count, 10);
  EXPECT_EQ(b.label_at({3, 0, 0}), kNoLabel);
  EXPECT_EQ(b.label_at({3, 10, 10}), 0);
  // Next cycle without the person: its labels are gone.
  fg.clear();
  find_components(fg, observed, 26, 10, b, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(b.label_at({3, 10, 10}), kNoLabel);
}

TEST(Components, RunsSpanningWholeWordsAndRows) {
  const GridGeometry g = small_grid(192, 2, 2);
  BitGrid fg(g), observed(g);
  fg.fill_all();
  ComponentBuffers b;
  std::vector<Component> out;
  find_components(fg, observed, 6, 1, b, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].voxel_count, 192 * 4);
  ASSERT_EQ(b.runs.size(), 4u);
  EXPECT_EQ(b.runs[0].x0, 0);
  EXPECT_EQ(b.runs[0].x1, 191);
}

TEST(Components, RejectsBadConnectivityAndGeometry) {
  const GridGeometry g = small_grid(8, 8, 8);
  BitGrid fg(g), other(small_grid(9, 8, 8));
  ComponentBuffers b;
  std::vector<Component> out;
  EXPECT_THROW(find_components(fg, fg, 8, 1, b, out), std::invalid_argument);
  EXPECT_THROW(find_components(fg, other, 26, 1, b, out), std::invalid_argument);
}

}  // namespace
}  // namespace cellguard::people
