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

// Sets, in `out`, the voxels of the one-voxel layer of each face in `faces` (not cleared first).
void mark_face_layers(std::span<const AccessFace> faces, BitGrid& out);

}  // namespace cellguard::background
