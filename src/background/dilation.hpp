#pragma once
// Word-parallel morphological dilations of BitGrids, with simple reference twins.
//
// BallDilator: Euclidean ball on voxel centres. A voxel is set when some source voxel's
// centre lies within radius_m of its centre (offsets with |d| * voxel <= radius_m). Used
// for the robot removal mask and the learning exclusion zone: a ball is the tightest
// shape that covers a margin in every direction, so it removes as little space next to
// the robot (where a person may stand) as the margin allows.
//
// dilate_cube: Chebyshev (cube) dilation by k voxels, separable (x, then y, then z), used
// by the shadow tracker, where the motion bound per axis gives exactly a cube.
#include <cstdint>
#include <vector>

#include "core/bit_grid.hpp"

namespace cellguard::background {

class BallDilator {
 public:
  BallDilator() = default;
  BallDilator(const GridGeometry& geometry, double radius_m);

  double radius_m() const { return radius_m_; }
  int radius_vox() const { return k_; }  // largest offset along one axis
  // out = src dilated by the ball. out must not alias src; both have the geometry
  // given at construction. Rows of src that are empty cost nothing. No allocation.
  void apply(const BitGrid& src, BitGrid& out);

 private:
  struct Offset {
    int dy, dz, half_width_x;
  };
  GridGeometry geometry_;
  double radius_m_ = 0.0;
  int k_ = 0;
  std::vector<Offset> offsets_;  // (dy, dz) inside the ball and the x half-width there
  std::vector<uint64_t> xrows_;  // (k + 1) rows: src row dilated along x by 0..k
};

// Reference twin of BallDilator (voxel by voxel; tests only).
void dilate_ball_reference(const BitGrid& src, double radius_m, BitGrid& out);

// out = src dilated by a (2k+1)^3 cube; tmp is scratch of the same geometry. out may
// alias neither src nor tmp. No allocation.
void dilate_cube(const BitGrid& src, int k, BitGrid& tmp, BitGrid& out);

// Reference twin of dilate_cube (tests only).
void dilate_cube_reference(const BitGrid& src, int k, BitGrid& out);

}  // namespace cellguard::background
