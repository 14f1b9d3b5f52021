#pragma once
// Triangle meshes: the CAD geometry of robot links, tools, payloads and (reused by the
// simulator) the static scene and the human body model. Loading goes through assimp and
// applies every node transform on the path to a mesh (COLLADA unit scale included).
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/geometry.hpp"

namespace cellguard {

struct TriangleMesh {
  std::vector<Vec3f> vertices_m;
  std::vector<std::array<uint32_t, 3>> triangles;

  bool empty() const { return triangles.empty(); }
  size_t triangle_count() const { return triangles.size(); }
  // Bounds of the vertices; zero box for an empty mesh.
  Aabb bounds() const;
};

// Loads every triangle of a mesh file (binary / ASCII STL, COLLADA, OBJ, anything assimp
// reads), all node transforms applied, vertices multiplied by `scale` (URDF <mesh scale>).
// Identical vertices are welded. Throws ConfigError naming the file when it is missing,
// unreadable or holds no triangles.
TriangleMesh load_mesh(const std::filesystem::path& file, double scale = 1.0);
// Per-axis scale (URDF <mesh scale="sx sy sz">).
TriangleMesh load_mesh(const std::filesystem::path& file, const Vec3d& scale);

// Primitives centred on their frame, as URDF defines them (cylinder along z). The
// polygonal cylinder and sphere circumscribe the true shape, so that a voxelization of
// the mesh is conservative for the primitive.
TriangleMesh make_box(const Vec3d& size_m);
TriangleMesh make_cylinder(double radius_m, double length_m, int segments = 32);
TriangleMesh make_sphere(double radius_m, int subdivisions = 2);

TriangleMesh transform(const TriangleMesh& mesh, const Pose3d& T_new_old);
void append(TriangleMesh& dst, const TriangleMesh& src);

// True when every edge is shared by exactly two triangles with opposite orientation
// (a closed, consistently oriented 2-manifold) after welding coincident vertices.
bool is_watertight(const TriangleMesh& mesh);

}  // namespace cellguard
