#pragma once
// Synthetic scenes for the safety tests: voxelised boxes and balls, and a helper that
// runs people → zones → checks the way the pipeline does.
#include <vector>

#include "core/bit_grid.hpp"
#include "core/workcell_config.hpp"
#include "people/components.hpp"
#include "people/tracker.hpp"
#include "safety/collision_check.hpp"

namespace cellguard::safety::testing {

// Calls f(v) for every voxel whose centre may lie in [lo_m, hi_m] (a voxel margin).
template <class F>
void for_voxels_near(const GridGeometry& g, const Vec3d& lo_m, const Vec3d& hi_m, F&& f) {
  const Vec3i lo = (g.voxel_of(lo_m) - Vec3i::Ones()).cwiseMax(Vec3i::Zero());
  const Vec3i hi = (g.voxel_of(hi_m) + Vec3i::Ones()).cwiseMin(g.dims() - Vec3i::Ones());
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) f(Vec3i(x, y, z));
}

// The testbed workcell without the intrusion allowance C, so r = v·Δt + Z_d = 0.69 m: the
// geometric tests lay their distances out for that radius (the default C is checked by
// ProtectiveSeparation.MapsConfigToIsoTerms and the zones eval).
inline WorkcellConfig default_cell_without_allowance() {
  WorkcellConfig cfg = testbed_workcell();
  cfg.people.intrusion_allowance_m = 0.0;
  return cfg;
}

// Voxels whose centre lies in the box [min_m, max_m].
inline void add_box(BitGrid& grid, const Vec3d& min_m, const Vec3d& max_m) {
  const GridGeometry& g = grid.geometry();
  for_voxels_near(g, min_m, max_m, [&](const Vec3i& v) {
    const Vec3d c = g.center_of(v);
    if ((c.array() >= min_m.array()).all() && (c.array() <= max_m.array()).all()) grid.set(v);
  });
}

// Voxels whose centre lies within radius_m of centre_m.
inline void add_ball(BitGrid& grid, const Vec3d& centre_m, double radius_m) {
  const GridGeometry& g = grid.geometry();
  const Vec3d r = Vec3d::Constant(radius_m);
  for_voxels_near(g, centre_m - r, centre_m + r, [&](const Vec3i& v) {
    if ((g.center_of(v) - centre_m).squaredNorm() <= radius_m * radius_m) grid.set(v);
  });
}

// One synthetic robot: danger zone a ball whose radius grows with the robot's speed
// (how far it can sweep in Δt), warning zone a larger ball.
struct BallRobot {
  Vec3d centre_m = Vec3d(0, 0, 1.0);
  double body_radius_m = 0.4;
  double speed_m_s = 0.0;
  double danger_radius_m(const TimingConfig& t) const { return body_radius_m + speed_m_s * t.danger_horizon_s(); }
  double warning_radius_m(const TimingConfig& t) const {
    return danger_radius_m(t) + speed_m_s * t.warning_extra_s + 0.1;
  }
};

struct Scene {
  explicit Scene(const GridGeometry& g) : foreground(g), observed(g) {}
  BitGrid foreground, observed;
  people::ComponentBuffers component_buffers;
  std::vector<people::Component> components;
  CollisionBuffers buffers;
  std::vector<RobotCheck> checks;

  // A person seen by the sensors (observed) or hidden (unobserved accessible space).
  void add_person_box(const Vec3d& min_m, const Vec3d& max_m, bool seen = true) {
    BitGrid part(foreground.geometry());
    add_box(part, min_m, max_m);
    foreground |= part;
    if (seen) observed |= part;
  }

  // find_components → (tracker) → check, as the pipeline runs them.
  void run(const CollisionChecker& checker, std::span<const RobotZones> robots, int min_blob = 10,
           people::Tracker* tracker = nullptr, double time_s = 0.0) {
    people::find_components(foreground, observed, 26, min_blob, component_buffers, components);
    if (tracker) tracker->update(time_s, components);
    checker.check(foreground, observed, components, component_buffers, robots, buffers, checks);
  }
};

}  // namespace cellguard::safety::testing
