#pragma once
// Range error models of the two modalities, shared by the simulator (to add noise) and
// fusion (to size the hit band of the inverse sensor model), so both agree by construction.
#include <algorithm>
#include <cmath>

#include "core/workcell_config.hpp"

namespace cellguard {

// 1-sigma depth error at depth_m. Range camera: grows linearly with range and with the
// inverse square root of the IR return (shot noise). Stereo: sigma_z = z^2 * sigma_d / (f * b).
inline double depth_sigma_m(const SensorConfig& s, double depth_m, double ir_return = 1.0) {
  if (s.modality == Modality::range) {
    const double growth = 1.0 + s.range.noise_growth_per_m * std::max(0.0, depth_m - 1.0);
    return s.range.noise_sigma_at_1m_m * growth / std::sqrt(std::max(ir_return, 1e-3));
  }
  return depth_m * depth_m * s.stereo.disparity_sigma_px / (s.intrinsics.fx * s.stereo.baseline_m);
}

}  // namespace cellguard
