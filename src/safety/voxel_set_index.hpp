#pragma once
// Exact minimum cube-gap distance between two voxel sets (a person and a robot zone)
// without building either's dilation.
//
// Only boundary voxels matter: if the sets are disjoint, a closest pair (in the cube-gap
// metric of safety_zone.hpp) can always be found among voxels that have a 6-neighbour
// outside their own set (step an interior voxel towards the other set along its largest
// offset axis: the gap shrinks or stays 0). Overlap is tested separately on the full sets.
// Boundary voxels are bucketed into 8×8×8 cells with tight boxes; a query bounds every
// cell pair by its box gap, evaluates the most promising pair for an upper bound, then
// only the pairs whose bound can still beat it, closest first, with vectorisable inner
// loops over structure-of-arrays coordinates.
#include <cstdint>
#include <limits>
#include <vector>

#include "core/bit_grid.hpp"
#include "core/geometry.hpp"
#include "people/components.hpp"

namespace cellguard::safety {

// out = voxels of `in` with a 6-neighbour not in `in` (outside the grid counts as not
// in). Word-parallel; `out` must share in's geometry.
void boundary_of(const BitGrid& in, BitGrid& out);

class VoxelSetIndex {
 public:
  struct Cell {
    int32_t min[3], max[3];  // tight voxel box of the cell's members, inclusive
    int32_t begin, end;      // range in xs/ys/zs
  };

  void clear();
  // All set voxels of `boundary` (typically boundary_of(zone)).
  void build_from_grid(const BitGrid& boundary);
  // The voxels of component `component_id` that are set in `foreground_boundary`
  // (boundary_of(foreground): for a component this equals its own boundary, since a
  // 6-neighbour inside the foreground is in the same component).
  void build_from_component(const people::ComponentBuffers& components, int component_id,
                            const BitGrid& foreground_boundary);

  bool empty() const { return xs_.empty(); }
  size_t voxel_count() const { return xs_.size(); }
  const std::vector<Cell>& cells() const { return cells_; }
  const int32_t* xs() const { return xs_.data(); }
  const int32_t* ys() const { return ys_.data(); }
  const int32_t* zs() const { return zs_.data(); }

 private:
  void add(int32_t x, int32_t y, int32_t z) {
    in_x_.push_back(x);
    in_y_.push_back(y);
    in_z_.push_back(z);
  }
  void bucket();  // counting sort of in_* into cells

  std::vector<int32_t> in_x_, in_y_, in_z_;  // gathered, unsorted
  std::vector<int32_t> xs_, ys_, zs_;        // sorted by cell
  std::vector<int32_t> cell_of_, cell_start_;
  std::vector<Cell> cells_;
};

struct GapQueryResult {
  int64_t gap2 = std::numeric_limits<int64_t>::max();  // squared cube gap, voxel units
  Vec3i a = Vec3i::Zero();  // the voxel of set A and of set B at that gap
  Vec3i b = Vec3i::Zero();
  bool found() const { return gap2 != std::numeric_limits<int64_t>::max(); }
};

struct GapQueryScratch {
  struct CellPair {
    int64_t bound2;
    int32_t a, b;
  };
  std::vector<CellPair> pairs;
};

// Smallest cube gap between the voxels of a and b. Stops early once a pair with
// gap2 <= stop_at_gap2 is found (pass -1 for the exact minimum).
GapQueryResult min_cube_gap(const VoxelSetIndex& a, const VoxelSetIndex& b, GapQueryScratch& scratch,
                            int64_t stop_at_gap2 = -1);

// Reference twin: every pair.
GapQueryResult min_cube_gap_reference(const std::vector<Vec3i>& a, const std::vector<Vec3i>& b);

}  // namespace cellguard::safety
