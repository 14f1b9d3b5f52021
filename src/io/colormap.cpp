#include "io/colormap.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

namespace cellguard::io {

namespace {

struct Stop {
  double t;
  Rgb8 c;
};

template <size_t N>
Rgb8 interpolate(const std::array<Stop, N>& stops, double t) {
  if (!(t > 0)) return stops.front().c;  // also NaN
  if (t >= 1) return stops.back().c;
  size_t i = 1;
  while (stops[i].t < t) ++i;
  const Stop& a = stops[i - 1];
  const Stop& b = stops[i];
  const double f = (t - a.t) / (b.t - a.t);
  const auto mix = [f](uint8_t x, uint8_t y) { return uint8_t(std::lround(x + (double(y) - x) * f)); };
  return {mix(a.c.r, b.c.r), mix(a.c.g, b.c.g), mix(a.c.b, b.c.b)};
}

// Approximations of matplotlib's inferno and Google's turbo at a few stops.
constexpr std::array<Stop, 9> k_heat{{{0.0, {0, 0, 4}},
                                      {0.125, {31, 12, 72}},
                                      {0.25, {85, 15, 109}},
                                      {0.375, {136, 34, 106}},
                                      {0.5, {186, 54, 85}},
                                      {0.625, {227, 89, 51}},
                                      {0.75, {249, 140, 10}},
                                      {0.875, {249, 201, 50}},
                                      {1.0, {252, 255, 164}}}};
constexpr std::array<Stop, 9> k_depth{{{0.0, {48, 18, 59}},
                                       {0.125, {67, 106, 228}},
                                       {0.25, {40, 188, 235}},
                                       {0.375, {36, 235, 160}},
                                       {0.5, {164, 252, 60}},
                                       {0.625, {225, 221, 55}},
                                       {0.75, {254, 155, 45}},
                                       {0.875, {228, 80, 14}},
                                       {1.0, {122, 4, 3}}}};
constexpr std::array<Rgb8, 10> k_palette{{{31, 119, 180},
                                          {255, 127, 14},
                                          {44, 160, 44},
                                          {214, 39, 40},
                                          {148, 103, 189},
                                          {140, 86, 75},
                                          {227, 119, 194},
                                          {127, 127, 127},
                                          {188, 189, 34},
                                          {23, 190, 207}}};

}  // namespace

Rgb8 heat_color(double t) { return interpolate(k_heat, t); }
Rgb8 depth_color(double t) { return interpolate(k_depth, t); }
Rgb8 palette_color(int i) { return k_palette[size_t(((i % 10) + 10) % 10)]; }

Rgb8 label_color(uint32_t label) {
  if (label == 0) return {0, 0, 0};
  // Golden-ratio hue steps keep neighbouring ids apart; brightness kept high.
  const double h = std::fmod(double(label) * 0.618033988749895, 1.0) * 6.0;
  const int sector = int(h);
  const double f = h - sector;
  const auto c = [](double v) { return uint8_t(std::lround(60 + 195 * v)); };
  switch (sector) {
    case 0: return {c(1), c(f), c(0)};
    case 1: return {c(1 - f), c(1), c(0)};
    case 2: return {c(0), c(1), c(f)};
    case 3: return {c(0), c(1 - f), c(1)};
    case 4: return {c(f), c(0), c(1)};
    default: return {c(1), c(0), c(1 - f)};
  }
}

Image<Rgb8> heat_map(const Image<float>& counts, double max_count) {
  if (!(max_count > 0)) {
    max_count = 0;
    for (int64_t i = 0; i < counts.size(); ++i)
      if (std::isfinite(counts[i])) max_count = std::max(max_count, double(counts[i]));
  }
  Image<Rgb8> out(counts.width(), counts.height());
  for (int64_t i = 0; i < counts.size(); ++i)
    out[i] = (counts[i] > 0 && max_count > 0) ? heat_color(0.08 + 0.92 * double(counts[i]) / max_count) : Rgb8{0, 0, 0};
  return out;
}

Image<Rgb8> colorize_depth(const Image<float>& depth_m, double near_m, double far_m) {
  if (!(far_m > near_m)) throw std::invalid_argument("colorize_depth: far_m must be > near_m");
  Image<Rgb8> out(depth_m.width(), depth_m.height());
  for (int64_t i = 0; i < depth_m.size(); ++i) {
    const float d = depth_m[i];
    out[i] = (d > 0 && std::isfinite(d)) ? depth_color(1.0 - (double(d) - near_m) / (far_m - near_m)) : Rgb8{0, 0, 0};
  }
  return out;
}

Image<Rgb8> colorize_labels(const Image<uint16_t>& labels) {
  Image<Rgb8> out(labels.width(), labels.height());
  for (int64_t i = 0; i < labels.size(); ++i) out[i] = label_color(labels[i]);
  return out;
}

Image<Rgb8> gray_to_rgb(const Image<uint8_t>& gray) {
  Image<Rgb8> out(gray.width(), gray.height());
  for (int64_t i = 0; i < gray.size(); ++i) out[i] = {gray[i], gray[i], gray[i]};
  return out;
}

Image<Rgb8> upscale_nearest(const Image<Rgb8>& image, int factor) {
  if (factor < 1) throw std::invalid_argument("upscale_nearest: factor must be >= 1");
  Image<Rgb8> out(image.width() * factor, image.height() * factor);
  for (int v = 0; v < out.height(); ++v)
    for (int u = 0; u < out.width(); ++u) out.at(u, v) = image.at(u / factor, v / factor);
  return out;
}

}  // namespace cellguard::io
