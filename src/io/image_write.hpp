#pragma once
// Writing Image<T> as PNG (lossless). The folder must exist; a failure to write is a
// ConfigError naming the file (an output folder is user input).
#include <cstdint>
#include <filesystem>

#include "core/image.hpp"

namespace cellguard::io {

void write_png(const std::filesystem::path& file, const Image<Rgb8>& image);     // 8-bit RGB
void write_png(const std::filesystem::path& file, const Image<uint8_t>& image);  // 8-bit grey
void write_png(const std::filesystem::path& file, const Image<uint16_t>& image); // 16-bit grey
// 32-bit labels, losslessly as 8-bit RGBA: R = bits 31..24, G = 23..16, B = 15..8, A = 7..0.
void write_label_png(const std::filesystem::path& file, const Image<uint32_t>& labels);

}  // namespace cellguard::io
