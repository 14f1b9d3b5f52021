#pragma once
// Counter-based random numbers: every draw is a pure function of (seed, stream, counter), so
// a frame's noise does not depend on how TBB schedules its pixels, and the same seed gives
// bit-identical frames. Streams are derived as seed ^ sensor ^ frame index (mixed).
#include <cmath>
#include <cstdint>

namespace cellguard::sim {

// SplitMix64 finaliser: a strong 64-bit mix.
constexpr uint64_t mix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// The stream of one sensor's one frame.
constexpr uint64_t frame_stream(uint64_t seed, int sensor, uint64_t frame_index) {
  return mix64(mix64(seed ^ 0x5e9502ull) ^ mix64(uint64_t(sensor) * 0x100000001b3ull + 17) ^
               mix64(frame_index * 0x9e3779b97f4a7c15ull + 3));
}

// A small per-pixel generator: state seeded from (stream, pixel), advanced per draw.
class PixelRng {
 public:
  PixelRng(uint64_t stream, uint64_t pixel) : state_(mix64(stream ^ mix64(pixel + 0x1234567ull))) {}
  uint64_t next_u64() {
    state_ += 0x9e3779b97f4a7c15ull;
    return mix64(state_);
  }
  // Uniform in [0, 1).
  double uniform() { return double(next_u64() >> 11) * 0x1.0p-53; }
  // Standard normal (Box-Muller; one value per call keeps the sequence simple).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  uint64_t state_;
};

}  // namespace cellguard::sim
