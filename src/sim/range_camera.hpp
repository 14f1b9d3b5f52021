#pragma once
// Time-of-flight range camera (SwissRanger SR4000-like). A ToF pixel integrates four
// correlation samples (taps C0..C3) one after another during its exposure; here each tap
// traces the same stratified, per-frame jittered set of points of the pixel footprint at a
// time inside its quarter of the exposure. Every ray
// returns amplitude a = reflectivity * cos(incidence) * (r_ref / r)^2 (+ a specular lobe) at
// phase 2 pi r / R_amb; the taps accumulate a cos(phi - k pi/2); range = atan2(C1 - C3,
// C0 - C2) * R_amb / 2 pi, amplitude = |(C0 - C2, C1 - C3)| / 2. So:
//  - a pixel straddling an edge reports a range between the two surfaces (the phasor sum),
//    the paper's mixed pixels;
//  - a surface moving during the exposure feeds different taps different phases: motion
//    blur and motion artifacts that grow with speed;
//  - weak returns (IR-absorbing surfaces, grazing angles, far away) fall below
//    min_ir_return: no return; a specular highlight or a near surface saturates: no return;
//  - returns beyond the ambiguity range (= max range) fold back;
//  - stray light of another range camera exposing at the same time adds a spurious phasor.
// Noise follows sensors/noise_model.hpp (sigma grows with range, falls with the return).
#include <span>

#include "sensors/depth_frame.hpp"
#include "sim/artifacts.hpp"
#include "sim/camera_rays.hpp"
#include "sim/material.hpp"
#include "sim/rng.hpp"
#include "sim/scene.hpp"

namespace cellguard::sim {

// Another range camera whose illumination overlaps this exposure.
struct StrayLight {
  Pose3d T_world_sensor = Pose3d::Identity();
  Intrinsics intrinsics;
  int width_px = 0, height_px = 0;
  double overlap = 0.0;       // share of this exposure during which it illuminates, 0..1
  double phase_rad = 0.0;     // its (unsynchronised) modulation phase offset
};

class RangeCamera {
 public:
  RangeCamera(const SensorConfig& sensor, const Artifacts& artifacts, const MaterialLibrary& materials);
  const CameraRays& rays() const { return rays_; }

  // Renders into out.depth_m / out.intensity (allocated on first use). The scene must hold
  // the exposure's motion; stream seeds the noise. Each footprint ray meets the static scene
  // once (it does not move) and only the dynamic bodies are re-traced per tap, up to the
  // static hit (Scene::intersect_split); the same frames as render_reference, bit for bit.
  void render(const Scene& scene, const Pose3d& T_world_sensor, uint64_t stream,
              std::span<const StrayLight> stray, DepthFrame& out) const;
  // The simple reference: every tap of every footprint point traces the full scene.
  void render_reference(const Scene& scene, const Pose3d& T_world_sensor, uint64_t stream,
                        std::span<const StrayLight> stray, DepthFrame& out) const;

  // Amplitude of one return (exposed for tests): reflectivity, specular lobe, falloff.
  double return_amplitude(const Material& m, double cos_incidence, double range_m) const;
  double reference_range_m() const { return 0.5 * sensor_.max_range_m; }
  double saturation_amplitude() const { return 12.0; }

 private:
  // What the footprint rays of one pixel accumulated.
  struct PixelSum {
    double C[4] = {0, 0, 0, 0};  // the four taps
    bool saturated = false;
    bool any = false;             // some ray returned; first_*: the first one that did
    Vec3d first_p = Vec3d::Zero(), first_n = Vec3d::Zero();
    double first_refl = 0, first_r = 0;
  };
  // One ray's return: amplitude a at phase phi, and what the first return of a pixel keeps.
  struct Return {
    double a = 0, phi = 0, r = 0, refl = 0;
    Vec3d p = Vec3d::Zero(), n = Vec3d::Zero();
  };
  Return make_return(const Hit& hit, const Vec3d& dir) const;
  // Adds a return to tap k.
  void accumulate(const Return& ret, int k, PixelSum& sum) const;
  int footprint_side() const;  // footprint samples per pixel = side * side
  // Interference, phase to range, dropouts and noise: the pixel's depth and intensity.
  void finish_pixel(const Scene& scene, std::span<const StrayLight> stray, int px, int m, const PixelSum& sum,
                    PixelRng& rng, DepthFrame& out) const;

  SensorConfig sensor_;
  Artifacts artifacts_;
  const MaterialLibrary* materials_;
  CameraRays rays_;
};

}  // namespace cellguard::sim
