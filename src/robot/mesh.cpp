#include "robot/mesh.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/config.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "core/config_error.hpp"

namespace cellguard {
namespace {

// Appends the triangles of every mesh under `node`, its accumulated transform applied
// (only nodes on the path to a mesh count: cameras and lamps carry no meshes).
void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& T_parent,
             const Vec3d& scale, TriangleMesh& out) {
  const aiMatrix4x4 T = T_parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const auto base = uint32_t(out.vertices_m.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = T * mesh.mVertices[v];
      out.vertices_m.emplace_back(float(p.x * scale.x()), float(p.y * scale.y()), float(p.z * scale.z()));
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;
      out.triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collect(scene, *node.mChildren[c], T, scale, out);
}

// A negative determinant scale mirrors the mesh: flip the winding to keep normals outward.
void fix_winding(TriangleMesh& mesh, const Vec3d& scale) {
  if (scale.x() * scale.y() * scale.z() >= 0) return;
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
}

// Welds vertices with bit-identical coordinates and drops degenerate triangles.
void weld(TriangleMesh& mesh) {
  struct Key {
    float x, y, z;
    bool operator<(const Key& o) const {
      return x != o.x ? x < o.x : (y != o.y ? y < o.y : z < o.z);
    }
  };
  std::map<Key, uint32_t> index;
  std::vector<uint32_t> remap(mesh.vertices_m.size());
  std::vector<Vec3f> verts;
  for (size_t i = 0; i < mesh.vertices_m.size(); ++i) {
    const Vec3f& v = mesh.vertices_m[i];
    auto [it, inserted] = index.emplace(Key{v.x(), v.y(), v.z()}, uint32_t(verts.size()));
    if (inserted) verts.push_back(v);
    remap[i] = it->second;
  }
  std::vector<std::array<uint32_t, 3>> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const std::array<uint32_t, 3> r{remap[t[0]], remap[t[1]], remap[t[2]]};
    if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2]) continue;
    tris.push_back(r);
  }
  mesh.vertices_m = std::move(verts);
  mesh.triangles = std::move(tris);
}

// A non-finite vertex must be caught before welding: NaN breaks the weld's ordering
// (every key compares equal to it), which would silently drop the whole mesh.
void check_finite(const TriangleMesh& mesh, const std::filesystem::path& file) {
  auto text = [](const Vec3f& v) { return fmt::format("({} {} {})", v.x(), v.y(), v.z()); };
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (const uint32_t i : mesh.triangles[t])
      if (!mesh.vertices_m[i].allFinite())
        throw ConfigError(fmt::format("{}: triangle {} (of {}, counted from 0) has a vertex that is not finite: {}",
                                      file.string(), t, mesh.triangles.size(), text(mesh.vertices_m[i])));
  // Vertices no triangle uses still count in bounds().
  for (size_t i = 0; i < mesh.vertices_m.size(); ++i)
    if (!mesh.vertices_m[i].allFinite())
      throw ConfigError(fmt::format("{}: vertex {} is not finite: {}", file.string(), i, text(mesh.vertices_m[i])));
}

void check_scale(const Vec3d& scale, const std::filesystem::path& file) {
  if (!scale.allFinite() || (scale.array() == 0).any())
    throw ConfigError(fmt::format("{}: scale ({} {} {}): expected finite, non-zero factors", file.string(),
                                  scale.x(), scale.y(), scale.z()));
}

}  // namespace

Aabb TriangleMesh::bounds() const {
  if (vertices_m.empty()) return {};
  Vec3f lo = vertices_m[0], hi = vertices_m[0];
  for (const Vec3f& v : vertices_m) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return {lo.cast<double>(), hi.cast<double>()};
}

TriangleMesh load_mesh(const std::filesystem::path& file, double scale) {
  return load_mesh(file, Vec3d::Constant(scale));
}

TriangleMesh load_mesh(const std::filesystem::path& file, const Vec3d& scale) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw ConfigError(file.string() + ": mesh file not found");
  check_scale(scale, file);
  Assimp::Importer importer;
  // Keep the file's own axes: a URDF mesh is expressed in its link frame, so COLLADA's
  // Z_UP must not be turned into assimp's Y_UP. The <unit> scale is still applied.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      file.string(), aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_JoinIdenticalVertices);
  if (!scene || !scene->mRootNode)
    throw ConfigError(file.string() + ": cannot read mesh (" + importer.GetErrorString() + ")");
  TriangleMesh mesh;
  collect(*scene, *scene->mRootNode, aiMatrix4x4(), scale, mesh);
  check_finite(mesh, file);
  fix_winding(mesh, scale);
  weld(mesh);
  if (mesh.empty())
    throw ConfigError(file.string() + ": mesh holds no triangles (expected at least one)");
  return mesh;
}

TriangleMesh make_box(const Vec3d& size_m) {
  TriangleMesh m;
  const Vec3f h = (0.5 * size_m).cast<float>();
  for (int i = 0; i < 8; ++i)
    m.vertices_m.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  // Outward-facing (counter-clockwise seen from outside) quads as two triangles each.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({uint32_t(q[0]), uint32_t(q[1]), uint32_t(q[2])});
    m.triangles.push_back({uint32_t(q[0]), uint32_t(q[2]), uint32_t(q[3])});
  }
  return m;
}

TriangleMesh make_cylinder(double radius_m, double length_m, int segments) {
  segments = std::max(segments, 3);
  TriangleMesh m;
  // Vertices on radius / cos(pi / n): the polygon's edges touch the true circle.
  const double r = radius_m / std::cos(M_PI / segments);
  const float hz = float(0.5 * length_m);
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * M_PI * i / segments;
    m.vertices_m.emplace_back(float(r * std::cos(a)), float(r * std::sin(a)), -hz);
    m.vertices_m.emplace_back(float(r * std::cos(a)), float(r * std::sin(a)), hz);
  }
  const auto bottom = uint32_t(m.vertices_m.size());
  m.vertices_m.emplace_back(0.f, 0.f, -hz);
  m.vertices_m.emplace_back(0.f, 0.f, hz);
  const uint32_t top = bottom + 1;
  for (int i = 0; i < segments; ++i) {
    const uint32_t b0 = 2 * i, t0 = b0 + 1, b1 = 2 * ((i + 1) % segments), t1 = b1 + 1;
    m.triangles.push_back({b0, b1, t1});
    m.triangles.push_back({b0, t1, t0});
    m.triangles.push_back({bottom, b1, b0});
    m.triangles.push_back({top, t0, t1});
  }
  return m;
}

TriangleMesh make_sphere(double radius_m, int subdivisions) {
  // Icosahedron, subdivided, projected to the unit sphere, then scaled so that every
  // face plane lies at least radius_m from the centre (the polyhedron contains the ball).
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                          {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<uint32_t, 3>> f = {
      {0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
      {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = uint32_t(v.size() - 1);
    };
    std::vector<std::array<uint32_t, 3>> g;
    for (const auto& tri : f) {
      const uint32_t a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f = std::move(g);
  }
  double min_plane = 1.0;
  for (const auto& tri : f) {
    const Vec3d n = (v[tri[1]] - v[tri[0]]).cross(v[tri[2]] - v[tri[0]]).normalized();
    min_plane = std::min(min_plane, std::abs(n.dot(v[tri[0]])));
  }
  TriangleMesh m;
  for (const auto& p : v) m.vertices_m.push_back((p * (radius_m / min_plane)).cast<float>());
  m.triangles = std::move(f);
  return m;
}

TriangleMesh transform(const TriangleMesh& mesh, const Pose3d& T_new_old) {
  TriangleMesh out = mesh;
  const Eigen::Isometry3f T = T_new_old.cast<float>();
  for (Vec3f& v : out.vertices_m) v = T * v;
  return out;
}

void append(TriangleMesh& dst, const TriangleMesh& src) {
  const auto base = uint32_t(dst.vertices_m.size());
  dst.vertices_m.insert(dst.vertices_m.end(), src.vertices_m.begin(), src.vertices_m.end());
  for (const auto& t : src.triangles) dst.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

bool is_watertight(const TriangleMesh& input) {
  if (input.empty()) return false;
  TriangleMesh mesh = input;
  weld(mesh);
  // Directed edge counts: closed and consistently oriented when each directed edge
  // appears once and its reverse once.
  std::unordered_map<uint64_t, int> directed;
  directed.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) ++directed[(uint64_t(t[e]) << 32) | t[(e + 1) % 3]];
  for (const auto& [key, n] : directed) {
    if (n != 1) return false;
    const uint64_t rev = (key << 32) | (key >> 32);
    auto it = directed.find(rev);
    if (it == directed.end() || it->second != 1) return false;
  }
  return true;
}

}  // namespace cellguard
