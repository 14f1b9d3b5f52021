#include "robot/voxel_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "core/config_error.hpp"

namespace cellguard {
namespace {

// Dense byte grid over the link-frame lattice (cell k spans [k c, (k + 1) c)).
struct LocalGrid {
  Vec3i lo, dims;
  std::vector<uint8_t> v;  // 0 empty, 1 surface, 2 outside, 3 interior
  int64_t idx(int x, int y, int z) const { return x + int64_t(dims.x()) * (y + int64_t(dims.y()) * z); }
  bool inside(int x, int y, int z) const {
    return unsigned(x) < unsigned(dims.x()) && unsigned(y) < unsigned(dims.y()) && unsigned(z) < unsigned(dims.z());
  }
};

void mark_box(LocalGrid& g, const Vec3d& mn, const Vec3d& mx, double cell) {
  const Vec3i a = (mn / cell).array().floor().cast<int>().matrix() - g.lo;
  const Vec3i b = (mx / cell).array().floor().cast<int>().matrix() - g.lo;
  for (int z = a.z(); z <= b.z(); ++z)
    for (int y = a.y(); y <= b.y(); ++y)
      for (int x = a.x(); x <= b.x(); ++x) g.v[size_t(g.idx(x, y, z))] = 1;
}

// Subdivides through edge midpoints until every edge is shorter than the cell, then
// marks every cell the small triangle's bounding box touches (a superset of the cells
// the triangle touches, so the surface is covered).
void rasterize(LocalGrid& g, const Vec3d& a, const Vec3d& b, const Vec3d& c, double cell) {
  struct Tri { Vec3d a, b, c; };
  std::vector<Tri> stack{{a, b, c}};
  const double limit2 = cell * cell;
  while (!stack.empty()) {
    const Tri t = stack.back();
    stack.pop_back();
    const double e = std::max({(t.a - t.b).squaredNorm(), (t.b - t.c).squaredNorm(), (t.c - t.a).squaredNorm()});
    if (e < limit2) {
      mark_box(g, t.a.cwiseMin(t.b).cwiseMin(t.c), t.a.cwiseMax(t.b).cwiseMax(t.c), cell);
      continue;
    }
    const Vec3d ab = 0.5 * (t.a + t.b), bc = 0.5 * (t.b + t.c), ca = 0.5 * (t.c + t.a);
    stack.push_back({t.a, ab, ca});
    stack.push_back({ab, t.b, bc});
    stack.push_back({ca, bc, t.c});
    stack.push_back({ab, bc, ca});
  }
}

// 6-connected flood fill of empty cells from the padded border; what stays empty is
// enclosed by the surface: interior.
void fill_interior(LocalGrid& g) {
  std::vector<int64_t> queue{0};
  g.v[0] = 2;
  const int dx[6] = {1, -1, 0, 0, 0, 0}, dy[6] = {0, 0, 1, -1, 0, 0}, dz[6] = {0, 0, 0, 0, 1, -1};
  for (size_t head = 0; head < queue.size(); ++head) {
    const int64_t i = queue[head];
    const int x = int(i % g.dims.x()), y = int((i / g.dims.x()) % g.dims.y()), z = int(i / (int64_t(g.dims.x()) * g.dims.y()));
    for (int n = 0; n < 6; ++n) {
      const int X = x + dx[n], Y = y + dy[n], Z = z + dz[n];
      if (!g.inside(X, Y, Z)) continue;
      uint8_t& c = g.v[size_t(g.idx(X, Y, Z))];
      if (c != 0) continue;
      c = 2;
      queue.push_back(g.idx(X, Y, Z));
    }
  }
  for (auto& c : g.v)
    if (c == 0) c = 3;
}

// The local grid grows with (mesh size / cell)^3 and the subdivision work with
// (triangle size / cell)^2 per triangle: both are capped so that a mesh far too big for
// its cell (a unit mistake, a corrupt vertex) is an error instead of a crash or a hang.
constexpr double kMaxLocalCells = 2e8;     // bytes of the LocalGrid
constexpr double kMaxSubTriangles = 2e8;   // leaves of rasterize() over the whole mesh

LocalGrid make_grid(const TriangleMesh& mesh, double cell) {
  const Aabb box = mesh.bounds();
  // One empty cell of padding on every side so the flood fill can go around. Sized in
  // double first: the cell counts of a huge mesh overflow int.
  const Vec3d lo = (box.min_m / cell).array().floor() - 1.0;
  const Vec3d dims = (box.max_m / cell).array().floor() + 1.0 - lo.array() + 1.0;
  const bool fits = dims.prod() <= kMaxLocalCells && lo.cwiseAbs().maxCoeff() + dims.maxCoeff() < 1e9;
  if (!fits)
    throw ConfigError(fmt::format("mesh bounds [{:.4g} {:.4g} {:.4g}] .. [{:.4g} {:.4g} {:.4g}] m need {:.3g} "
                                  "cells of {} m for its voxel model (expected at most {:.0e} cells, within 1e9 "
                                  "cells of the origin)",
                                  box.min_m.x(), box.min_m.y(), box.min_m.z(), box.max_m.x(), box.max_m.y(),
                                  box.max_m.z(), dims.prod(), cell, kMaxLocalCells));
  LocalGrid g;
  g.lo = lo.cast<int>();
  g.dims = dims.cast<int>();
  g.v.assign(size_t(g.dims.prod()), 0);
  return g;
}

// rasterize() halves every edge until all are below the cell: 4^k leaves for k halvings.
void check_subdivision_work(const TriangleMesh& mesh, double cell) {
  double leaves = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3f& a = mesh.vertices_m[t[0]];
    const Vec3f& b = mesh.vertices_m[t[1]];
    const Vec3f& c = mesh.vertices_m[t[2]];
    const float e2 = std::max({(a - b).squaredNorm(), (b - c).squaredNorm(), (c - a).squaredNorm()});
    const double e = std::sqrt(double(e2));
    if (e >= cell) leaves += std::pow(4.0, std::floor(std::log2(e / cell)) + 1.0);
  }
  if (!(leaves <= kMaxSubTriangles))
    throw ConfigError(fmt::format("mesh triangles are too large for a {} m cell: voxelizing them takes {:.3g} "
                                  "sub-triangles (expected at most {:.0e})",
                                  cell, leaves, kMaxSubTriangles));
}

}  // namespace

VoxelModel voxelize(const TriangleMesh& mesh, double cell_m) {
  VoxelModel vm;
  vm.cell_m = cell_m;
  if (mesh.empty()) return vm;
  vm.watertight = is_watertight(mesh);
  LocalGrid g = make_grid(mesh, cell_m);
  check_subdivision_work(mesh, cell_m);
  for (const auto& t : mesh.triangles)
    rasterize(g, mesh.vertices_m[t[0]].cast<double>(), mesh.vertices_m[t[1]].cast<double>(),
              mesh.vertices_m[t[2]].cast<double>(), cell_m);
  fill_interior(g);
  std::vector<Vec3f> shell, interior;
  for (int z = 0; z < g.dims.z(); ++z)
    for (int y = 0; y < g.dims.y(); ++y)
      for (int x = 0; x < g.dims.x(); ++x) {
        const uint8_t c = g.v[size_t(g.idx(x, y, z))];
        if (c != 1 && c != 3) continue;
        (c == 1 ? vm.surface_cells : vm.interior_cells)++;
        bool is_shell = false;
        for (int n = 0; n < 27 && !is_shell; ++n) {
          const int X = x + n % 3 - 1, Y = y + (n / 3) % 3 - 1, Z = z + n / 9 - 1;
          is_shell = !g.inside(X, Y, Z) || g.v[size_t(g.idx(X, Y, Z))] == 2;
        }
        const Vec3f centre = ((Vec3i(x, y, z) + g.lo).cast<double>() + Vec3d::Constant(0.5)).cast<float>() * float(cell_m);
        (is_shell ? shell : interior).push_back(centre);
      }
  vm.shell_count = int(shell.size());
  vm.points_m = std::move(shell);
  vm.points_m.insert(vm.points_m.end(), interior.begin(), interior.end());
  return vm;
}

namespace {

// Akenine-Moeller separating-axis test of a triangle against an axis-aligned box.
bool triangle_box_overlap(const Vec3d& centre, const Vec3d& half, Vec3d v0, Vec3d v1, Vec3d v2) {
  v0 -= centre;
  v1 -= centre;
  v2 -= centre;
  const Vec3d e[3] = {v1 - v0, v2 - v1, v0 - v2};
  const Vec3d v[3] = {v0, v1, v2};
  for (int i = 0; i < 3; ++i)
    for (int a = 0; a < 3; ++a) {
      const Vec3d axis = Vec3d::Unit(a).cross(e[i]);
      if (axis.squaredNorm() < 1e-30) continue;
      double mn = 1e300, mx = -1e300;
      for (const auto& p : v) {
        mn = std::min(mn, axis.dot(p));
        mx = std::max(mx, axis.dot(p));
      }
      const double r = half.x() * std::abs(axis.x()) + half.y() * std::abs(axis.y()) + half.z() * std::abs(axis.z());
      if (mn > r || mx < -r) return false;
    }
  for (int a = 0; a < 3; ++a) {
    const double mn = std::min({v0[a], v1[a], v2[a]}), mx = std::max({v0[a], v1[a], v2[a]});
    if (mn > half[a] || mx < -half[a]) return false;
  }
  const Vec3d n = e[0].cross(e[1]);
  const double d = n.dot(v0);
  const double r = half.x() * std::abs(n.x()) + half.y() * std::abs(n.y()) + half.z() * std::abs(n.z());
  return std::abs(d) <= r;
}

}  // namespace

std::vector<Vec3i> reference_surface_cells(const TriangleMesh& mesh, double cell_m) {
  std::vector<Vec3i> cells;
  if (mesh.empty()) return cells;
  const LocalGrid g = make_grid(mesh, cell_m);
  for (int z = 0; z < g.dims.z(); ++z)
    for (int y = 0; y < g.dims.y(); ++y)
      for (int x = 0; x < g.dims.x(); ++x) {
        const Vec3i k = Vec3i(x, y, z) + g.lo;
        const Vec3d centre = (k.cast<double>() + Vec3d::Constant(0.5)) * cell_m;
        const Vec3d half = Vec3d::Constant(0.5 * cell_m);
        for (const auto& t : mesh.triangles)
          if (triangle_box_overlap(centre, half, mesh.vertices_m[t[0]].cast<double>(),
                                   mesh.vertices_m[t[1]].cast<double>(), mesh.vertices_m[t[2]].cast<double>())) {
            cells.push_back(k);
            break;
          }
      }
  return cells;
}

}  // namespace cellguard
