// OpenCV drawing on Image<Rgb8> viewed as an 8UC3 Mat. The channel order does not matter
// to the drawing calls; colours are passed as (r, g, b) and stay in that order.
#include "io/draw.hpp"

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "io/internal/cv_view.hpp"

namespace cellguard::io {

using internal::as_mat;
using internal::scalar;

void fill_circle(Image<Rgb8>& image, double cu, double cv, double radius_px, Rgb8 color) {
  if (!(radius_px >= 0)) return;
  const int v0 = std::max(0, int(std::ceil(cv - radius_px)));
  const int v1 = std::min(image.height() - 1, int(std::floor(cv + radius_px)));
  const int u0 = std::max(0, int(std::ceil(cu - radius_px)));
  const int u1 = std::min(image.width() - 1, int(std::floor(cu + radius_px)));
  const double r2 = radius_px * radius_px;
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u)
      if ((u - cu) * (u - cu) + (v - cv) * (v - cv) <= r2) image.at(u, v) = color;
}

void draw_circle(Image<Rgb8>& image, int cu, int cv, int radius_px, Rgb8 color, int thickness_px) {
  if (image.empty() || radius_px < 0) return;
  cv::Mat m = as_mat(image);
  cv::circle(m, {cu, cv}, radius_px, scalar(color), std::max(1, thickness_px), cv::LINE_AA);
}

void draw_line(Image<Rgb8>& image, int u0, int v0, int u1, int v1, Rgb8 color, int thickness_px) {
  if (image.empty()) return;
  cv::Mat m = as_mat(image);
  cv::line(m, {u0, v0}, {u1, v1}, scalar(color), std::max(1, thickness_px), cv::LINE_AA);
}

void draw_rect(Image<Rgb8>& image, int u0, int v0, int u1, int v1, Rgb8 color, int thickness_px) {
  if (image.empty()) return;
  cv::Mat m = as_mat(image);
  cv::rectangle(m, cv::Point(u0, v0), cv::Point(u1, v1), scalar(color), std::max(1, thickness_px), cv::LINE_8);
}

void fill_rect(Image<Rgb8>& image, int u0, int v0, int u1, int v1, Rgb8 color) {
  const int ua = std::max(0, std::min(u0, u1)), ub = std::min(image.width() - 1, std::max(u0, u1));
  const int va = std::max(0, std::min(v0, v1)), vb = std::min(image.height() - 1, std::max(v0, v1));
  for (int v = va; v <= vb; ++v)
    for (int u = ua; u <= ub; ++u) image.at(u, v) = color;
}

void blend_mask(Image<Rgb8>& image, const Image<uint8_t>& mask, Rgb8 color, double alpha) {
  if (mask.width() != image.width() || mask.height() != image.height())
    throw std::invalid_argument("blend_mask: mask and image sizes differ");
  alpha = std::clamp(alpha, 0.0, 1.0);
  const auto mix = [alpha](uint8_t a, uint8_t b) { return uint8_t(std::lround((1.0 - alpha) * a + alpha * b)); };
  for (int64_t i = 0; i < image.size(); ++i) {
    if (!mask[i]) continue;
    Rgb8& p = image[i];
    p = {mix(p.r, color.r), mix(p.g, color.g), mix(p.b, color.b)};
  }
}

void outline_mask(Image<Rgb8>& image, const Image<uint8_t>& mask, Rgb8 color) {
  if (mask.width() != image.width() || mask.height() != image.height())
    throw std::invalid_argument("outline_mask: mask and image sizes differ");
  const int w = mask.width(), h = mask.height();
  const auto set = [&](int u, int v) { return mask.inside(u, v) && mask.at(u, v) != 0; };
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      if (set(u, v) && (!set(u - 1, v) || !set(u + 1, v) || !set(u, v - 1) || !set(u, v + 1))) image.at(u, v) = color;
}

namespace {

constexpr int k_font = cv::FONT_HERSHEY_SIMPLEX;

double font_scale(double height_px) {
  // getTextSize reports a cap height of ~22 px at scale 1 for this font.
  static const double unit = [] {
    int baseline = 0;
    return double(cv::getTextSize("H", k_font, 1.0, 1, &baseline).height);
  }();
  return height_px / unit;
}

int thickness_for(double height_px) { return height_px >= 20 ? 2 : 1; }

}  // namespace

TextSize measure_text(std::string_view text, double height_px) {
  int baseline = 0;
  const cv::Size s = cv::getTextSize(std::string(text), k_font, font_scale(height_px), thickness_for(height_px), &baseline);
  return {s.width, s.height, baseline};
}

void draw_text(Image<Rgb8>& image, int u, int v, std::string_view text, Rgb8 color, double height_px, TextAnchor anchor) {
  if (image.empty() || text.empty()) return;
  const TextSize s = measure_text(text, height_px);
  if (anchor == TextAnchor::center) u -= s.width_px / 2;
  if (anchor == TextAnchor::right) u -= s.width_px;
  cv::Mat m = as_mat(image);
  cv::putText(m, std::string(text), {u, v}, k_font, font_scale(height_px), scalar(color), thickness_for(height_px),
              cv::LINE_AA);
}

}  // namespace cellguard::io
