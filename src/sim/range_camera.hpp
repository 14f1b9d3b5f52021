#pragma once
// Time-of-flight range camera (SwissRanger SR4000-like). A ToF pixel integrates four
// correlation samples (taps C0..C3) one after another during its exposure; here each tap
// traces the pixel's centre (where its footprint sees one flat surface) or the same
// stratified, per-frame jittered set of points of the pixel footprint (elsewhere; see
// render()) at a time inside its quarter of the exposure. Every ray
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
#include <vector>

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
 private:
  // What the rays of one pixel accumulated.
  struct PixelSum {
    double C[4] = {0, 0, 0, 0};  // the four taps
    bool saturated = false;
    bool any = false;             // some ray returned; first_*: the first one that did
    Vec3d first_p = Vec3d::Zero(), first_n = Vec3d::Zero();
    double first_refl = 0, first_r = 0;
  };

 public:
  RangeCamera(const SensorConfig& sensor, const Artifacts& artifacts, const MaterialLibrary& materials);
  const CameraRays& rays() const { return rays_; }

  // The first surface a pixel's centre ray meets at one tap.
  struct Probe {
    Vec3d p = Vec3d::Zero(), n = Vec3d::Zero();  // world hit point, unit normal facing the camera
    float distance_m = 0;
    Label label = kNoLabel;
    int material = -1;  // < 0: no hit
  };
  // Per-camera buffers reused across frames (one per sensor; not shared between threads).
  struct Scratch {
    std::vector<Probe> probes;       // 4 per pixel: the centre ray at each tap's time
    std::vector<uint8_t> dynamic;    // fast path: some tap of the centre ray met a dynamic body
    std::vector<uint8_t> flat;       // the pixel's footprint was rendered from its centre alone
    // Fast path, traced once per (camera, scene, sensor pose): each centre ray's static hit,
    // whether the static hits of the pixel's 3 x 3 centres form one flat surface, and the
    // taps that centre ray alone accumulates.
    std::vector<Probe> static_probes;
    std::vector<uint8_t> static_flat;
    std::vector<PixelSum> static_sums;
    uint64_t static_camera = 0, static_scene = 0;
    Eigen::Matrix4d static_pose = Eigen::Matrix4d::Zero();
  };

  // Renders into out.depth_m / out.intensity (allocated on first use). The scene must hold
  // the exposure's motion; stream seeds the noise.
  //
  // Adaptive footprint sampling (both renderers): first every pixel's centre ray is traced
  // at the four taps' times (the probes). A pixel whose 3 x 3 centres hit, at every tap, the
  // same surface (label and material) on one plane within flat_tolerance_m (or all miss),
  // away from the image border, sees one flat surface across its footprint: its four taps
  // come from its centre ray alone. Every other pixel (depth or label discontinuities,
  // silhouettes, moving edges) sub-samples its footprint as before: the stratified,
  // per-frame jittered points, each at four tap times. Without mixed_pixels every pixel uses
  // its centre.
  //
  // Fast path: the static hits of the centre rays, the static flatness and the centre taps
  // of static pixels are traced once per pose (Scratch); per frame only the dynamic bodies
  // are traced, and only on rays that may meet one (their boxes seen from the camera, then
  // the ray against the boxes). Footprint rays meet the static scene once and the dynamic
  // bodies per tap up to the static hit (Scene::intersect_split). The same frames as
  // render_reference, bit for bit.
  void render(const Scene& scene, const Pose3d& T_world_sensor, uint64_t stream,
              std::span<const StrayLight> stray, Scratch& scratch, DepthFrame& out) const;
  // The simple reference: every probe and every footprint ray at every tap traces the full
  // scene.
  void render_reference(const Scene& scene, const Pose3d& T_world_sensor, uint64_t stream,
                        std::span<const StrayLight> stray, Scratch& scratch, DepthFrame& out) const;

  // Amplitude of one return (exposed for tests): reflectivity, specular lobe, falloff.
  double return_amplitude(const Material& m, double cos_incidence, double range_m) const;
  double reference_range_m() const { return 0.5 * sensor_.max_range_m; }
  double saturation_amplitude() const { return 12.0; }
  // Two neighbouring centre hits lie on one plane when the second is within this distance of
  // the first's tangent plane: 3 mm + 0.3 % of the range (below the range noise).
  static double flat_tolerance_m(double range_m) { return 0.003 + 0.003 * range_m; }

 private:
  // One ray's return: amplitude a at phase phi, and what the first return of a pixel keeps.
  struct Return {
    double a = 0, phi = 0, r = 0, refl = 0;
    Vec3d p = Vec3d::Zero(), n = Vec3d::Zero();
  };
  Return make_return(const Hit& hit, const Vec3d& dir) const;
  Return make_return(const Probe& probe, const Vec3d& dir) const;
  static Probe probe_of(const Hit& hit);
  // The phase sums of a pixel taken from its centre ray alone: taps[k] is the centre's probe
  // at tap k (material < 0: no hit), dir the ray's world direction.
  PixelSum centre_sum(const Probe* taps, const Vec3d& dir) const;
  // Adds a return to tap k.
  void accumulate(const Return& ret, int k, PixelSum& sum) const;
  int footprint_side() const;  // footprint samples per pixel = side * side
  // Do the probes c and o (neighbours, same tap) lie on one flat surface?
  static bool same_surface(const Probe& c, const Probe& o);
  // Is pixel (u, v) flat at every tap? probe(pixel, k) gives the probes.
  template <class ProbeAt>
  bool flat_at(int u, int v, const ProbeAt& probe, int taps) const;
  // Interference, phase to range, dropouts and noise: the pixel's depth and intensity.
  void finish_pixel(const Scene& scene, std::span<const StrayLight> stray, int px, int m, const PixelSum& sum,
                    PixelRng& rng, DepthFrame& out) const;
  void allocate(Scratch& scratch, DepthFrame& out) const;

  SensorConfig sensor_;
  Artifacts artifacts_;
  const MaterialLibrary* materials_;
  CameraRays rays_;
  uint64_t id_;  // unique per camera object (keys Scratch's static cache)
};

}  // namespace cellguard::sim
