#include "safety/safety_zone.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "people/row_bits.hpp"

namespace cellguard::safety {
namespace {

int64_t isqrt_floor(int64_t n) {
  int64_t k = int64_t(std::sqrt(double(n)));
  while (k * k > n) --k;
  while ((k + 1) * (k + 1) <= n) ++k;
  return k;
}

}  // namespace

double safety_radius_m(const PeopleConfig& people, const TimingConfig& timing) {
  return people.max_speed_m_s * timing.danger_horizon_s() + people.intrusion_allowance_m +
         people.measurement_uncertainty_m;
}

ZoneRadius::ZoneRadius(double radius_m, double voxel_size_m) : radius_m_(radius_m), voxel_size_m_(voxel_size_m) {
  if (!(radius_m >= 0.0) || !(voxel_size_m > 0.0))
    throw std::invalid_argument("ZoneRadius: need radius_m >= 0 and voxel_size_m > 0");
  const double q = radius_m / voxel_size_m;
  // A relative 1e-9 in favour of inclusion: a cube exactly r away stays in the zone even
  // when r/s rounds down in floating point.
  const double q2 = q * q;
  max_gap2_ = int64_t(std::floor(q2 + 1e-9 * std::max(1.0, q2)));
  reach_vox_ = int(isqrt_floor(max_gap2_)) + 1;
}

ZoneStencil::ZoneStencil(const ZoneRadius& radius) {
  const int reach = radius.reach_vox();
  for (int dz = -reach; dz <= reach; ++dz)
    for (int dy = -reach; dy <= reach; ++dy) {
      const int64_t rem = radius.max_gap2() - cube_gap2(0, dy, dz);
      if (rem < 0) continue;
      rows.push_back({dy, dz, int(isqrt_floor(rem)) + 1});
    }
}

void materialize_safety_zone(const people::ComponentBuffers& components, int component_id,
                             const ZoneStencil& stencil, BitGrid& out) {
  const GridGeometry& g = out.geometry();
  if (components.labels.geometry() != g)
    throw std::invalid_argument("materialize_safety_zone: output grid geometry differs from the labels");
  const int nx = g.nx();
  for (size_t i = 0; i < components.runs.size(); ++i) {
    const int32_t label = components.run_label[i];
    if (label == people::kNoLabel || (component_id >= 0 && label != component_id)) continue;
    const people::VoxelRun& r = components.runs[i];
    for (const ZoneStencil::Row& s : stencil.rows) {
      const int y = r.y + s.dy, z = r.z + s.dz;
      if (!g.contains(0, y, z)) continue;
      const int x0 = std::max(0, r.x0 - s.x_reach), x1 = std::min(nx - 1, r.x1 + s.x_reach);
      people::set_bits(out.row(y, z), x0, x1);
    }
  }
}

void materialize_safety_zone_reference(const Grid<int32_t>& labels, int component_id,
                                       const ZoneRadius& radius, BitGrid& out) {
  const GridGeometry& g = labels.geometry();
  std::vector<Vec3i> person;
  for (int64_t i = 0; i < g.voxel_count(); ++i)
    if (labels[i] != people::kNoLabel && (component_id < 0 || labels[i] == component_id))
      person.push_back(g.coords(i));
  for (int64_t i = 0; i < g.voxel_count(); ++i) {
    const Vec3i w = g.coords(i);
    for (const Vec3i& v : person) {
      const Vec3i d = w - v;
      if (radius.covers(cube_gap2(d.x(), d.y(), d.z()))) {
        out.set(w);
        break;
      }
    }
  }
}

}  // namespace cellguard::safety
