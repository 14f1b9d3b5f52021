#pragma once
// Stereo camera (Tyzx G3-like). The reference (left) camera renders a grayscale image: the
// material's band-limited visible pattern times a simple shading, plus image noise. Depth
// exists where a correlation matcher would find it:
//  - texture: the intensity's standard deviation over the correlation window must reach
//    min_texture (all-black clothing fails, camouflage succeeds, as in Fig. 8a);
//  - visibility: the second camera, baseline_m to the right (+x), must see the same point
//    (inside its image, not occluded): pixels seen by one camera only are invalid;
//  - disparity d = f b / z gets Gaussian noise disparity_sigma_px, so sigma_z = z^2 sigma_d / (f b);
//  - optionally, on a repeated (striped) pattern, a share of pixels match one period off.
// The exposure is short: each pixel samples one time in it, so motion blur stays small.
#include <vector>

#include "sensors/depth_frame.hpp"
#include "sim/artifacts.hpp"
#include "sim/camera_rays.hpp"
#include "sim/material.hpp"
#include "sim/scene.hpp"

namespace cellguard::sim {

class StereoCamera {
 public:
  StereoCamera(const SensorConfig& sensor, const Artifacts& artifacts, const MaterialLibrary& materials);
  const CameraRays& rays() const { return rays_; }

  // Renders into out.depth_m / out.intensity; `scratch` holds per-pixel buffers between the
  // two passes (reuse it across frames to avoid allocation).
  struct Scratch {
    std::vector<float> gray;        // rendered intensity, 0..1
    std::vector<float> z_true;      // 0: no surface within range
    std::vector<float> period_px;   // > 0: repeated pattern, its period in disparity pixels
    std::vector<uint8_t> seen_by_both;
    std::vector<double> sum, sum2;  // integral images
  };
  // Fast path: each ray meets the static scene and, only where a dynamic body may lie on it
  // (Scene::dynamic_bounds seen from either camera), the dynamic bodies; the same frames as
  // render_reference, bit for bit.
  void render(const Scene& scene, const Pose3d& T_world_sensor, uint64_t stream, Scratch& scratch,
              DepthFrame& out) const;
  // The simple reference: every ray traces the full scene.
  void render_reference(const Scene& scene, const Pose3d& T_world_sensor, uint64_t stream, Scratch& scratch,
                        DepthFrame& out) const;

  // Local contrast (standard deviation of intensity) over the window centred on (u, v),
  // from the integral images in scratch. Exposed for tests.
  double local_contrast(const Scratch& s, int u, int v) const;

 private:
  // Both renderers; trace(org, dir, tnear, tfar, time, d_sensor, hit) finds the first hit of
  // the reference camera's ray, shadowed(org, dir, tnear, tfar, time, d_sensor) asks whether
  // the second camera's ray is blocked (d_sensor: the ray's direction in its camera's frame).
  template <class Trace, class Shadowed>
  void render_with(const Trace& trace, const Shadowed& shadowed, const Pose3d& T_world_sensor, uint64_t stream,
                   Scratch& scratch, DepthFrame& out) const;

  SensorConfig sensor_;
  Artifacts artifacts_;
  const MaterialLibrary* materials_;
  CameraRays rays_;
};

}  // namespace cellguard::sim
