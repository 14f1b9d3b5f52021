#include "placement/evaluate.hpp"

#include <stdexcept>

#include "background/accessibility.hpp"
#include "placement/static_occupancy.hpp"

namespace cellguard::placement {

int pixel_stride_for(const SensorView& sensor, const GridGeometry& grid, const EvaluateOptions& options) {
  return options.pixel_stride > 0 ? options.pixel_stride
                                  : stride_for_spacing(sensor, grid, 0.5 * grid.voxel_size_m());
}

StaticAnalysis analyse_static(const RayScene& static_scene, const GridGeometry& grid,
                              std::span<const AccessFace> access_faces) {
  StaticAnalysis a{BitGrid(grid), BitGrid(grid)};
  static_occupancy(static_scene, a.static_occupied);
  BitGrid passable = a.static_occupied;
  passable.invert();
  background::AccessBuffers buffers(grid);
  background::accessible_space(passable, access_faces, buffers, a.accessible);
  return a;
}

LayoutObservations evaluate_layout(const SceneAtSample& scene_at, const StaticAnalysis& statics,
                                   std::span<const SensorView> sensors, std::span<const RobotSample> samples,
                                   const EvaluateOptions& options) {
  if (samples.empty()) throw std::invalid_argument("evaluate_layout: at least one pose sample");
  const GridGeometry& grid = statics.static_occupied.geometry();
  LayoutObservations obs;
  obs.static_occupied = statics.static_occupied;
  obs.accessible = statics.accessible;
  obs.people = options.people;
  obs.access_faces = options.access_faces;
  obs.safety_radius_m = options.safety_radius_m;
  obs.poses.resize(samples.size());
  SampledDepth depth;
  for (size_t p = 0; p < samples.size(); ++p) {
    PoseSample& out = obs.poses[p];
    out.robots = samples[p].robots.word_count() > 0 ? samples[p].robots : BitGrid(grid);
    out.warning = samples[p].warning.word_count() > 0 ? samples[p].warning : BitGrid(grid);
    out.danger = samples[p].danger.word_count() > 0 ? samples[p].danger : BitGrid(grid);
    const RayScene& scene = scene_at(int(p));
    for (const SensorView& s : sensors) {
      render_depth(scene, s, pixel_stride_for(s, grid, options), depth);
      out.observed.emplace_back(grid);
      observe_projective(s, depth, out.observed.back());
    }
  }
  return obs;
}

}  // namespace cellguard::placement
