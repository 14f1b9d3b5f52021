#pragma once
#include <optional>
// Evaluating a sensor layout: static scene voxels, accessibility, and per robot pose sample
// what every sensor observes with the robots posed there.
#include <functional>
#include <span>
#include <vector>

#include "core/workcell_config.hpp"
#include "placement/coverage.hpp"
#include "placement/observation.hpp"

namespace cellguard::placement {

// Where the robots are at one pose sample (robot_samples.hpp builds them from the robot
// models; tests by hand). Default-constructed (empty) grids mean "no robot".
struct RobotSample {
  BitGrid robots;   // posed occupancy, union over robots
  BitGrid warning;  // warning zones, union over robots
  BitGrid danger;   // danger zones, union over robots (empty: no halt check)
};

// The scene with the robots at sample k (static scene + posed robots). Samples are visited
// in order, one at a time, so an implementation may re-pose one scene (sim::World).
using SceneAtSample = std::function<const RayScene&(int sample)>;

struct EvaluateOptions {
  // Pixel stride of the rendered depth images; 0 = automatic: the largest stride at which
  // neighbouring rays stay within half a voxel of each other everywhere in the grid
  // (stride_for_spacing), so no voxel slips between rays. 1 = every pixel.
  int pixel_stride = 0;
  // The grounded-person rule of the runtime (background/support.hpp): with it, the report
  // also says how much unobserved accessible space a person standing on the floor could
  // reach, which is what the runtime must treat as possibly occupied.
  std::optional<PeopleConfig> people;
  std::vector<AccessFace> access_faces;  // with people: where someone outside may reach in
  // With people: the safety radius of the runtime (safety::safety_radius_m). The report
  // then says at which samples possibly-a-person space comes within it of a danger zone:
  // there the runtime halts the robot with nobody in the cell. < 0: no halt check.
  double safety_radius_m = -1.0;
};

int pixel_stride_for(const SensorView& sensor, const GridGeometry& grid, const EvaluateOptions& options);

// The static part, independent of the sensors: scene voxels and accessibility.
struct StaticAnalysis {
  BitGrid static_occupied;
  BitGrid accessible;
};
StaticAnalysis analyse_static(const RayScene& static_scene, const GridGeometry& grid,
                              std::span<const AccessFace> access_faces);

// What every sensor observes at every sample (samples.size() >= 1).
LayoutObservations evaluate_layout(const SceneAtSample& scene_at, const StaticAnalysis& statics,
                                   std::span<const SensorView> sensors, std::span<const RobotSample> samples,
                                   const EvaluateOptions& options = {});

// A SceneAtSample for a fixed scene (no robots, or robots already in it).
inline SceneAtSample fixed_scene(const RayScene& scene) {
  return [&scene](int) -> const RayScene& { return scene; };
}

}  // namespace cellguard::placement
