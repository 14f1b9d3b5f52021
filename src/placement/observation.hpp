#pragma once
// What one sensor observes (paper §III-A: "casts rays — according to the sensor geometry —
// into a volumetric voxel grid"). Two steps:
//  1. render_depth: one ray per (sampled) pixel through the scene gives the z-depth of the
//     first surface, or 0 where the sensor gets no return (nothing within max range, or the
//     surface is closer than min range).
//  2. observe: a voxel counts as observed when its centre lies in the sensor's image, at
//     least min range away, and no farther along its pixel than the surface plus the
//     surface tolerance (the voxel holding the surface is observed too, as the evidence
//     grid's hit band marks it). Voxels behind the surface, outside the image and along
//     no-return pixels stay unobserved, exactly as the evidence grid leaves them unknown.
// observe_projective is the fast kernel (each voxel looks itself up in the depth image, as
// the fusion's projective integrator does); observe_raycast_reference walks every pixel's
// ray through the voxels (3D DDA, the paper's method) and is its test twin.
#include <string>

#include "core/bit_grid.hpp"
#include "core/image.hpp"
#include "core/workcell_config.hpp"
#include "placement/ray_scene.hpp"
#include "sensors/camera_model.hpp"

namespace cellguard::placement {

struct SensorView {
  std::string id;
  Pose3d T_world_sensor = Pose3d::Identity();
  CameraModel camera;
  double min_range_m = 0.1;
  double max_range_m = 5.0;
};
SensorView sensor_view(const SensorConfig& sensor);

// The depth image of one sensor, sampled every stride_px pixels in u and v (sample (i, j)
// stands for the pixel block [i*stride, i*stride+stride) x [j*stride, ...), its ray goes
// through the block's centre). depth_m: z-depth in the sensor frame, 0 = no return.
struct SampledDepth {
  int stride_px = 1;
  Image<float> depth_m;
};

// The pixel stride at which neighbouring rays are never farther apart than
// max_spacing_m anywhere inside the grid box (the largest sensor-to-corner distance).
int stride_for_spacing(const SensorView& view, const GridGeometry& grid, double max_spacing_m);

// Renders the sampled depth image (TBB-parallel over rows).
void render_depth(const RayScene& scene, const SensorView& view, int stride_px, SampledDepth& out);

// Surface tolerance along the viewing direction: half the voxel's diagonal.
inline double surface_tolerance_m(double voxel_size_m) { return 0.8660254037844386 * voxel_size_m; }

// Fast kernel: clears and fills `out` (the grid of `out` decides the voxels). Parallel over z.
void observe_projective(const SensorView& view, const SampledDepth& depth, BitGrid& out);

// Reference twin: every pixel's centre ray (stride 1), DDA from min range to the first
// surface (or nothing on no return), marking every voxel it passes. Slow; tests only.
void observe_raycast_reference(const RayScene& scene, const SensorView& view, BitGrid& out);

}  // namespace cellguard::placement
