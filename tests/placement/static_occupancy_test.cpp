// Static scene voxels and accessibility: a closed box is not accessible inside, the space
// behind a screen is.
#include <gtest/gtest.h>

#include "placement/evaluate.hpp"
#include "placement/static_occupancy.hpp"
#include "test_scenes.hpp"

namespace cellguard::placement {
namespace {

using testing::add_floor;
using testing::cell_grid;

constexpr AccessFace kSides[] = {AccessFace::x_min, AccessFace::x_max, AccessFace::y_min, AccessFace::y_max};

TEST(StaticOccupancy, MarksSurfacesOfBoxesAndTheFloorLayer) {
  const GridGeometry g = cell_grid(0.05);
  BoxScene scene;
  add_floor(scene);
  scene.add_aabb({0.52, 0.52, 0.0}, {0.98, 0.98, 0.48});
  BitGrid occ(g);
  static_occupancy(scene, occ);
  EXPECT_TRUE(occ.test(g.voxel_of({-1.5, -1.5, 0.01})));   // floor layer
  EXPECT_FALSE(occ.test(g.voxel_of({-1.5, -1.5, 0.3})));
  EXPECT_TRUE(occ.test(g.voxel_of({0.53, 0.7, 0.2})));     // box walls
  EXPECT_TRUE(occ.test(g.voxel_of({0.7, 0.7, 0.47})));
  EXPECT_FALSE(occ.test(g.voxel_of({0.75, 0.75, 0.25})));  // inside: surfaces only
  EXPECT_FALSE(occ.test(g.voxel_of({0.3, 0.7, 0.2})));     // beside it
}

TEST(StaticOccupancy, ClosedBoxIsInaccessibleAndSpaceBehindAScreenIsAccessible) {
  const GridGeometry g = cell_grid(0.05);
  BoxScene scene;
  add_floor(scene);
  Pose3d T = Pose3d::Identity();
  T.linear() = rotation_from_rpy({0.0, 0.0, 0.5});  // slanted walls too
  T.translation() = Vec3d(-1.0, 1.0, 0.3);
  scene.add_box(T, {0.3, 0.25, 0.3});
  scene.add_aabb({1.0, -1.5, 0.0}, {1.02, 0.0, 1.8});  // 2 cm thin screen
  const StaticAnalysis a = analyse_static(scene, g, kSides);
  EXPECT_FALSE(a.accessible.test(g.voxel_of({-1.0, 1.0, 0.3})));
  EXPECT_FALSE(a.accessible.test(g.voxel_of({-1.05, 1.05, 0.2})));
  EXPECT_TRUE(a.accessible.test(g.voxel_of({1.3, -0.7, 1.0})));  // behind the screen
  EXPECT_TRUE(a.static_occupied.test(g.voxel_of({1.01, -0.7, 1.0})));
  EXPECT_TRUE(a.accessible.test(g.voxel_of({0.0, 0.0, 1.0})));
}

}  // namespace
}  // namespace cellguard::placement
