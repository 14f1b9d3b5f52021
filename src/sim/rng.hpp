#pragma once
// Counter-based random numbers: every draw is a pure function of (seed, stream, counter), so
// a frame's noise does not depend on how TBB schedules its pixels, and the same seed gives
// bit-identical frames. Streams are derived as seed ^ sensor ^ frame index (mixed).
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>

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

// Tables of the 128-layer ziggurat for the standard normal (Marsaglia & Tsang 2000).
struct ZigguratTables {
  std::array<uint32_t, 128> k;
  std::array<double, 128> w, f;
  ZigguratTables() {
    const double m1 = 2147483648.0, vn = 9.91256303526217e-3;
    double dn = 3.442619855899, tn = dn;
    const double q = vn / std::exp(-0.5 * dn * dn);
    k[0] = uint32_t(dn / q * m1);
    k[1] = 0;
    w[0] = q / m1;
    w[127] = dn / m1;
    f[0] = 1.0;
    f[127] = std::exp(-0.5 * dn * dn);
    for (int i = 126; i >= 1; --i) {
      dn = std::sqrt(-2.0 * std::log(vn / dn + std::exp(-0.5 * dn * dn)));
      k[size_t(i) + 1] = uint32_t(dn / tn * m1);
      tn = dn;
      f[size_t(i)] = std::exp(-0.5 * dn * dn);
      w[size_t(i)] = dn / m1;
    }
  }
};
inline const ZigguratTables& ziggurat_tables() {
  static const ZigguratTables t;
  return t;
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
  // Standard normal by the ziggurat (exact up to 32-bit resolution; one 64-bit draw ~99 % of
  // the time, no log or cos): the cameras' per-pixel noise.
  double gaussian() {
    const ZigguratTables& z = ziggurat_tables();
    for (;;) {
      const uint64_t r = next_u64();
      const auto hz = int32_t(uint32_t(r >> 32));
      const size_t iz = size_t(r & 127u);
      const double x = double(hz) * z.w[iz];
      if (uint32_t(std::abs(int64_t(hz))) < z.k[iz]) return x;
      if (iz == 0) {  // the tail beyond r = 3.4426...
        double xt, y;
        do {
          xt = -std::log(1.0 - uniform()) * (1.0 / 3.442619855899);
          y = -std::log(1.0 - uniform());
        } while (y + y < xt * xt);
        return hz > 0 ? 3.442619855899 + xt : -3.442619855899 - xt;
      }
      if (z.f[iz] + uniform() * (z.f[iz - 1] - z.f[iz]) < std::exp(-0.5 * x * x)) return x;
    }
  }

 private:
  uint64_t state_;
};

}  // namespace cellguard::sim
