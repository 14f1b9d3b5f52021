#pragma once
// What every sensor delivers to the pipeline, whether a simulator or a recording made it.
#include <cstdint>

#include "core/image.hpp"

namespace cellguard {

struct DepthFrame {
  int sensor = -1;             // index into WorkcellConfig::sensors
  double timestamp_s = 0.0;    // capture time (middle of the exposure), sensor clock mapped to cell time
  uint64_t sequence = 0;       // increments with every capture of this sensor
  // z-depth along the optical axis in metres (not radial range); 0 or NaN = no valid return.
  Image<float> depth_m;
  // Amplitude (range camera) or grayscale (stereo), same size as depth; may be empty.
  Image<uint8_t> intensity;
};

}  // namespace cellguard
