#pragma once
// The angle-table kernels' in-grid paths eight samples at a time (AVX2), for CPUs that
// have it (robot-internal). Per lane the operations of the 4-lane kernels in arc_sweep.cpp
// (no FMA: the target is "avx2" alone), so the cells are the same bits; the 4-lane kernels
// are their twins (tests/robot/arc_sweep_test.cpp compares them).
#include <array>
#include <cstdint>

#include "core/cpu_features.hpp"
#include "robot/internal/arc_sweep.hpp"

namespace cellguard::robot_internal {

// Cell box (inclusive) that the kernels extend.
struct LaneBox {
  std::array<int, 3> lo, hi;
};

// Sets the byte-addressed cell of every sample of f over the table a: cell (x, y, z) is
// bit x & 7 of byte y * wpr8 + z * nyw8 + (x >> 3). Only for a circle that lies inside the
// grid (circle_inside) and byte indices that fit in 31 bits.
void mark_rotation_inside_avx2(const ArcFrame& f, const ArcAngles& a, uint8_t* bytes, int wpr8, int nyw8, LaneBox& box);
// The same in one layer (x, y): byte y * wpr8 + (x >> 3); box lo/hi [0], [1] only.
void mark_plane_inside_avx2(const ArcFrame& f, const ArcAngles& a, uint8_t* bytes, int wpr8, LaneBox& box);

}  // namespace cellguard::robot_internal
