#pragma once
// Ground truth of one rendered frame: what the centre ray of every pixel hits at the middle
// of the exposure, with no sensor artifact.
#include "core/image.hpp"
#include "sim/camera_rays.hpp"
#include "sim/labels.hpp"
#include "sim/scene.hpp"

namespace cellguard::sim {

struct FrameTruth {
  int sensor = -1;
  uint64_t sequence = 0;
  double capture_time_s = 0.0;  // true middle of the exposure (cell time)
  Image<Label> label;           // kNoLabel where the ray hits nothing
  Image<float> depth_m;         // true z-depth; 0 where the ray hits nothing
};

// Traces the centre rays at exposure time 0.5 (the scene holds the exposure's motion).
void render_truth(const Scene& scene, const Pose3d& T_world_sensor, const CameraRays& rays,
                  double max_distance_m, FrameTruth& out);

}  // namespace cellguard::sim
