#pragma once
// Shared helpers of the fusion tests: small programmatic workcells and frame plumbing.
#include <vector>

#include "core/workcell_config.hpp"
#include "fusion/fuse.hpp"
#include "synthetic_scene.hpp"

namespace cellguard::fusion_test {

inline SensorConfig range_camera(const Vec3d& eye, const Vec3d& target, std::string id = "range") {
  SensorConfig s;
  s.id = std::move(id);
  s.modality = Modality::range;
  s.width_px = 176;
  s.height_px = 144;
  s.intrinsics = {220.0, 231.0, 87.5, 71.5, {0, 0, 0, 0, 0}};
  s.T_world_sensor = look_at(eye, target);
  s.min_range_m = 0.1;
  s.max_range_m = 5.0;
  return s;
}

inline SensorConfig stereo_camera(const Vec3d& eye, const Vec3d& target, std::string id = "stereo") {
  SensorConfig s = range_camera(eye, target, std::move(id));
  s.modality = Modality::stereo;
  s.width_px = 512;
  s.height_px = 320;
  s.intrinsics = {426.0, 386.0, 255.5, 159.5, {0, 0, 0, 0, 0}};
  s.min_range_m = 0.5;
  s.max_range_m = 6.0;
  return s;
}

// A corridor-shaped cell looking down +x: a wall at x = wall_x_m fills the view.
inline WorkcellConfig wall_cell(double voxel_m, int n_sensors = 1) {
  WorkcellConfig c;
  c.name = "wall-test";
  c.bounds_min_m = {-0.2, -1.0, -1.0};
  c.bounds_max_m = {4.2, 1.0, 1.0};
  c.voxel_size_m = voxel_m;
  for (int i = 0; i < n_sensors; ++i)
    c.sensors.push_back(range_camera({0, 0, 0}, {1, 0, 0}, "range" + std::to_string(i)));
  return c;
}

inline synthetic::Scene wall_scene(double wall_x_m) {
  synthetic::Scene s;
  s.floor = false;
  s.boxes.push_back({{wall_x_m, -5, -5}, {wall_x_m + 0.3, 5, 5}});
  return s;
}

struct Frames {
  std::vector<DepthFrame> frames;
  std::vector<const DepthFrame*> ptrs;
  std::span<const DepthFrame* const> span() const { return ptrs; }
};

inline Frames render_all(const WorkcellConfig& c, const synthetic::Scene& scene) {
  Frames f;
  for (size_t i = 0; i < c.sensors.size(); ++i)
    f.frames.push_back(synthetic::render(c.sensors[i], int(i), scene).frame);
  for (auto& fr : f.frames) f.ptrs.push_back(&fr);
  return f;
}

// The testbed workcell's frames of synthetic::default_scene(), rendered once per test
// binary (they depend on the sensors and the scene, not on the voxel size).
inline const Frames& default_frames() {
  static const Frames* frames = [] {
    auto* f = new Frames;  // never freed: lives as long as the test binary
    const WorkcellConfig c = testbed_workcell();
    for (size_t i = 0; i < c.sensors.size(); ++i)
      f->frames.push_back(synthetic::render(c.sensors[i], int(i), synthetic::default_scene()).frame);
    for (auto& fr : f->frames) f->ptrs.push_back(&fr);
    return f;
  }();
  return *frames;
}

inline fusion::FusedGrid fuse_once(const WorkcellConfig& c, std::span<const DepthFrame* const> frames,
                                   Integrator integrator) {
  const fusion::FusionModel model(c);
  fusion::FusionBuffers buffers(model);
  fusion::FusedGrid out(model);
  fusion::fuse(model, frames, buffers, out, integrator);
  return out;
}

inline float units(double log_odds) {
  return float(std::round(log_odds * fusion::kEvidenceUnitsPerLogOdds)) / fusion::kEvidenceUnitsPerLogOdds;
}

}  // namespace cellguard::fusion_test
