#pragma once
// Mixed-pixel ("veil point") filter for range cameras. A time-of-flight pixel that images
// a foreground edge and the background behind it reports a depth in between: a phantom
// point floating in the gap where no surface exists (paper §III-A). The filter removes a
// pixel when, along one of the four image axes (horizontal, vertical, two diagonals), it
// has a clearly nearer neighbour on one side and a clearly farther (or invalid, i.e. lost
// in the background) neighbour on the other side, looking one and two pixels out so that
// two-pixel-wide veils are caught too. "Clearly" means a jump larger than
//     T(d) = max(min_jump_m, d * tan(max_incidence) / f + noise_sigmas * sqrt(2) * sigma(d))
// per pixel of offset: the depth step a real surface seen at max_incidence would make
// between neighbours, plus the noise of the difference. Surfaces seen more obliquely than
// max_incidence are unreliable anyway. Foreground and background edge pixels have one
// side at their own depth and are kept. Removed pixels become 0 (no return): they say
// nothing, which fusion treats as unknown.
#include <cstdint>

#include "core/image.hpp"
#include "core/workcell_config.hpp"

namespace cellguard {

struct MixedPixelFilterParams {
  double max_incidence_deg = 75.0;  // steeper surfaces count as jumps
  double noise_sigmas = 3.0;        // jumps must exceed this many sigma of a depth difference
  double min_jump_m = 0.03;
};

// The jump threshold T(d) of the header comment for sensor s.
double mixed_pixel_jump_m(const SensorConfig& s, const MixedPixelFilterParams& p, double depth_m);

// Writes depth_in with mixed pixels set to 0 into depth_out (same size; may not alias
// depth_in). removed (optional, same size) gets 1 where a pixel was removed, else 0.
// Returns the number removed. Invalid pixels (0, NaN, out of range) stay invalid (0).
int64_t filter_mixed_pixels(const SensorConfig& s, const MixedPixelFilterParams& p,
                            const Image<float>& depth_in, Image<float>& depth_out,
                            Image<uint8_t>* removed = nullptr);

// The same filter reading every neighbour with bounds and range checks (the simple twin;
// test MixedPixelFilter.MatchesItsReference).
int64_t filter_mixed_pixels_reference(const SensorConfig& s, const MixedPixelFilterParams& p,
                                      const Image<float>& depth_in, Image<float>& depth_out,
                                      Image<uint8_t>* removed = nullptr);

}  // namespace cellguard
