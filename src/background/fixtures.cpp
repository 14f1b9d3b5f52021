#include "background/fixtures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace cellguard::background {

std::vector<Vec3i> fixture_voxels(const GridGeometry& g, const FixtureConfig& f, double inset_m) {
  // Box frame: centred on the bottom face's centre, x and y turned by yaw about +z.
  const double c = std::cos(f.yaw_rad), s = std::sin(f.yaw_rad);
  const Vec3d half(0.5 * f.size_m.x(), 0.5 * f.size_m.y(), 0.5 * f.size_m.z());
  const Vec3d centre = f.at_m + Vec3d(0, 0, half.z());
  // A cube grown by inset_m lies in the (convex) box iff its eight corners do. The small
  // tolerance keeps a face that lies exactly on a voxel boundary from losing its layer to
  // rounding.
  const double tol = 1e-9 * g.voxel_size_m();
  auto inside = [&](const Vec3d& p) {
    const Vec3d d = p - centre;
    const double u = c * d.x() + s * d.y(), v = -s * d.x() + c * d.y();
    return std::abs(u) <= half.x() + tol && std::abs(v) <= half.y() + tol && std::abs(d.z()) <= half.z() + tol;
  };
  const double r = std::hypot(half.x(), half.y());
  const Vec3i lo = g.voxel_of(Vec3d(centre.x() - r, centre.y() - r, f.at_m.z())).cwiseMax(Vec3i::Zero());
  const Vec3i hi = g.voxel_of(Vec3d(centre.x() + r, centre.y() + r, f.at_m.z() + f.size_m.z()))
                       .cwiseMin(Vec3i(g.nx() - 1, g.ny() - 1, g.nz() - 1));
  std::vector<Vec3i> out;
  const double vs = g.voxel_size_m();
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Vec3d a = g.min_corner_of(Vec3i(x, y, z)) - Vec3d::Constant(inset_m);
        const double e = vs + 2.0 * inset_m;
        bool all = true;
        for (int k = 0; k < 8 && all; ++k) all = inside(a + Vec3d(k & 1 ? e : 0, k & 2 ? e : 0, k & 4 ? e : 0));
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
    for (const Vec3i& v : fixture_voxels(geometry_, f, geometry_.voxel_size_m())) c.voxels.push_back(geometry_.index(v));
    fixtures_.push_back(std::move(c));
  }
}

void FixtureMonitor::check(const BitGrid& free, std::vector<Fault>& faults) const {
  for (const Checked& f : fixtures_) {
    int seen_free = 0;
    for (int64_t i : f.voxels) {
      const Vec3i v = geometry_.coords(i);
      seen_free += free.test(v.x(), v.y(), v.z());
    }
    if (seen_free == 0) continue;
    faults.push_back({FaultKind::fixture_missing, f.id,
                      fmt::format("{} of the {} voxels deep inside fixture '{}' are seen free: it is not where the "
                                  "workcell config declares it, so its inside may hold a person",
                                  seen_free, f.voxels.size(), f.id)});
  }
}

}  // namespace cellguard::background
