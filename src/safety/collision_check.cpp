#include "safety/collision_check.hpp"

#include <cmath>
#include <stdexcept>

#include "people/row_bits.hpp"

namespace cellguard::safety {
namespace {

// First voxel of component `id` that is also set in `zone`, if any: overlap is decided
// on the full sets (the boundary query alone would miss a person wholly inside a zone).
bool first_overlap(const people::ComponentBuffers& cb, int id, const BitGrid& zone, Vec3i& voxel) {
  for (int32_t k = cb.component_run_begin[size_t(id)]; k < cb.component_run_begin[size_t(id) + 1]; ++k) {
    const people::VoxelRun& r = cb.runs[size_t(cb.component_runs[size_t(k)])];
    const int x = people::first_bit(zone.row(r.y, r.z), r.x0, r.x1);
    if (x >= 0) {
      voxel = {x, r.y, r.z};
      return true;
    }
  }
  return false;
}

// Gap between component `id` and a zone: 0 on overlap, else the boundary query.
GapQueryResult component_zone_gap(const people::ComponentBuffers& cb, int id, const VoxelSetIndex& person,
                                  const BitGrid& zone, const VoxelSetIndex& zone_index, GapQueryScratch& scratch,
                                  int64_t stop_at_gap2) {
  GapQueryResult r;
  Vec3i v;
  if (first_overlap(cb, id, zone, v)) {
    r.gap2 = 0;
    r.a = r.b = v;
    return r;
  }
  return min_cube_gap(person, zone_index, scratch, stop_at_gap2);
}

bool has_voxels(const BitGrid* grid) { return grid != nullptr && grid->any(); }

}  // namespace

std::string_view to_string(ZoneLevel level) {
  switch (level) {
    case ZoneLevel::clear: return "clear";
    case ZoneLevel::warning: return "warning";
    case ZoneLevel::danger: return "danger";
  }
  return "unknown";
}

CollisionChecker::CollisionChecker(const WorkcellConfig& config)
    : CollisionChecker(config.timing, config.people, config.voxel_size_m) {}

CollisionChecker::CollisionChecker(const TimingConfig& timing, const PeopleConfig& people, double voxel_size_m)
    : timing_(timing), people_(people), radius_(safety::safety_radius_m(people, timing), voxel_size_m) {}

void CollisionChecker::check(const BitGrid& foreground, const BitGrid& observed,
                             const std::vector<people::Component>& components,
                             const people::ComponentBuffers& component_buffers, std::span<const RobotZones> robots,
                             CollisionBuffers& buffers, std::vector<RobotCheck>& out) const {
  const GridGeometry& g = foreground.geometry();
  if (observed.geometry() != g || component_buffers.labels.geometry() != g)
    throw std::invalid_argument("CollisionChecker::check: grids differ in geometry");
  if (g.voxel_size_m() != radius_.voxel_size_m())
    throw std::invalid_argument("CollisionChecker::check: grid voxel size differs from the checker's");
  for (const RobotZones& r : robots)
    if ((r.danger && r.danger->geometry() != g) || (r.warning && r.warning->geometry() != g))
      throw std::invalid_argument("CollisionChecker::check: robot zone grid geometry differs from the foreground");
  if (buffers.foreground_boundary.geometry() != g) {
    buffers.foreground_boundary = BitGrid(g);
    buffers.zone_boundary = BitGrid(g);
  }
  if (!components.empty()) boundary_of(foreground, buffers.foreground_boundary);
  if (buffers.people.size() < components.size()) buffers.people.resize(components.size());
  for (size_t c = 0; c < components.size(); ++c)
    buffers.people[c].build_from_component(component_buffers, int(c), buffers.foreground_boundary);
  out.resize(robots.size());
  for (size_t r = 0; r < robots.size(); ++r)
    check_robot(observed, components, component_buffers, robots[r], buffers, out[r]);
}

void CollisionChecker::check_robot(const BitGrid& observed, const std::vector<people::Component>& components,
                                   const people::ComponentBuffers& cb, const RobotZones& robot,
                                   CollisionBuffers& buffers, RobotCheck& out) const {
  const GridGeometry& g = observed.geometry();
  const double s = g.voxel_size_m();
  out.level = ZoneLevel::clear;
  out.nearest = -1;
  out.min_danger_separation_m = kNoSeparation;
  out.iso = protective_separation(timing_, people_, robot.motion);
  out.contacts.resize(components.size());
  const bool danger = !components.empty() && has_voxels(robot.danger);
  const bool warning = !components.empty() && has_voxels(robot.warning);
  if (danger) {
    boundary_of(*robot.danger, buffers.zone_boundary);
    buffers.danger.build_from_grid(buffers.zone_boundary);
  }
  if (warning) {
    boundary_of(*robot.warning, buffers.zone_boundary);
    buffers.warning.build_from_grid(buffers.zone_boundary);
  }
  for (size_t c = 0; c < components.size(); ++c) {
    const people::Component& comp = components[c];
    ZoneContact& k = out.contacts[c];
    k = ZoneContact{};
    k.component_id = comp.id;
    k.track_id = comp.track_id;
    k.observed_voxels = comp.observed_voxels;
    k.unobserved_voxels = comp.unobserved_voxels;
    if (danger) {
      const GapQueryResult r =
          component_zone_gap(cb, int(c), buffers.people[c], *robot.danger, buffers.danger, buffers.query, -1);
      k.danger_separation_m = std::sqrt(double(r.gap2)) * s;
      k.person_point_m = g.center_of(r.a);
      k.danger_point_m = g.center_of(r.b);
      k.person_point_observed = observed.test(r.a);
      k.in_danger = radius_.covers(r.gap2);
      k.margin_m = k.danger_separation_m - radius_.radius_m();
      if (k.danger_separation_m < out.min_danger_separation_m) {
        out.min_danger_separation_m = k.danger_separation_m;
        out.nearest = int(c);
      }
    }
    if (warning) {
      // Only "within the radius or not" matters here: stop at the first witness.
      const GapQueryResult r = component_zone_gap(cb, int(c), buffers.people[c], *robot.warning, buffers.warning,
                                                  buffers.query, radius_.max_gap2());
      k.in_warning = radius_.covers(r.gap2);
      if (k.in_warning) k.warning_point_m = g.center_of(r.b);
      if (!danger) k.person_point_observed = observed.test(r.a);
    }
    if (k.level() > out.level) out.level = k.level();
  }
}

}  // namespace cellguard::safety
