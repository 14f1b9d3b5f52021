// OpenCV stays inside this file: the public headers speak Image<T> only.
#include <fmt/format.h>

#include <array>
#include <cstring>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/config_error.hpp"
#include "io/image_read.hpp"
#include "io/image_write.hpp"

namespace cellguard::io {

namespace {

std::string describe_mat(const cv::Mat& m) {
  const int depth_bits = m.depth() == CV_8U ? 8 : m.depth() == CV_16U ? 16 : m.depth() == CV_32F ? 32 : 0;
  return fmt::format("a {}-bit {}-channel {}x{} image", depth_bits, m.channels(), m.cols, m.rows);
}

cv::Mat decode(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw ConfigError(fmt::format("{}: image file not found", file.string()));
  cv::Mat m;
  try {
    m = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw ConfigError(fmt::format("{}: cannot decode image: {}", file.string(), e.what()));
  }
  if (m.empty()) throw ConfigError(fmt::format("{}: cannot decode image (corrupt or unsupported format)", file.string()));
  return m;
}

template <class T>
Image<T> copy_rows(const cv::Mat& m) {
  Image<T> out(m.cols, m.rows);
  const size_t row_bytes = size_t(m.cols) * sizeof(T);
  for (int v = 0; v < m.rows; ++v) std::memcpy(&out.at(0, v), m.ptr(v), row_bytes);
  return out;
}

void encode(const std::filesystem::path& file, const cv::Mat& m) {
  bool ok = false;
  try {
    ok = cv::imwrite(file.string(), m);
  } catch (const cv::Exception& e) {
    throw ConfigError(fmt::format("{}: cannot write image: {}", file.string(), e.what()));
  }
  if (!ok) throw ConfigError(fmt::format("{}: cannot write image (does the folder exist?)", file.string()));
}

template <class T>
cv::Mat wrap(const Image<T>& image, int type) {
  if (image.empty()) throw std::invalid_argument("write_png: empty image");
  // imwrite only reads, so viewing the const buffer through a non-const Mat is safe.
  return cv::Mat(image.height(), image.width(), type, const_cast<T*>(image.data()));
}

uint32_t big_endian_u32(const unsigned char* p) {
  return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | uint32_t(p[3]);
}

}  // namespace

Image<uint16_t> read_u16_image(const std::filesystem::path& file) {
  const cv::Mat m = decode(file);
  if (m.type() != CV_16UC1)
    throw ConfigError(fmt::format("{}: expected a 16-bit single-channel image, got {}", file.string(), describe_mat(m)));
  return copy_rows<uint16_t>(m);
}

Image<uint8_t> read_gray8_image(const std::filesystem::path& file) {
  const cv::Mat m = decode(file);
  if (m.type() != CV_8UC1)
    throw ConfigError(fmt::format("{}: expected an 8-bit single-channel image, got {}", file.string(), describe_mat(m)));
  return copy_rows<uint8_t>(m);
}

Image<Rgb8> read_rgb_image(const std::filesystem::path& file) {
  const cv::Mat m = decode(file);
  if (m.type() != CV_8UC3)
    throw ConfigError(fmt::format("{}: expected an 8-bit 3-channel image, got {}", file.string(), describe_mat(m)));
  cv::Mat rgb;
  cv::cvtColor(m, rgb, cv::COLOR_BGR2RGB);
  return copy_rows<Rgb8>(rgb);
}

Image<uint32_t> read_label_image(const std::filesystem::path& file) {
  const cv::Mat m = decode(file);
  Image<uint32_t> out(m.cols, m.rows);
  if (m.type() == CV_8UC1 || m.type() == CV_16UC1) {
    cv::Mat wide;
    m.convertTo(wide, CV_32S);
    for (int v = 0; v < m.rows; ++v)
      for (int u = 0; u < m.cols; ++u) out.at(u, v) = uint32_t(wide.at<int32_t>(v, u));
    return out;
  }
  if (m.type() != CV_8UC4)
    throw ConfigError(fmt::format("{}: expected an 8/16-bit grey or 8-bit RGBA label image, got {}", file.string(), describe_mat(m)));
  for (int v = 0; v < m.rows; ++v)
    for (int u = 0; u < m.cols; ++u) {
      const auto& p = m.at<cv::Vec4b>(v, u);  // OpenCV order: B, G, R, A
      out.at(u, v) = (uint32_t(p[2]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[0]) << 8) | uint32_t(p[3]);
    }
  return out;
}

std::optional<PngHeader> read_png_header(const std::filesystem::path& file) {
  // PNG signature (8 bytes), IHDR length (4), "IHDR" (4), width (4), height (4), depth, colour type.
  std::ifstream in(file, std::ios::binary);
  std::array<unsigned char, 26> b{};
  if (!in.read(reinterpret_cast<char*>(b.data()), std::streamsize(b.size()))) return std::nullopt;
  static constexpr unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (std::memcmp(b.data(), sig, 8) != 0 || std::memcmp(b.data() + 12, "IHDR", 4) != 0) return std::nullopt;
  PngHeader h;
  h.width_px = int(big_endian_u32(b.data() + 16));
  h.height_px = int(big_endian_u32(b.data() + 20));
  h.bit_depth = b[24];
  h.color_type = b[25];
  return h;
}

void write_png(const std::filesystem::path& file, const Image<Rgb8>& image) {
  static_assert(sizeof(Rgb8) == 3, "Rgb8 must be tightly packed");
  cv::Mat bgr;
  cv::cvtColor(wrap(image, CV_8UC3), bgr, cv::COLOR_RGB2BGR);
  encode(file, bgr);
}

void write_png(const std::filesystem::path& file, const Image<uint8_t>& image) {
  encode(file, wrap(image, CV_8UC1));
}

void write_png(const std::filesystem::path& file, const Image<uint16_t>& image) {
  encode(file, wrap(image, CV_16UC1));
}

void write_label_png(const std::filesystem::path& file, const Image<uint32_t>& labels) {
  if (labels.empty()) throw std::invalid_argument("write_label_png: empty image");
  cv::Mat m(labels.height(), labels.width(), CV_8UC4);
  for (int v = 0; v < labels.height(); ++v)
    for (int u = 0; u < labels.width(); ++u) {
      const uint32_t l = labels.at(u, v);
      m.at<cv::Vec4b>(v, u) = cv::Vec4b(uint8_t(l >> 8), uint8_t(l >> 16), uint8_t(l >> 24), uint8_t(l));
    }
  encode(file, m);
}

}  // namespace cellguard::io
