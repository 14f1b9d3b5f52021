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
#include "sim/rng.hpp"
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
    // Fast path: what the static scene alone gives each pixel's ray (its hit, shading and
    // static visibility from the second camera). The static scene and the pixel rays do not
    // change, so this is traced once per (camera, scene, sensor pose) and reused.
    struct StaticPixel {
      Vec3d p_world = Vec3d::Zero();  // the static hit
      float distance_m = 0, gray = 0, z = 0, period = 0;
      uint8_t hit = 0, both = 0;      // both: in the second image and not hidden by static geometry
    };
    std::vector<StaticPixel> static_pixels;
    uint64_t static_camera = 0, static_scene = 0;
    Eigen::Matrix4d static_pose = Eigen::Matrix4d::Zero();
  };
  // Fast path: each ray's static hit comes from the cache in `scratch` (traced on the first
  // frame of a pose); only where a dynamic body may lie on the ray (Scene::dynamic_bounds
  // seen from either camera) are the dynamic bodies traced. The same frames as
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
  // A hit's grayscale (material pattern, shading, projector), true z, stripe period and where
  // the second camera would see it.
  struct Shaded {
    float gray = 0, z = 0, period = 0;
    bool in_view = true;            // inside the second image (always with stereo_occlusion off)
    Vec3d p_right = Vec3d::Zero();  // the point in the second camera's frame
    Vec3d to_dir = Vec3d::Zero();   // unit direction from the second camera to the point
    double shadow_tfar = 0;         // where its shadow ray ends
  };
  Shaded shade(const Hit& hit, const Vec3d& dir, const Vec3d& d_cam, int u, int v, const Mat3d& R,
               const Vec3d& org_right) const;
  void prepare_scratch(Scratch& s, DepthFrame& out) const;
  // Integral images and pass 2 (matching), shared by both renderers.
  void match(uint64_t stream, Scratch& s, DepthFrame& out) const;
  // Pass 1's result for one pixel, with its image noise.
  void store_pixel(size_t px, float gray, float z, float period, uint8_t both, PixelRng& rng, Scratch& s) const;
  template <class Trace, class Shadowed>
  void render_with(const Trace& trace, const Shadowed& shadowed, const Pose3d& T_world_sensor, uint64_t stream,
                   Scratch& scratch, DepthFrame& out) const;

  SensorConfig sensor_;
  Artifacts artifacts_;
  const MaterialLibrary* materials_;
  CameraRays rays_;
  uint64_t id_;  // unique per camera object (keys Scratch::static_pixels)
};

}  // namespace cellguard::sim
