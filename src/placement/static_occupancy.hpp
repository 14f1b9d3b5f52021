#pragma once
// The static scene as voxels: which voxels a surface of the scene passes through. Lines
// through the voxel centres along x, y and z are cast through the grid and every surface
// crossing marks the voxel that holds it (both voxels when it lies on their shared face),
// so a wall is caught by the lines that cross it whatever its orientation, and a closed
// box becomes a closed voxel shell whose inside the accessibility analysis cannot reach.
// Only surfaces are marked: the inside of solids stays unmarked, which is harmless because
// nothing can reach it through the shell.
#include "core/bit_grid.hpp"
#include "placement/ray_scene.hpp"

namespace cellguard::placement {

// Clears and fills `out`.
void static_occupancy(const RayScene& scene, BitGrid& out);

}  // namespace cellguard::placement
