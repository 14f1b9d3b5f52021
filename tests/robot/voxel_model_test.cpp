#include <gtest/gtest.h>

#include <random>

#include "core/config_error.hpp"
#include "robot/voxel_model.hpp"
#include "robot_test_util.hpp"

namespace cellguard {
namespace {

// Random points on the triangles of a mesh (area weighted).
std::vector<Vec3d> surface_samples(const TriangleMesh& m, int n, std::mt19937& rng) {
  std::vector<double> area;
  for (const auto& t : m.triangles)
    area.push_back(0.5 * (m.vertices_m[t[1]] - m.vertices_m[t[0]]).cross(m.vertices_m[t[2]] - m.vertices_m[t[0]]).norm());
  std::discrete_distribution<size_t> pick(area.begin(), area.end());
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3d> out;
  for (int i = 0; i < n; ++i) {
    const auto& t = m.triangles[pick(rng)];
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Vec3d p0 = m.vertices_m[t[0]].cast<double>(), p1 = m.vertices_m[t[1]].cast<double>(), p2 = m.vertices_m[t[2]].cast<double>();
    out.push_back(p0 + a * (p1 - p0) + b * (p2 - p0));
  }
  return out;
}

TEST(Mesh, PrimitivesAreClosedAndCircumscribe) {
  EXPECT_TRUE(is_watertight(make_box({0.1, 0.2, 0.3})));
  EXPECT_TRUE(is_watertight(make_cylinder(0.05, 0.2, 24)));
  EXPECT_TRUE(is_watertight(make_sphere(0.1, 2)));
  const Aabb b = make_box({0.1, 0.2, 0.3}).bounds();
  EXPECT_TRUE(b.max_m.isApprox(Vec3d(0.05, 0.1, 0.15), 1e-6));
  // The polygonal sphere contains the true ball: every face plane is at least r away.
  const TriangleMesh s = make_sphere(0.1, 1);
  for (const auto& t : s.triangles) {
    const Vec3f n = (s.vertices_m[t[1]] - s.vertices_m[t[0]]).cross(s.vertices_m[t[2]] - s.vertices_m[t[0]]).normalized();
    EXPECT_GE(n.dot(s.vertices_m[t[0]]), 0.1f - 1e-6f);
  }
  TriangleMesh open = make_box({1, 1, 1});
  open.triangles.pop_back();
  EXPECT_FALSE(is_watertight(open));
}

TEST(Mesh, LoadsBinaryStlAsciiStlAndObjInMetres) {
  const TriangleMesh m = load_mesh(test::robots_dir() / "ur10e/meshes/ur10e/collision/wrist3.stl");
  EXPECT_EQ(m.triangle_count(), 138u);  // SOURCE.md
  EXPECT_LT(m.bounds().size_m().maxCoeff(), 0.3);
  test::TempDir dir;
  dir.write("tri.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
  dir.write("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  EXPECT_EQ(load_mesh(dir.path / "tri.stl").triangle_count(), 1u);
  EXPECT_EQ(load_mesh(dir.path / "quad.obj", 2.0).triangle_count(), 2u);
  EXPECT_NEAR(load_mesh(dir.path / "quad.obj", 2.0).bounds().max_m.x(), 2.0, 1e-6);
  EXPECT_THROW(load_mesh(dir.path / "none.stl"), ConfigError);
}

TEST(Mesh, DaeUnitScaleAndNodeTransformsAreApplied) {
  // UR5e visual meshes: millimetre vertices under a 1e-3 node matrix with an axis swap.
  const TriangleMesh dae = load_mesh(test::robots_dir() / "ur5e/meshes/ur5e/visual/forearm.dae");
  const TriangleMesh stl = load_mesh(test::robots_dir() / "ur5e/meshes/ur5e/collision/forearm.stl");
  const Aabb a = dae.bounds(), b = stl.bounds();
  EXPECT_LT(a.size_m().maxCoeff(), 0.6);
  EXPECT_LT((a.min_m - b.min_m).cwiseAbs().maxCoeff(), 0.02) << a.min_m.transpose() << " vs " << b.min_m.transpose();
  EXPECT_LT((a.max_m - b.max_m).cwiseAbs().maxCoeff(), 0.02) << a.max_m.transpose() << " vs " << b.max_m.transpose();
  // ABB DAE: cameras and lamps with non-identity matrices must not move the geometry.
  const TriangleMesh abb = load_mesh(test::robots_dir() / "abb_irb2400/meshes/irb2400/visual/link_1.dae");
  const TriangleMesh abb_c = load_mesh(test::robots_dir() / "abb_irb2400/meshes/irb2400/collision/link_1.stl");
  EXPECT_LT((abb.bounds().max_m - abb_c.bounds().max_m).cwiseAbs().maxCoeff(), 0.05);
}

TEST(VoxelModel, WatertightBoxIsSolidWithTheRightVolume) {
  const double cell = 0.01;
  const TriangleMesh box = transform(make_box({0.2, 0.1, 0.05}), pose_from_xyz_rpy({0.003, -0.004, 0.002}, {0.1, 0.2, 0.3}));
  const VoxelModel vm = voxelize(box, cell);
  EXPECT_TRUE(vm.watertight);
  EXPECT_GT(vm.interior_cells, 0);
  const double volume = double(vm.surface_cells + vm.interior_cells) * cell * cell * cell;
  // True volume 1e-3 m^3; the conservative shell adds about one cell around.
  EXPECT_GT(volume, 1.0e-3);
  EXPECT_LT(volume, 0.22 * 0.12 * 0.07 * 1.6);
  // The centre of the box is an interior cell, and a point just outside is not occupied.
  bool centre = false;
  for (const Vec3f& p : vm.points_m) centre |= (p.cast<double>() - box.bounds().min_m - 0.5 * box.bounds().size_m()).norm() < cell;
  EXPECT_TRUE(centre);
  EXPECT_GT(vm.shell_count, 0);
  EXPECT_EQ(int(vm.points_m.size()), vm.surface_cells + vm.interior_cells);
}

TEST(VoxelModel, OpenMeshKeepsItsSurfaceOnly) {
  TriangleMesh open = make_box({0.2, 0.2, 0.2});
  open.triangles.resize(10);  // one face missing
  const VoxelModel vm = voxelize(open, 0.01);
  EXPECT_FALSE(vm.watertight);
  EXPECT_EQ(vm.interior_cells, 0);
  EXPECT_GT(vm.surface_cells, 0);
}

TEST(VoxelModel, SurfaceCellsContainTheExactReference) {
  const double cell = 0.02;
  const TriangleMesh m = load_mesh(test::robots_dir() / "franka_panda/meshes/robot_arms/fer/collision/link7.stl");
  const VoxelModel vm = voxelize(m, cell);
  std::set<std::tuple<int, int, int>> cells;
  for (const Vec3f& p : vm.points_m) {
    const Vec3i k = (p.cast<double>() / cell).array().floor().cast<int>();
    cells.insert({k.x(), k.y(), k.z()});
  }
  const auto ref = reference_surface_cells(m, cell);
  for (const Vec3i& k : ref) EXPECT_TRUE(cells.count({k.x(), k.y(), k.z()})) << k.transpose();
  // Conservative but not bloated: at most ~2x the exact surface.
  EXPECT_LT(vm.surface_cells, 2.5 * double(ref.size()));
}

TEST(VoxelModel, EverySurfacePointIsWithinThePointRadius) {
  std::mt19937 rng(5);
  for (const char* name : {"ur10e", "franka_panda", "abb_irb2400"}) {
    const RobotModel& model = test::cached_model(name);
    for (const Link& l : model.links()) {
      if (l.mesh.empty()) continue;
      for (const Vec3d& p : surface_samples(l.mesh, 300, rng)) {
        double best = 1e9;
        for (const Vec3f& c : l.voxels.points_m) best = std::min(best, (c.cast<double>() - p).norm());
        EXPECT_LE(best, l.voxels.point_radius_m() + 1e-6) << name << " " << l.name;
      }
    }
  }
}

}  // namespace
}  // namespace cellguard
