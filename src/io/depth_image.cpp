#include "io/depth_image.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/config_error.hpp"
#include "io/image_read.hpp"
#include "io/image_write.hpp"

namespace cellguard::io {

void depth_from_raw(const Image<uint16_t>& raw, double units_per_m, Image<float>& depth_m) {
  if (depth_m.width() != raw.width() || depth_m.height() != raw.height())
    depth_m = Image<float>(raw.width(), raw.height());
  // Divide in double, then round once to float: z = raw * 0.001 exactly as PCL computes it.
  const double m_per_unit = 1.0 / units_per_m;
  const int64_t n = raw.size();
  for (int64_t i = 0; i < n; ++i) depth_m[i] = float(double(raw[i]) * m_per_unit);
}

namespace {

inline uint16_t to_mm(float depth_m) {
  const double mm = std::round(double(depth_m) * 1000.0);
  // NaN fails both comparisons and lands in the invalid branch.
  return (mm >= 1.0 && mm <= 65535.0) ? uint16_t(mm) : uint16_t(0);
}

}  // namespace

void depth_to_mm(const Image<float>& depth_m, Image<uint16_t>& raw_mm) {
  if (raw_mm.width() != depth_m.width() || raw_mm.height() != depth_m.height())
    raw_mm = Image<uint16_t>(depth_m.width(), depth_m.height());
  const int64_t n = depth_m.size();
  for (int64_t i = 0; i < n; ++i) raw_mm[i] = to_mm(depth_m[i]);
}

void quantize_depth_mm(const Image<float>& depth_m, Image<float>& out_m) {
  if (&out_m != &depth_m && (out_m.width() != depth_m.width() || out_m.height() != depth_m.height()))
    out_m = Image<float>(depth_m.width(), depth_m.height());
  const double m_per_unit = 1.0 / k_units_per_m_mm;  // exactly what depth_from_raw uses for 1000
  const int64_t n = depth_m.size();
  for (int64_t i = 0; i < n; ++i) out_m[i] = float(double(to_mm(depth_m[i])) * m_per_unit);
}

void read_depth_image(const std::filesystem::path& file, double units_per_m, Image<float>& depth_m) {
  if (!(units_per_m > 0) || !std::isfinite(units_per_m))
    throw ConfigError(fmt::format("{}: depth scale: expected units per metre > 0, got {}", file.string(), units_per_m));
  depth_from_raw(read_u16_image(file), units_per_m, depth_m);
}

Image<float> read_depth_image(const std::filesystem::path& file, double units_per_m) {
  Image<float> depth_m;
  read_depth_image(file, units_per_m, depth_m);
  return depth_m;
}

void write_depth_png_mm(const std::filesystem::path& file, const Image<float>& depth_m) {
  Image<uint16_t> raw;
  depth_to_mm(depth_m, raw);
  write_png(file, raw);
}

}  // namespace cellguard::io
