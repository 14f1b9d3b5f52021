#include "runtime/explain.hpp"

#include <cmath>
#include <deque>

namespace cellguard::runtime {

namespace {

// The access face whose layer holds voxel v (the first one, in the order faces lists them).
bool on_face(const GridGeometry& g, std::span<const AccessFace> faces, const Vec3i& v, AccessFace& which) {
  for (AccessFace f : faces) {
    const bool on = (f == AccessFace::x_min && v.x() == 0) || (f == AccessFace::x_max && v.x() == g.nx() - 1) ||
                    (f == AccessFace::y_min && v.y() == 0) || (f == AccessFace::y_max && v.y() == g.ny() - 1) ||
                    (f == AccessFace::z_max && v.z() == g.nz() - 1);
    if (on) {
      which = f;
      return true;
    }
  }
  return false;
}

}  // namespace

HidingPath hiding_path(const BitGrid& foreground, std::span<const AccessFace> faces, const Vec3d& contact_m) {
  const GridGeometry& g = foreground.geometry();
  HidingPath out;
  const Vec3i start = g.voxel_of(contact_m);
  if (!g.contains(start) || faces.empty()) return out;
  std::vector<int64_t> parent(size_t(g.voxel_count()), -2);
  std::deque<Vec3i> queue{start};
  parent[size_t(g.index(start))] = -1;
  int64_t end = -1;
  AccessFace face = AccessFace::x_min;
  if (on_face(g, faces, start, face)) end = g.index(start);
  while (!queue.empty() && end < 0) {
    const Vec3i v = queue.front();
    queue.pop_front();
    for (int dz = -1; dz <= 1 && end < 0; ++dz)
      for (int dy = -1; dy <= 1 && end < 0; ++dy)
        for (int dx = -1; dx <= 1 && end < 0; ++dx) {
          const Vec3i w = v + Vec3i(dx, dy, dz);
          if (!g.contains(w) || !foreground.test(w)) continue;
          const int64_t i = g.index(w);
          if (parent[size_t(i)] != -2) continue;
          parent[size_t(i)] = g.index(v);
          if (on_face(g, faces, w, face)) end = i;
          queue.push_back(w);
        }
  }
  if (end < 0) return out;
  out.found = true;
  out.face = face;
  out.entry_m = g.center_of(g.coords(end));
  const double spacing_m = 0.25;
  double since_m = spacing_m;  // the entry voxel is the first waypoint
  Vec3d prev = out.entry_m;
  for (int64_t i = end; i >= 0; i = parent[size_t(i)]) {
    const Vec3d c = g.center_of(g.coords(i));
    const double step = (c - prev).norm();
    out.length_m += step;
    since_m += step;
    ++out.voxels;
    if (since_m >= spacing_m || parent[size_t(i)] < 0) {
      out.waypoints_m.push_back(c);
      since_m = 0.0;
    }
    prev = c;
  }
  return out;
}

}  // namespace cellguard::runtime
