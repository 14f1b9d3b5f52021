// A single sensor in an empty cell observes exactly its frustum; a wall hides what is
// behind it; the fast projective kernel agrees with the ray-cast reference up to the
// boundary voxels.
#include <gtest/gtest.h>

#include "placement/observation.hpp"
#include "placement/occluder_scene.hpp"
#include "test_scenes.hpp"

namespace cellguard::placement {
namespace {

using testing::add_floor;
using testing::cell_grid;
using testing::Frustum;
using testing::range_camera;

BitGrid observe(const RayScene& scene, const SensorView& v, const GridGeometry& g, int stride = 1) {
  SampledDepth depth;
  render_depth(scene, v, stride, depth);
  BitGrid out(g);
  observe_projective(v, depth, out);
  return out;
}

// Inside the frustum and at least min range away: the analytic answer for a voxel centre.
bool in_frustum(const Frustum& f, const SensorView& v, const Vec3d& p, double tie_m, bool& tie) {
  const double d = f.min_distance(p);
  const double r = (p - f.origin).norm();
  tie = std::abs(d) < tie_m || std::abs(r - v.min_range_m) < tie_m;
  return d > 0 && r >= v.min_range_m;
}

TEST(Observation, SingleSensorInEmptyCellObservesExactlyItsFrustum) {
  const GridGeometry g = cell_grid(0.05);
  BoxScene scene;
  add_floor(scene);  // the only surface: every ray ends on the floor within range
  // Looking steeply down from 1.9 m: the farthest floor hit is ~2.4 m < max range 5 m.
  const SensorView v = range_camera({0.3, -0.2, 1.9}, {0.1, 0.2, 0.0}, "cam", 0.5, 5.0);
  const BitGrid obs = observe(scene, v, g);
  const Frustum f(v);
  int64_t inside = 0, mismatches = 0, ties = 0;
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x) {
        const Vec3d p = g.center_of({x, y, z});
        bool tie = false;
        const bool expect = in_frustum(f, v, p, 1e-9, tie);
        inside += expect;
        if (tie) { ++ties; continue; }
        if (obs.test(x, y, z) != expect) ++mismatches;
      }
  // Tolerance: none, except voxel centres within 1e-9 m of a frustum plane (ties).
  EXPECT_EQ(mismatches, 0);
  EXPECT_LE(ties, 0);
  EXPECT_GT(inside, 5000);
  EXPECT_EQ(obs.count(), inside);
}

TEST(Observation, RaycastReferenceCoversFrustumAndOnlyTouchesBoundaryVoxelsOutsideIt) {
  const GridGeometry g = cell_grid(0.1);
  BoxScene scene;
  add_floor(scene);
  const SensorView v = range_camera({-0.4, 0.5, 1.8}, {0.2, 0.0, 0.0}, "cam", 0.5, 5.0);
  BitGrid ref(g);
  observe_raycast_reference(scene, v, ref);
  const Frustum f(v);
  const double half_diag = 0.5 * std::sqrt(3.0) * g.voxel_size_m();
  int64_t missing = 0, outside_far = 0, outside_boundary = 0;
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x) {
        const Vec3d p = g.center_of({x, y, z});
        bool tie = false;
        const bool expect = in_frustum(f, v, p, 0.0, tie);
        if (expect && !ref.test(x, y, z)) ++missing;
        if (!expect && ref.test(x, y, z)) {
          // A ray touched a voxel whose centre is outside: its box must still reach into
          // the frustum (within half a diagonal of a side plane or of the min-range sphere).
          const bool near_boundary =
              f.min_distance(p) > -half_diag && (p - f.origin).norm() > v.min_range_m - half_diag;
          near_boundary ? ++outside_boundary : ++outside_far;
        }
      }
  EXPECT_EQ(missing, 0);
  EXPECT_EQ(outside_far, 0);
  EXPECT_GT(outside_boundary, 0);  // the reference marks partial voxels, the fast kernel does not
}

TEST(Observation, AWallHidesWhatIsBehindIt) {
  const GridGeometry g = cell_grid(0.05);
  BoxScene scene;
  add_floor(scene);
  scene.add_aabb({0.0, -3.0, 0.0}, {0.1, 3.0, 3.0});  // a wall across the whole cell at x = 0..0.1
  const SensorView v = range_camera({-1.9, 0.0, 1.0}, {1.0, 0.0, 0.8});
  const BitGrid obs = observe(scene, v, g);
  const double tol = surface_tolerance_m(g.voxel_size_m());
  int64_t behind_seen = 0, front_seen = 0;
  obs.for_each_set([&](int x, int y, int z) {
    const Vec3d p = g.center_of({x, y, z});
    if (p.x() > 0.0 + tol) ++behind_seen;
    if (p.x() < 0.0) ++front_seen;
  });
  EXPECT_EQ(behind_seen, 0);
  EXPECT_GT(front_seen, 5000);
  // The wall's own front voxel layer is observed (the surface voxel).
  EXPECT_TRUE(obs.test(g.voxel_of({0.02, 0.0, 1.0})));
}

TEST(Observation, APillarCastsAShadowAndSpaceBesideItStaysSeen) {
  const GridGeometry g = cell_grid(0.05);
  BoxScene scene;
  add_floor(scene);
  scene.add_aabb({-0.2, -0.2, 0.0}, {0.2, 0.2, 1.6});  // a pillar in the middle
  scene.add_aabb({1.95, -3.0, 0.0}, {2.2, 3.0, 3.0});  // a back wall: without it, rays past the
                                                        // pillar meet the floor beyond max range
  const SensorView v = range_camera({-1.9, 0.0, 1.0}, {1.0, 0.0, 0.8});
  const BitGrid obs = observe(scene, v, g);
  EXPECT_FALSE(obs.test(g.voxel_of({1.0, 0.0, 0.8})));   // in the pillar's shadow
  EXPECT_FALSE(obs.test(g.voxel_of({0.0, 0.0, 0.8})));   // inside the pillar
  EXPECT_TRUE(obs.test(g.voxel_of({-0.5, 0.0, 0.8})));   // in front of it
  EXPECT_TRUE(obs.test(g.voxel_of({1.0, 0.9, 0.8})));    // beside the shadow
}

TEST(Observation, NoReturnLeavesSpaceUnobserved) {
  const GridGeometry g = cell_grid(0.1);
  BoxScene scene;  // nothing at all: every pixel has no return
  const SensorView v = range_camera({0.0, 0.0, 1.9}, {0.0, 0.1, 0.0});
  EXPECT_EQ(observe(scene, v, g).count(), 0);
  // A floor beyond max range gives no return either.
  BoxScene far_floor;
  far_floor.add_plane({0, 0, -10.0}, Vec3d::UnitZ());
  EXPECT_EQ(observe(far_floor, v, g).count(), 0);
}

// Voxels where two bit grids differ must lie on the boundary of `ref`: among their 26
// neighbours (and themselves) both an observed and an unobserved voxel of ref.
int64_t interior_disagreements(const BitGrid& fast, const BitGrid& ref) {
  const GridGeometry& g = ref.geometry();
  int64_t bad = 0;
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x) {
        if (fast.test(x, y, z) == ref.test(x, y, z)) continue;
        bool seen = false, unseen = false;
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const Vec3i n(x + dx, y + dy, z + dz);
              if (!g.contains(n)) { unseen = true; continue; }
              (ref.test(n) ? seen : unseen) = true;
            }
        if (!(seen && unseen)) ++bad;
      }
  return bad;
}

TEST(Observation, ProjectiveKernelAgreesWithRaycastReferenceUpToBoundaryVoxels) {
  const GridGeometry g = cell_grid(0.1);
  BoxScene scene;
  add_floor(scene);
  scene.add_aabb({-0.3, -0.2, 0.0}, {0.3, 0.4, 0.9});
  scene.add_aabb({0.8, -1.5, 0.0}, {0.85, -0.3, 1.8});  // a thin screen
  Pose3d T = Pose3d::Identity();
  T.linear() = rotation_from_rpy({0.3, 0.2, 0.7});
  T.translation() = Vec3d(-1.0, 1.0, 0.6);
  scene.add_box(T, {0.3, 0.2, 0.25});
  for (const SensorView& v : {range_camera({1.9, 1.9, 1.95}, {0, 0, 0.5}), range_camera({-1.9, 1.9, 1.0}, {0.5, -0.5, 0.3})}) {
    const BitGrid fast = observe(scene, v, g);
    BitGrid ref(g);
    observe_raycast_reference(scene, v, ref);
    BitGrid extra = fast;
    extra.and_not(ref);
    EXPECT_EQ(interior_disagreements(fast, ref), 0) << v.id;
    // The fast kernel claims (almost) nothing that no ray reached: under 1 % of its voxels
    // (surface voxels whose centre lies just behind a surface another ray hit).
    EXPECT_LT(double(extra.count()), 0.01 * double(fast.count())) << extra.count();
  }
}

TEST(Observation, AutomaticStrideKeepsRaysWithinHalfAVoxel) {
  const GridGeometry g = cell_grid(0.05);
  const SensorView v = range_camera({1.95, 1.95, 1.98}, {0, 0, 0.5});
  EXPECT_EQ(stride_for_spacing(v, g, 0.025), 1);  // 5.8 m away one pixel spans 2.6 cm
  EXPECT_GE(stride_for_spacing(v, cell_grid(0.2), 0.1), 3);
}

TEST(Observation, StridedRenderingOnlyLosesBoundaryVoxels) {
  const GridGeometry g = cell_grid(0.2);
  BoxScene scene;
  add_floor(scene);
  scene.add_aabb({-0.3, -0.2, 0.0}, {0.3, 0.4, 0.9});
  const SensorView v = range_camera({1.9, 1.9, 1.95}, {0, 0, 0.5});
  const int stride = stride_for_spacing(v, g, 0.5 * g.voxel_size_m());
  ASSERT_GT(stride, 1);
  const BitGrid full = observe(scene, v, g, 1);
  const BitGrid strided = observe(scene, v, g, stride);
  EXPECT_EQ(interior_disagreements(strided, full), 0);
}

TEST(OccluderScene, VoxelsOccludeLikeBoxes) {
  const GridGeometry g = cell_grid(0.1);
  BoxScene base;
  add_floor(base);
  BitGrid occ(g);
  BoxScene boxes;  // the same occluder as an analytic box (voxel-aligned)
  add_floor(boxes);
  for (int z = 5; z < 10; ++z)
    for (int y = 18; y < 23; ++y)
      for (int x = 15; x < 25; ++x) occ.set(x, y, z);
  boxes.add_aabb(g.min_corner_of({15, 18, 5}), g.min_corner_of({25, 23, 10}));
  const OccluderScene scene(base, occ);
  const SensorView v = range_camera({1.9, 1.9, 1.95}, {0, 0, 0.5});
  SampledDepth a, b;
  render_depth(scene, v, 1, a);
  render_depth(boxes, v, 1, b);
  int64_t differ = 0;
  for (int64_t i = 0; i < a.depth_m.size(); ++i)
    if (std::abs(a.depth_m[i] - b.depth_m[i]) > 1e-4f) ++differ;
  EXPECT_EQ(differ, 0);
}

}  // namespace
}  // namespace cellguard::placement
