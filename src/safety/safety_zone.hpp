#pragma once
// Safety zones (paper §III-F): each potential person grown by how far they could move
// before a halt takes effect, r = v_h·Δt + C + Z_d (see separation.hpp for the terms).
//
// The zone is defined on voxel cubes, not centres: a person voxel v's true content may
// lie anywhere in v's cube, so the zone must hold every voxel w whose cube comes within
// r of v's cube. Two cubes offset by d voxels are apart by s·|g| with
// g_i = max(|d_i| - 1, 0) (the "cube gap"), so
//     w ∈ zone  ⇔  min over person voxels v of gap²(v, w) ≤ (r/s)².
// This is the smallest voxel set that holds the ball of radius r around every point of
// every person voxel (no half-diagonal or rounding slack is lost). The collision check
// uses the same predicate through a boundary min-gap query and never builds the volume;
// materialize_safety_zone() builds it for outputs.
#include <cstdint>
#include <vector>

#include "core/bit_grid.hpp"
#include "core/workcell_config.hpp"
#include "people/components.hpp"

namespace cellguard::safety {

// r = people.max_speed_m_s · timing.danger_horizon_s() + people.intrusion_allowance_m
//     + people.measurement_uncertainty_m.
double safety_radius_m(const PeopleConfig& people, const TimingConfig& timing);

// Squared cube gap in voxel units between two voxels offset by (dx, dy, dz).
inline int32_t cube_gap2(int32_t dx, int32_t dy, int32_t dz) {
  const auto gap = [](int32_t d) { return d < 0 ? (-d > 1 ? -d - 1 : 0) : (d > 1 ? d - 1 : 0); };
  const int32_t gx = gap(dx), gy = gap(dy), gz = gap(dz);
  return gx * gx + gy * gy + gz * gz;
}

// The zone radius in a grid's units: the one predicate shared by check and volume.
class ZoneRadius {
 public:
  ZoneRadius() = default;
  ZoneRadius(double radius_m, double voxel_size_m);
  double radius_m() const { return radius_m_; }
  double voxel_size_m() const { return voxel_size_m_; }
  // Largest squared cube gap (voxel units) still inside the zone.
  int64_t max_gap2() const { return max_gap2_; }
  bool covers(int64_t gap2) const { return gap2 <= max_gap2_; }
  // Largest |offset| along one axis that can be covered: floor(r/s) + 1.
  int reach_vox() const { return reach_vox_; }

 private:
  double radius_m_ = 0.0;
  double voxel_size_m_ = 1.0;
  int64_t max_gap2_ = 0;
  int reach_vox_ = 1;
};

// For each (dy, dz) the x half-width of the zone around one voxel; built once per radius.
struct ZoneStencil {
  struct Row {
    int dy, dz, x_reach;
  };
  std::vector<Row> rows;
  explicit ZoneStencil(const ZoneRadius& radius);
};

// out |= safety zone of component `component_id` (or of all components when -1), from
// the runs of the last find_components(). Stamps each run once per stencil row: about
// runs · π(r/s)² interval fills; meant for outputs, not the cycle's check.
void materialize_safety_zone(const people::ComponentBuffers& components, int component_id,
                             const ZoneStencil& stencil, BitGrid& out);

// Reference twin: every grid voxel against every person voxel. Tiny grids only.
void materialize_safety_zone_reference(const Grid<int32_t>& labels, int component_id,
                                       const ZoneRadius& radius, BitGrid& out);

}  // namespace cellguard::safety
