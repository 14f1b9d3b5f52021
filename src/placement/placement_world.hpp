#pragma once
// The placement tool's view of a scenario: the simulator's own Embree scene (static scene
// geometry and robots as posed link meshes, so the tool sees exactly what the simulated
// sensors see), robot pose samples over the programs with their posed occupancy and
// warning zones, and the static analysis (scene voxels, accessibility).
#include <memory>
#include <span>
#include <vector>

#include "placement/evaluate.hpp"
#include "sim/scenario.hpp"

namespace cellguard::sim {
class World;
class Scene;
}  // namespace cellguard::sim

namespace cellguard::placement {

// The simulator's scene as a RayScene (first hits at exposure time 0).
class SimRayScene final : public RayScene {
 public:
  explicit SimRayScene(const sim::Scene& scene) : scene_(scene) {}
  void first_hits(std::span<const Ray> rays, std::span<float> t_hit_m) const override;

 private:
  const sim::Scene& scene_;
};

struct SampleOptions {
  int samples = 8;  // robot pose samples spread evenly over one program cycle
};

class PlacementWorld {
 public:
  // People are left out (the layout is judged on the empty cell). Throws ConfigError for
  // bad robot models or programs (from sim::World).
  PlacementWorld(sim::Scenario scenario, const SampleOptions& options = {});
  ~PlacementWorld();
  PlacementWorld(const PlacementWorld&) = delete;
  PlacementWorld& operator=(const PlacementWorld&) = delete;

  const WorkcellConfig& workcell() const { return workcell_; }
  GridGeometry grid() const { return workcell_.grid(); }
  const StaticAnalysis& statics() const { return statics_; }
  std::span<const RobotSample> samples() const { return samples_; }
  const std::vector<double>& sample_times_s() const { return sample_times_s_; }
  double cycle_s() const { return cycle_s_; }
  // Re-poses the robots at sample k (single-threaded) and returns the scene.
  SceneAtSample scene_at() const;
  const RayScene& static_scene() const { return *static_rays_; }

 private:
  WorkcellConfig workcell_;
  std::unique_ptr<sim::World> world_;         // static scene + robots
  std::unique_ptr<sim::World> static_world_;  // static scene only
  std::unique_ptr<SimRayScene> rays_, static_rays_;
  StaticAnalysis statics_;
  std::vector<RobotSample> samples_;
  std::vector<double> sample_times_s_;
  double cycle_s_ = 0.0;
};

}  // namespace cellguard::placement
