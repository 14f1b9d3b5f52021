// The hiding path of --explain (runtime/explain.hpp) on hand-made foregrounds.
#include <gtest/gtest.h>

#include "runtime/explain.hpp"

namespace cellguard::runtime {
namespace {

const GridGeometry kGrid(Vec3d::Zero(), Vec3d(2.0, 1.0, 1.0), 0.1);  // 20 x 10 x 10

// An L-shaped corridor of foreground at z = 5: along y = 2 from the x_max face to x = 4,
// then along x = 4 down to the pocket at y = 7.
BitGrid corridor(bool broken = false) {
  BitGrid fg(kGrid);
  for (int x = 4; x < 20; ++x)
    if (!(broken && x == 12)) fg.set(x, 2, 5);
  for (int y = 2; y <= 7; ++y) fg.set(4, y, 5);
  return fg;
}

TEST(HidingPath, FollowsTheForegroundToTheAccessFace) {
  const std::vector<AccessFace> faces{AccessFace::x_max};
  const HidingPath h = hiding_path(corridor(), faces, kGrid.center_of(Vec3i(4, 7, 5)));
  ASSERT_TRUE(h.found);
  EXPECT_EQ(h.face, AccessFace::x_max);
  EXPECT_NEAR(h.entry_m.x(), 1.95, 1e-9);
  EXPECT_NEAR(h.entry_m.y(), 0.25, 1e-9);
  // 26-connected shortest path: the corner is cut by one diagonal step.
  EXPECT_EQ(h.voxels, 15 + 1 + 4);  // x = 19..5, the diagonal to (4, 3), then y = 4..7
  EXPECT_NEAR(h.length_m, 0.1 * (19 - 1) + 0.1 * std::sqrt(2.0), 1e-9);
  ASSERT_GE(h.waypoints_m.size(), 2u);
  EXPECT_EQ(h.waypoints_m.front(), h.entry_m);
  EXPECT_EQ(h.waypoints_m.back(), kGrid.center_of(Vec3i(4, 7, 5)));
  const BitGrid fg = corridor();
  for (const Vec3d& p : h.waypoints_m) EXPECT_TRUE(fg.test(kGrid.voxel_of(p)));
}

TEST(HidingPath, NoPathWhenTheCorridorIsSeenFreeOrTheFaceIsNotAnAccessFace) {
  const Vec3d pocket = kGrid.center_of(Vec3i(4, 7, 5));
  EXPECT_FALSE(hiding_path(corridor(true), std::vector<AccessFace>{AccessFace::x_max}, pocket).found);
  EXPECT_FALSE(hiding_path(corridor(), std::vector<AccessFace>{AccessFace::x_min, AccessFace::y_max}, pocket).found);
  EXPECT_FALSE(hiding_path(corridor(), std::vector<AccessFace>{}, pocket).found);
  // A contact on the face itself is its own way in.
  const HidingPath on_face = hiding_path(corridor(), std::vector<AccessFace>{AccessFace::x_max},
                                         kGrid.center_of(Vec3i(19, 2, 5)));
  ASSERT_TRUE(on_face.found);
  EXPECT_EQ(on_face.voxels, 1);
  EXPECT_DOUBLE_EQ(on_face.length_m, 0.0);
}

}  // namespace
}  // namespace cellguard::runtime
