#pragma once
// Reading images from disk into cellguard's Image<T>. Every failure (missing file, a
// format OpenCV cannot decode, wrong bit depth or channel count) is a ConfigError naming
// the file, what was expected and what was found.
#include <cstdint>
#include <filesystem>
#include <optional>

#include "core/image.hpp"

namespace cellguard::io {

// A 16-bit single-channel image: PNG, TIFF or PGM (P5, maxval > 255).
Image<uint16_t> read_u16_image(const std::filesystem::path& file);
// An 8-bit single-channel image (PNG, PGM, ...).
Image<uint8_t> read_gray8_image(const std::filesystem::path& file);
// An 8-bit colour image (PNG, ...), channels in R, G, B order.
Image<Rgb8> read_rgb_image(const std::filesystem::path& file);
// A ground-truth label image: 8- or 16-bit grey (the value is the label) or 8-bit RGBA
// holding a 32-bit label big-endian (label = R << 24 | G << 16 | B << 8 | A; write_label_png).
Image<uint32_t> read_label_image(const std::filesystem::path& file);

// The size and sample format a PNG declares in its IHDR chunk, read without decoding
// (so a recording can check thousands of frames at open time). nullopt: not a PNG.
struct PngHeader {
  int width_px = 0;
  int height_px = 0;
  int bit_depth = 0;   // bits per sample
  int color_type = 0;  // 0 grey, 2 RGB, 3 palette, 4 grey+alpha, 6 RGBA
};
std::optional<PngHeader> read_png_header(const std::filesystem::path& file);

}  // namespace cellguard::io
