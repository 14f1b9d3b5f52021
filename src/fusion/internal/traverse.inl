// Amanatides & Woo voxel traversal, clipped to the grid box. Included by integrators.hpp.
#include <cmath>
#include <limits>

namespace cellguard::fusion::internal {

template <class F>
void traverse_voxels(const Vec3i& dims, const Vec3d& o, const Vec3d& dir, double t0, double t1, F&& visit) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {  // slab clipping against [0, dims]
    if (dir[a] == 0.0) {
      if (!(o[a] >= 0.0 && o[a] < dims[a])) return;
      continue;
    }
    double ta = (0.0 - o[a]) / dir[a], tb = (dims[a] - o[a]) / dir[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (!(t0 < t1)) return;
  const Vec3d p = o + dir * t0;
  int v[3], step[3];
  double t_max[3], t_delta[3];
  for (int a = 0; a < 3; ++a) {
    v[a] = std::clamp(int(std::floor(p[a])), 0, dims[a] - 1);
    if (dir[a] > 0.0) {
      step[a] = 1;
      t_max[a] = (v[a] + 1 - o[a]) / dir[a];
      t_delta[a] = 1.0 / dir[a];
    } else if (dir[a] < 0.0) {
      step[a] = -1;
      t_max[a] = (v[a] - o[a]) / dir[a];
      t_delta[a] = -1.0 / dir[a];
    } else {
      step[a] = 0;
      t_max[a] = inf;
      t_delta[a] = inf;
    }
  }
  double t = t0;
  while (t < t1) {
    const int a = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    const double t_out = t_max[a];
    visit(v[0], v[1], v[2], t, t_out);
    t = t_out;
    v[a] += step[a];
    if (v[a] < 0 || v[a] >= dims[a]) return;
    t_max[a] += t_delta[a];
  }
}

}  // namespace cellguard::fusion::internal
