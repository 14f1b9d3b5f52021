#pragma once
// Voxel traversal along a ray (Amanatides & Woo 1987): visits, in order, every voxel of a
// grid that the segment origin + t * dir, t in [t0, t1], passes through, with the t at which
// the ray enters and leaves it. Shared by the voxel occluder scene and the ray-cast
// reference observation kernel.
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/grid_geometry.hpp"

namespace cellguard::placement::internal {

// Clips [t0, t1] to the grid box; false when the segment misses it.
inline bool clip_to_grid(const GridGeometry& g, const Vec3d& o, const Vec3d& d, double& t0, double& t1) {
  const Aabb box = g.bounds();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (o[a] < box.min_m[a] || o[a] > box.max_m[a]) return false;
      continue;
    }
    const double inv = 1.0 / d[a];
    double ta = (box.min_m[a] - o[a]) * inv;
    double tb = (box.max_m[a] - o[a]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

// f(const Vec3i& voxel, double t_enter, double t_leave) -> bool (false stops the walk).
template <class F>
void traverse(const GridGeometry& g, const Vec3d& o, const Vec3d& d, double t0, double t1, F&& f) {
  if (!clip_to_grid(g, o, d, t0, t1)) return;
  const double s = g.voxel_size_m();
  const double t_mid = t0 + std::min(1e-9, 0.5 * (t1 - t0));
  Vec3i v = g.voxel_of(o + d * t_mid);
  for (int a = 0; a < 3; ++a) v[a] = std::clamp(v[a], 0, g.dims()[a] - 1);
  Vec3i step;
  Vec3d t_next, t_delta;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0) {
      step[a] = 1;
      t_next[a] = (g.origin_m()[a] + (v[a] + 1) * s - o[a]) / d[a];
      t_delta[a] = s / d[a];
    } else if (d[a] < 0) {
      step[a] = -1;
      t_next[a] = (g.origin_m()[a] + v[a] * s - o[a]) / d[a];
      t_delta[a] = -s / d[a];
    } else {
      step[a] = 0;
      t_next[a] = kInf;
      t_delta[a] = kInf;
    }
  }
  double t = t0;
  while (true) {
    int a = 0;
    if (t_next[1] < t_next[a]) a = 1;
    if (t_next[2] < t_next[a]) a = 2;
    const double t_leave = std::min(t_next[a], t1);
    if (!f(static_cast<const Vec3i&>(v), t, t_leave)) return;
    if (t_next[a] >= t1) return;
    t = t_next[a];
    v[a] += step[a];
    if (v[a] < 0 || v[a] >= g.dims()[a]) return;
    t_next[a] += t_delta[a];
  }
}

}  // namespace cellguard::placement::internal
