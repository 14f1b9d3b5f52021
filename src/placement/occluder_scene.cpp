#include "placement/occluder_scene.hpp"

#include <algorithm>

#include "placement/internal/dda.hpp"

namespace cellguard::placement {

OccluderScene::OccluderScene(const RayScene& base, const BitGrid& occupied) : base_(base), occupied_(occupied) {
  const GridGeometry& g = occupied.geometry();
  Vec3i lo = g.dims(), hi = Vec3i::Constant(-1);
  occupied.for_each_set([&](int x, int y, int z) {
    const Vec3i v(x, y, z);
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  });
  empty_ = hi.x() < 0;
  if (empty_) return;
  box_min_ = lo;
  const double s = g.voxel_size_m();
  box_ = GridGeometry(g.min_corner_of(lo), g.min_corner_of(hi) + Vec3d::Constant(s * 0.999), s);
}

void OccluderScene::first_hits(std::span<const Ray> rays, std::span<float> t_hit_m) const {
  base_.first_hits(rays, t_hit_m);
  if (empty_) return;
  for (size_t i = 0; i < rays.size(); ++i) {
    const double t_end = std::min(double(t_hit_m[i]), double(rays[i].t_max_m));
    const Vec3d o = rays[i].origin_m.cast<double>();
    const Vec3d d = rays[i].dir.cast<double>();
    internal::traverse(box_, o, d, 0.0, t_end, [&](const Vec3i& v, double t_enter, double) {
      if (!occupied_.test(v + box_min_)) return true;
      t_hit_m[i] = float(std::max(t_enter, 1e-6));
      return false;
    });
  }
}

}  // namespace cellguard::placement
