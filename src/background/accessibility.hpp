#pragma once
// Accessibility analysis (paper §III-D, its ref. [4]): a voxel is accessible when a path
// of passable (not occupied: free or unknown) voxels leads to it from a passable voxel on
// one of the workcell's access faces, where people can walk in.
//
// Connectivity is 6 (face neighbours). People move through face-connected space; a
// 26-connected fill would leak through the diagonal cracks of a thin, voxelized wall
// (two occupied voxels that touch only along an edge), so the inside of a closed box
// whose wall is one voxel thick and slanted would wrongly become accessible. Any gap a
// person could really pass is several voxels wide and therefore face-connected.
#include <cstdint>
#include <span>
#include <vector>

#include "core/bit_grid.hpp"
#include "core/workcell_config.hpp"

namespace cellguard::background {

// Caller-owned scratch for accessible_space(), sized once for a grid geometry.
struct AccessBuffers {
  AccessBuffers() = default;
  explicit AccessBuffers(const GridGeometry& geometry);
  std::vector<uint64_t> row;  // one row of words
  int sweeps = 0;             // sweeps the last call needed (diagnostics)
};

// out = every passable voxel connected (6-connectivity, through passable voxels) to a
// passable voxel on one of `faces`. Word-parallel: whole runs along x are filled inside
// and across words at once, y and z neighbours are whole-row word operations, and
// forward/backward raster sweeps repeat until nothing changes. No allocation.
// `out` must have passable's geometry; it is overwritten.
void accessible_space(const BitGrid& passable, std::span<const AccessFace> faces, AccessBuffers& buffers,
                      BitGrid& out);

// Reference twin: breadth-first search voxel by voxel (allocates; tests only).
void accessible_space_reference(const BitGrid& passable, std::span<const AccessFace> faces, BitGrid& out);

// out = walls plus every voxel that lies in a one-voxel gap of them: both of its neighbours
// along x, or along y, or along z are walls. The learner seals its walls with this before
// the accessibility analysis. Why it is sound: a voxel the sensors missed in the face of a
// closed object (a grazing view, a surface on a layer boundary) would otherwise open the
// object's inside, but such a gap is at most one voxel (<= 10 cm at the coarsest grid) wide,
// less than any body part a person moves through space with except a hand or an arm (ISO
// 13854: foot 120 mm, leg 180 mm, head 300 mm), so no person can be inside behind it; an
// arm reaching through belongs to a body outside, which the sensors see or which is
// possibly-a-person space itself. Wider gaps stay open. Out-of-grid neighbours are not
// walls. `out` must have walls' geometry; it may not alias walls. No allocation.
void close_one_voxel_gaps(const BitGrid& walls, BitGrid& out);

// Reference twin: voxel by voxel.
void close_one_voxel_gaps_reference(const BitGrid& walls, BitGrid& out);

// out = every passable voxel joined to seeds ∧ passable by a 26-connected path through passable
// voxels (seeds outside passable join nothing): where the shadow tracker's cube dilation,
// masked with the same passable set every cycle, ends up. Runs the support filter's geodesic
// growth kernel without a step bound; allocates its scratch (offline analyses, not the cycle).
void connected_26(const BitGrid& seeds, const BitGrid& passable, BitGrid& out);

// Reference twin: breadth-first search voxel by voxel (tests only).
void connected_26_reference(const BitGrid& seeds, const BitGrid& passable, BitGrid& out);

// Whether voxel v lies in the one-voxel layer of face f (what mark_face_layers sets).
bool in_face_layer(const GridGeometry& g, AccessFace f, const Vec3i& v);

// Sets, in `out`, the voxels of the one-voxel layer of each face in `faces` (not cleared first).
void mark_face_layers(std::span<const AccessFace> faces, BitGrid& out);

}  // namespace cellguard::background
