#include "placement/box_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cellguard::placement {

namespace {
constexpr double kEps = 1e-9;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Slab test in the box frame: the first surface crossing after kEps (the exit when the
// origin lies inside the box, so a camera inside a closed box sees its walls).
double hit_box(const Vec3d& o, const Vec3d& d, const Vec3d& h) {
  double t_in = -kInf, t_out = kInf;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (std::abs(o[a]) > h[a]) return kInf;
      continue;
    }
    double ta = (-h[a] - o[a]) / d[a];
    double tb = (h[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t_in = std::max(t_in, ta);
    t_out = std::min(t_out, tb);
  }
  if (t_in > t_out) return kInf;
  if (t_in > kEps) return t_in;
  if (t_out > kEps) return t_out;
  return kInf;
}
}  // namespace

void BoxScene::add_box(const Pose3d& T_world_box, const Vec3d& half_extent_m) {
  boxes_.push_back({T_world_box.inverse(), half_extent_m});
}

void BoxScene::add_aabb(const Vec3d& min_m, const Vec3d& max_m) {
  Pose3d T = Pose3d::Identity();
  T.translation() = 0.5 * (min_m + max_m);
  add_box(T, 0.5 * (max_m - min_m));
}

void BoxScene::add_plane(const Vec3d& point_m, const Vec3d& normal) {
  const Vec3d n = normal.normalized();
  planes_.push_back({n, n.dot(point_m)});
}

double BoxScene::first_hit(const Vec3d& origin_m, const Vec3d& dir, double t_max_m) const {
  double best = kInf;
  for (const Plane& p : planes_) {
    const double dn = p.normal.dot(dir);
    if (std::abs(dn) < 1e-15) continue;
    const double t = (p.offset_m - p.normal.dot(origin_m)) / dn;
    if (t > kEps) best = std::min(best, t);
  }
  for (const Box& b : boxes_) {
    const Vec3d o = b.T_box_world * origin_m;
    const Vec3d d = b.T_box_world.linear() * dir;
    best = std::min(best, hit_box(o, d, b.half_extent_m));
  }
  return best <= t_max_m ? best : kInf;
}

void BoxScene::first_hits(std::span<const Ray> rays, std::span<float> t_hit_m) const {
  for (size_t i = 0; i < rays.size(); ++i) {
    const double t = first_hit(rays[i].origin_m.cast<double>(), rays[i].dir.cast<double>(), rays[i].t_max_m);
    t_hit_m[i] = std::isfinite(t) ? float(t) : kNoHit;
  }
}

}  // namespace cellguard::placement
