#pragma once
// People stand on the floor. Unobserved space counts as "possibly a person" only where a
// person standing on the floor could reach it: some part of every person lies in the foot
// layer (below people.foot_height_m above the volume's bottom face, which is the floor), and
// no part of a person is farther than people.max_reach_m horizontally from that part.
//
// So an unobserved voxel is kept only if, within max_reach_m horizontally, some foot-layer
// voxel is not known to be empty (not observed free, not background, not the robot): a place
// where a foot could be. A body is also connected and made of space that is not known empty:
// every part of a person is joined to their foot by a path through the body no longer than
// people.max_body_path_m (foot to the fingertip of a raised arm). So the voxel must also be
// reachable from such a foot through possibly-a-person voxels within that path length (a
// person hidden behind a screen cannot put a hand 1 m beyond the screen's far side). The
// path bound is counted in 26-connected steps (at most max_body_path_m / voxel + 1 of them),
// which over-approximates every Euclidean path of that length.
// Access faces: people may stand just outside the volume, beyond an access face, with their
// feet outside the grid. Every column on such a face counts as a foot for the reach disc, and
// the face layers (any height) are where their arms come in: body paths also start there.
// Legs (people.min_leg_diameter_m): below foot_height_m every person has a leg or shoe whose
// cross-section contains a disc of that diameter. When it is at least sqrt(2) voxels, such a
// disc overlaps a 2 x 2 block of voxels of its layer wherever it lies, and none of them is
// known empty; so a possible foot must lie in a 2 x 2 block of possible voxels. This drops
// the one-voxel skins of unknown along the sides of stands and pedestals, which no leg fits. Why this is needed: corner sensors looking down can only prove space
// free where their rays end on a surface in range; rays through the upper part of a cell end
// far outside it (no return), so the upper volume stays unknown even when the floor below is
// seen empty all around — and without this rule that unknown volume alone would halt every
// robot whose zone reaches up into it.
// Assumptions (documented in docs/background.md): nobody climbs on tables or machines or
// hangs from the frame; some part of every person (legs, or a lying body) lies between
// people.floor_clearance_m and foot_height_m above the floor (the layers below the clearance
// hold the floor's own hit band and are not foot layers); the floor is the bottom face of
// the monitored volume.
#include <span>
#include <vector>

#include "background/internal/support_kernels.hpp"
#include "core/bit_grid.hpp"
#include "core/workcell_config.hpp"

namespace cellguard::background {

class SupportFilter {
 public:
  SupportFilter() = default;
  // access_faces: the workcell's; someone standing just outside such a face may reach in.
  SupportFilter(const GridGeometry& geometry, const PeopleConfig& people, std::span<const AccessFace> access_faces);

  // unobserved &= reachable-from-a-possible-foot. possible_foot: voxels that may hold part of
  // a person (observed foreground or unobserved foreground); the body paths run through
  // possible_foot | unobserved. unobserved may alias possible_foot. No allocation.
  void apply(const BitGrid& possible_foot, BitGrid& unobserved);
  int body_path_steps() const { return steps_; }
  int last_rounds() const { return last_rounds_; }  // growth rounds the last apply() ran (diagnostics)

  int first_foot_layer() const { return first_foot_layer_; }  // 1: the floor's own layer is skipped
  int foot_layers() const { return foot_layers_; }            // one past the last foot layer
  // Reach disc offsets (dx, dy) in voxels; the 2-D footprint map of the last apply().
  const std::vector<uint8_t>& reach_map() const { return reach_; }

 private:
  GridGeometry geometry_;
  int first_foot_layer_ = 0;
  int foot_layers_ = 1;
  std::vector<std::pair<int, int>> disc_rows_;  // (dy, half-width in x)
  std::vector<uint8_t> reach_;                  // nx * ny
  int steps_ = 1;
  int last_rounds_ = 0;
  bool legs_rule_ = false;
  // Bit rows over y (words_per_row words each): possible-foot columns, columns on side access
  // faces (all with z_max), and their reach-disc dilation.
  std::vector<uint64_t> foot_rows_, outside_rows_, reach_rows_;
  BitGrid passable_, seeds_, remaining_, feet_, face_layers_;
  internal::ReachDisc reach_disc_;
  internal::GeodesicGrowth growth_;
};

// The first foot layer: the lowest layer above people.floor_clearance_m (at most the last
// layer below foot_height_m).
int first_foot_layer(const PeopleConfig& people, const GridGeometry& geometry);

// The possible feet (exposed for tests): possible voxels of layers [first, end), with the legs
// rule only those in a 2 x 2 block of possible voxels of their layer.
void select_feet(const BitGrid& possible, int first, int end, bool legs_rule, BitGrid& feet);
// Reference twin of select_feet: voxel by voxel (tests only).
void select_feet_reference(const BitGrid& possible, int first, int end, bool legs_rule, BitGrid& feet);

// Reference twin: per unobserved voxel, search the disc for a foot voxel (slow; tests).
void support_filter_reference(const BitGrid& possible_foot, const PeopleConfig& people,
                              std::span<const AccessFace> access_faces, BitGrid& unobserved);

}  // namespace cellguard::background
