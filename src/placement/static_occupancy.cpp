#include "placement/static_occupancy.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <mutex>
#include <vector>

namespace cellguard::placement {

namespace {

// All crossings of the line along `axis` through the centre of voxel (a, b) of the other
// two axes, marked into `marks` (voxel coordinates).
void cast_line(const RayScene& scene, const GridGeometry& g, int axis, int a, int b,
               std::vector<Vec3i>& marks) {
  const int ax1 = (axis + 1) % 3, ax2 = (axis + 2) % 3;
  const double s = g.voxel_size_m();
  const Aabb box = g.bounds();
  Vec3d o;
  o[axis] = box.min_m[axis] - s;
  o[ax1] = g.origin_m()[ax1] + (a + 0.5) * s;
  o[ax2] = g.origin_m()[ax2] + (b + 0.5) * s;
  Vec3d d = Vec3d::Zero();
  d[axis] = 1.0;
  const double end_m = box.max_m[axis] + s;
  constexpr double kStepPast = 1e-5;  // restart just past each crossing
  Ray ray;
  ray.dir = d.cast<float>();
  float t = 0.0f;
  double start = o[axis];
  for (int guard = 0; guard < 4 * g.dims()[axis] + 64 && start < end_m; ++guard) {
    Vec3d from = o;
    from[axis] = start;
    ray.origin_m = from.cast<float>();
    ray.t_max_m = float(end_m - start);
    scene.first_hits(std::span<const Ray>(&ray, 1), std::span<float>(&t, 1));
    if (t == kNoHit) return;
    const double hit = start + double(t);
    for (double side : {-kStepPast, kStepPast}) {
      Vec3d p = o;
      p[axis] = hit + side;
      const Vec3i v = g.voxel_of(p);
      if (g.contains(v)) marks.push_back(v);
    }
    start = hit + kStepPast;
  }
}

}  // namespace

void static_occupancy(const RayScene& scene, BitGrid& out) {
  out.clear();
  const GridGeometry& g = out.geometry();
  std::mutex mutex;
  for (int axis = 0; axis < 3; ++axis) {
    const int n1 = g.dims()[(axis + 1) % 3], n2 = g.dims()[(axis + 2) % 3];
    tbb::parallel_for(tbb::blocked_range<int>(0, n2), [&](const tbb::blocked_range<int>& r) {
      std::vector<Vec3i> marks;
      for (int b = r.begin(); b != r.end(); ++b)
        for (int a = 0; a < n1; ++a) cast_line(scene, g, axis, a, b, marks);
      const std::lock_guard<std::mutex> lock(mutex);
      for (const Vec3i& v : marks) out.set(v);
    });
  }
}

}  // namespace cellguard::placement
