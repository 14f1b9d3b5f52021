#pragma once
// Voxelization of a link (or tool) mesh at initialization (paper §III-E): every triangle is
// subdivided into four through its edge midpoints until all edges are shorter than the
// model cell; the cells the small triangles touch are marked; a flood fill from outside
// marks the interior. The occupied cells become the link's point cloud (cell centres,
// link frame). Every point of the mesh surface lies within `point_radius_m` of a cloud
// point, which is what makes posing and sweeping conservative.
#include <vector>

#include "robot/mesh.hpp"

namespace cellguard {

struct VoxelModel {
  double cell_m = 0.0;                // model cell edge (half the fused voxel)
  std::vector<Vec3f> points_m;        // occupied cell centres, shell first, then interior
  int shell_count = 0;                // points_m[0, shell_count): cells with an empty 26-neighbour
  int surface_cells = 0;              // cells touched by the surface
  int interior_cells = 0;             // cells filled by the flood fill
  bool watertight = false;            // mesh topology check (is_watertight)
  // Every surface (and interior) point lies within this distance of a cloud point.
  double point_radius_m() const { return 0.8660254037844386 * cell_m; }
};

// Empty model for an empty mesh. Throws ConfigError when the mesh is far too big for the
// cell (more than 200 million local cells, or 200 million sub-triangles of work).
VoxelModel voxelize(const TriangleMesh& mesh_link, double cell_m);

// Reference twin: surface cells by brute force (each cell tested against each triangle
// with an exact box-triangle overlap test). Used by tests only; slow.
std::vector<Vec3i> reference_surface_cells(const TriangleMesh& mesh_link, double cell_m);

}  // namespace cellguard
