#pragma once
// What every sensor delivers to the pipeline, whether a simulator or a recording made it.
#include <cstdint>

#include "core/image.hpp"

namespace cellguard {

struct DepthFrame {
  int sensor = -1;             // index into WorkcellConfig::sensors
  double timestamp_s = 0.0;    // capture time (middle of the exposure), sensor clock mapped to cell time
  uint64_t sequence = 0;       // increments with every capture of this sensor
  // z-depth along the optical axis in metres (not radial range); 0 = no return (the TUM
  // convention). NaN, infinity or a negative value is corrupt data, not "no return": the runtime
  // rejects such a frame as a fault before fusion (kernels may still treat them as no return).
  Image<float> depth_m;
  // Amplitude (range camera) or grayscale (stereo), same size as depth; may be empty.
  Image<uint8_t> intensity;
};

}  // namespace cellguard
