#pragma once
// People stand on the floor. Unobserved space counts as "possibly a person" only where a
// person standing on the floor could reach it: some part of every person lies in the foot
// layer (below people.foot_height_m above the volume's bottom face, which is the floor), and
// no part of a person is farther than people.max_reach_m horizontally from that part.
//
// So an unobserved voxel is kept only if, within max_reach_m horizontally, some foot-layer
// voxel is not known to be empty (not observed free, not background, not the robot): a place
// where a foot could be. Why this is needed: corner sensors looking down can only prove space
// free where their rays end on a surface in range; rays through the upper part of a cell end
// far outside it (no return), so the upper volume stays unknown even when the floor below is
// seen empty all around — and without this rule that unknown volume alone would halt every
// robot whose zone reaches up into it.
// Assumptions (documented in docs/background.md): nobody climbs on tables or machines or
// hangs from the frame; feet leave the floor by less than foot_height_m (jumps); the floor is
// the bottom face of the monitored volume.
#include <vector>

#include "core/bit_grid.hpp"
#include "core/workcell_config.hpp"

namespace cellguard::background {

class SupportFilter {
 public:
  SupportFilter() = default;
  SupportFilter(const GridGeometry& geometry, const PeopleConfig& people);

  // unobserved &= reachable-from-a-possible-foot. possible_foot: voxels that may hold part of
  // a person (observed foreground or unobserved foreground). No allocation.
  void apply(const BitGrid& possible_foot, BitGrid& unobserved);

  int foot_layers() const { return foot_layers_; }
  // Reach disc offsets (dx, dy) in voxels; the 2-D footprint map of the last apply().
  const std::vector<uint8_t>& reach_map() const { return reach_; }

 private:
  GridGeometry geometry_;
  int foot_layers_ = 1;
  std::vector<std::pair<int, int>> disc_rows_;  // (dy, half-width in x)
  std::vector<uint8_t> foot_;                   // nx * ny
  std::vector<uint8_t> reach_;                  // nx * ny
};

// Reference twin: per unobserved voxel, search the disc for a foot voxel (slow; tests).
void support_filter_reference(const BitGrid& possible_foot, const PeopleConfig& people, BitGrid& unobserved);

}  // namespace cellguard::background
