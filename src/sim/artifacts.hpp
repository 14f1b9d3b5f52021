#pragma once
// Switches and knobs of the sensor artifacts (scenario key `artifacts`). Every artifact is
// on by default except the two the paper calls optional: interference between range
// cameras (off: exposures assumed time-multiplexed) and stereo wrong matches.
namespace cellguard::sim {

struct Artifacts {
  bool noise = true;            // range and disparity noise (sensors/noise_model.hpp)
  bool mixed_pixels = true;     // range: sub-sample each pixel's footprint and combine the returns
  bool motion_blur = true;      // sample the scene across the exposure
  bool ir_dropouts = true;      // range: no return from weak (IR-absorbing) or saturating surfaces
  bool phase_wrap = true;       // range: returns beyond the ambiguity range fold back
  // range: the driver's confidence filter drops a pixel whose four phase taps disagree (the
  // scene moved during the exposure: |(C0 + C2, C1 + C3)| > max * |(C0 - C2, C1 - C3)|).
  bool motion_confidence = true;
  double motion_confidence_max = 0.3;
  bool interference = false;    // range: stray light of another range camera exposing at the same time
  double interference_gain = 1.0;   // the other camera's illumination power relative to ours
  bool stereo_texture = true;   // stereo: no depth where the local contrast is below min_texture
  bool stereo_occlusion = true; // stereo: no depth where the second camera cannot see the point
  bool wrong_matches = false;   // stereo: mismatches by one period on repeated patterns
  double wrong_match_rate = 0.3;    // share of repeated-pattern pixels that mismatch
  int range_footprint_samples = 4;  // rays per pixel footprint and phase tap (1, 4, 9, ...: a square)
  int stereo_window_px = 7;         // correlation window (odd)
  double image_noise = 0.01;        // stereo grayscale noise (reflectance units)
};

// Per-sensor clock behaviour (scenario key `sensor_clocks`).
struct SensorClock {
  double clock_offset_s = 0.0;  // reported timestamp minus true capture time
  double jitter_s = 0.0;        // 1-sigma of the true capture time around its schedule
};

}  // namespace cellguard::sim
