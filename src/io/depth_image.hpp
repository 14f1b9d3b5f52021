#pragma once
// Depth images on disk: 16-bit unsigned integers in sensor units, 0 = no measurement
// (the TUM RGB-D / OpenNI convention). In memory: Image<float> z-depth in metres with
// 0 = invalid, as in DepthFrame. units_per_m is the depth scale: 5000 for TUM RGB-D,
// 1000 for millimetres (OpenNI, PCL, cellguard recordings).
#include <cstdint>
#include <filesystem>

#include "core/image.hpp"

namespace cellguard::io {

inline constexpr double k_units_per_m_mm = 1000.0;
inline constexpr double k_units_per_m_tum = 5000.0;

// raw / units_per_m, 0 stays 0. Reuses depth_m's storage when the size matches.
void depth_from_raw(const Image<uint16_t>& raw, double units_per_m, Image<float>& depth_m);
// Metres -> millimetres, rounded to nearest. 0, negative, NaN, infinite and anything that
// does not fit (> 65.535 m) become 0 (invalid): a saturated value must never read as a
// near obstacle or as a plausible depth.
void depth_to_mm(const Image<float>& depth_m, Image<uint16_t>& raw_mm);

// What writing depth_m as millimetres and reading it back yields (whole millimetres, invalid
// -> 0), bit-identical to RecordingSource's output for that frame: a live run that must match
// its replay exactly fuses this instead of the raw float depth. out_m may alias depth_m.
void quantize_depth_mm(const Image<float>& depth_m, Image<float>& out_m);

// Reads a 16-bit PNG, TIFF or PGM; ConfigError naming the file when it is missing,
// undecodable, not 16-bit single-channel, or units_per_m is not > 0.
Image<float> read_depth_image(const std::filesystem::path& file, double units_per_m);
// Reuses depth_m's storage (replay decodes into the same buffers every cycle).
void read_depth_image(const std::filesystem::path& file, double units_per_m, Image<float>& depth_m);
// Writes 16-bit PNG in millimetres (depth_to_mm).
void write_depth_png_mm(const std::filesystem::path& file, const Image<float>& depth_m);

}  // namespace cellguard::io
