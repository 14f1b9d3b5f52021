#include "background/fixtures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/fixture_bounds.hpp"
#include "core/geometry.hpp"

namespace cellguard::background {

std::vector<Vec3i> fixture_voxels(const GridGeometry& g, const FixtureConfig& f, double inset_m) {
  // Box frame: origin at the box's centre, x and y turned by yaw about +z. A cube grown by
  // inset_m lies in the (convex) box iff its eight corners do. The small tolerance keeps a
  // face that lies exactly on a voxel boundary from losing its layer to rounding.
  const Vec3d half = 0.5 * f.size_m;
  const Pose3d T_box_world =
      pose_from_xyz_rpy(f.at_m + Vec3d(0, 0, half.z()), Vec3d(0, 0, f.yaw_rad)).inverse();
  const Vec3d tol = Vec3d::Constant(1e-9 * g.voxel_size_m());
  const Aabb box{-half - tol, half + tol};
  const Aabb bounds = fixture_bounds_m(f);
  const Vec3i lo = g.voxel_of(bounds.min_m).cwiseMax(Vec3i::Zero());
  const Vec3i hi = g.voxel_of(bounds.max_m).cwiseMin(Vec3i(g.nx() - 1, g.ny() - 1, g.nz() - 1));
  const double e = g.voxel_size_m() + 2.0 * inset_m;
  std::vector<Vec3i> out;
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Vec3d a = g.min_corner_of(Vec3i(x, y, z)) - Vec3d::Constant(inset_m);
        bool all = true;
        for (int k = 0; k < 8 && all; ++k)
          all = box.contains(T_box_world * (a + Vec3d(k & 1 ? e : 0, k & 2 ? e : 0, k & 4 ? e : 0)));
        if (all) out.emplace_back(x, y, z);
      }
  return out;
}

BitGrid fixtures_inside(const GridGeometry& geometry, std::span<const FixtureConfig> fixtures) {
  BitGrid out(geometry);
  for (const auto& f : fixtures)
    for (const Vec3i& v : fixture_voxels(geometry, f, 0.0)) out.set(v);
  return out;
}

FixtureMonitor::FixtureMonitor(const WorkcellConfig& cfg) : geometry_(cfg.grid()) {
  for (const auto& f : cfg.fixtures) {
    Checked c;
    c.id = f.id;
    c.voxels = fixture_voxels(geometry_, f, geometry_.voxel_size_m());
    fixtures_.push_back(std::move(c));
  }
}

void FixtureMonitor::check(const BitGrid& free, std::vector<Fault>& faults) const {
  for (const Checked& f : fixtures_) {
    int seen_free = 0;
    for (const Vec3i& v : f.voxels) seen_free += free.test(v);
    if (seen_free == 0) continue;
    faults.push_back({FaultKind::fixture_missing, f.id,
                      fmt::format("{} of the {} voxels deep inside fixture '{}' are seen free: it is not where the "
                                  "workcell config declares it, so its inside may hold a person",
                                  seen_free, f.voxels.size(), f.id)});
  }
}

}  // namespace cellguard::background
