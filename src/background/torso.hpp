#pragma once
// Hidden people have a torso. Unobserved space is possibly a person only where a person's
// whole body could be: every person has a torso that contains a ball of
// people.min_torso_diameter_m (an adult's chest is at least about 0.2 m deep), and every
// part of a person is joined to that ball's centre by a path through the body no longer
// than people.max_torso_reach_m (chest to the toes, or to the fingertips of a raised arm).
//
// Every voxel the ball overlaps holds part of the person, so none is known to be empty:
// when the diameter is at least 2 * sqrt(3) * m voxels, the ball overlaps the whole
// (2m + 1)^3 block around the voxel holding its centre (each of those voxels has a point
// within sqrt(3) * m voxels of the centre). So a torso centre lies in a "core": a voxel
// whose (2m + 1)^3 block is possible (observed or unobserved foreground). And an
// unobserved voxel is kept only if a path through possible voxels of at most
// floor(max_torso_reach_m / voxel) + 1 26-connected steps joins it to a core. Someone just
// outside an access face has the torso outside: the access-face layers start paths too.
//
// This drops the thin sheets of unknown that no body fits in: the one- and two-voxel skins
// in front of surfaces (the free rule stops short of a surface by the range band), strips
// along the volume's edges seen only at grazing angles, scattered unknown voxels; it keeps
// every hidden space a torso fits in and everything within reach of it. With fewer than
// 2 * sqrt(3) voxels per diameter (m = 0) every possible voxel is a core and the rule
// keeps everything. Voxels outside the grid count as possible for the block test
// (conservative). Assumption (docs/background.md): the torso ball overlaps no background
// voxel (a chest pressed against a surface leaves the ball 2 cm of room to avoid the
// surface's voxel only when the chest is 2 cm deeper than the ball; see the docs).
#include <span>

#include "background/internal/support_kernels.hpp"
#include "core/bit_grid.hpp"
#include "core/workcell_config.hpp"

namespace cellguard::background {

class TorsoFilter {
 public:
  TorsoFilter() = default;
  TorsoFilter(const GridGeometry& geometry, const PeopleConfig& people, std::span<const AccessFace> access_faces);

  // unobserved &= joined-to-a-core; the possible voxels are observed | unobserved. No
  // allocation.
  // feet: the possible feet (SupportFilter::feet()).
  void apply(const BitGrid& observed, const BitGrid& feet, BitGrid& unobserved);
  int core_half_size() const { return m_; }  // m: cores are (2m + 1)^3 blocks
  int reach_steps() const { return steps_; }
  const BitGrid& cores() const { return cores_; }  // of the last apply()

 private:
  GridGeometry geometry_;
  int m_ = 0;
  int steps_ = 1;
  int top_core_layer_ = 0;
  BitGrid possible_, not_possible_, tmp_, cores_, remaining_, face_layers_;
  internal::GeodesicGrowth growth_;
};

// The core half-size m for a torso diameter and voxel size (0: the rule keeps everything).
int torso_core_half_size(double min_torso_diameter_m, double voxel_m);

// Reference twin: block test and breadth-first search voxel by voxel (slow; tests).
void torso_filter_reference(const BitGrid& observed, const PeopleConfig& people,
                            std::span<const AccessFace> access_faces, BitGrid& unobserved);

}  // namespace cellguard::background
