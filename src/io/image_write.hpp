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

}  // namespace cellguard::io
