#pragma once
// The one thing the placement tool needs from a scene: the first-hit distance of many rays.
// The real report plugs in the simulator's Embree scene (sim_ray_scene.hpp), so that the
// tool and the simulator see the same geometry; tests use analytic boxes (box_scene.hpp).
#include <limits>
#include <span>

#include "core/geometry.hpp"

namespace cellguard::placement {

struct Ray {
  Vec3f origin_m = Vec3f::Zero();
  Vec3f dir = Vec3f::UnitZ();  // unit length
  float t_max_m = std::numeric_limits<float>::infinity();
};

inline constexpr float kNoHit = std::numeric_limits<float>::infinity();

class RayScene {
 public:
  virtual ~RayScene() = default;
  // t_hit_m[i] = distance along rays[i].dir to the first surface within (0, t_max_m], or
  // kNoHit. Sizes must match. Must be safe to call from several threads at once.
  virtual void first_hits(std::span<const Ray> rays, std::span<float> t_hit_m) const = 0;
};

}  // namespace cellguard::placement
