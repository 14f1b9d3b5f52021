#include "sim/material.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/rng.hpp"

namespace cellguard::sim {

std::string_view to_string(Pattern p) {
  switch (p) {
    case Pattern::uniform: return "uniform";
    case Pattern::noise: return "noise";
    case Pattern::camouflage: return "camouflage";
    case Pattern::stripes: return "stripes";
  }
  return "?";
}

namespace {

// Lattice value in [-1, 1] at integer coordinates.
double lattice(int64_t x, int64_t y, int64_t z, uint64_t salt) {
  const uint64_t h = mix64(uint64_t(x) * 0x8da6b343ull ^ mix64(uint64_t(y) * 0xd8163841ull ^
                           mix64(uint64_t(z) * 0xcb1ab31full ^ salt)));
  return double(h >> 11) * 0x1.0p-52 - 1.0;
}

double smooth(double t) { return t * t * (3.0 - 2.0 * t); }

// Trilinear value noise with smoothstep weights, roughly zero-mean, in [-1, 1].
double value_noise(const Vec3d& p, uint64_t salt) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const auto x0 = int64_t(fx), y0 = int64_t(fy), z0 = int64_t(fz);
  const double tx = smooth(p.x() - fx), ty = smooth(p.y() - fy), tz = smooth(p.z() - fz);
  double c[2][2];
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      c[dz][dy] = lattice(x0, y0 + dy, z0 + dz, salt) * (1 - tx) + lattice(x0 + 1, y0 + dy, z0 + dz, salt) * tx;
  const double c0 = c[0][0] * (1 - ty) + c[0][1] * ty;
  const double c1 = c[1][0] * (1 - ty) + c[1][1] * ty;
  return c0 * (1 - tz) + c1 * tz;
}

// Weight of detail with this wavelength seen through a pixel of footprint_m: 1 when the
// wavelength spans >= 4 pixels, 0 below 2 (it would alias), linear in between.
double band_weight(double wavelength_m, double footprint_m) {
  if (footprint_m <= 0) return 1.0;
  return std::clamp(wavelength_m / (2.0 * footprint_m) - 1.0, 0.0, 1.0);
}

// Fractal noise: four octaves of halving wavelength and equal amplitude, each faded out
// below the footprint; scaled so the unfiltered pattern has unit standard deviation (value
// noise alone has about 0.27), so texture_contrast is the pattern's standard deviation.
double fractal(const Vec3d& p_m, double scale_m, double footprint_m, uint64_t salt) {
  double sum = 0, wavelength = scale_m;
  for (int o = 0; o < 4; ++o) {
    const double w = band_weight(wavelength, footprint_m);
    if (w > 0) sum += w * value_noise(p_m / wavelength, salt + uint64_t(o));
    wavelength *= 0.5;
  }
  return sum / (0.27 * 2.0);
}

double camouflage(const Vec3d& p_m, double scale_m, double footprint_m) {
  // Blobs: two octaves of noise quantised into four tones, with fabric detail on top; the
  // quantised edges fade with the footprint like any other detail.
  const double n = value_noise(p_m / scale_m, 91) + 0.5 * value_noise(p_m / (0.5 * scale_m), 92);
  const double tone = n < -0.3 ? -1.0 : n < 0.0 ? -0.33 : n < 0.3 ? 0.33 : 1.0;
  const double w = band_weight(scale_m, footprint_m);
  return w * tone + 0.6 * fractal(p_m, 0.4 * scale_m, footprint_m, 93);
}

double stripes(const Vec3d& p_m, double period_m, double footprint_m) {
  const double s = std::sin(6.283185307179586 * p_m.x() / period_m);
  return band_weight(period_m, footprint_m) * (s >= 0 ? 1.0 : -1.0);
}

}  // namespace

double material_albedo(const Material& m, const Vec3d& p_local_m, double footprint_m) {
  double d = 0.0;
  switch (m.pattern) {
    case Pattern::uniform: break;
    case Pattern::noise: d = fractal(p_local_m, m.texture_scale_m, footprint_m, 7); break;
    case Pattern::camouflage: d = camouflage(p_local_m, m.texture_scale_m, footprint_m); break;
    case Pattern::stripes: d = stripes(p_local_m, m.texture_scale_m, footprint_m); break;
  }
  return std::clamp(m.albedo + m.texture_contrast * d, 0.0, 1.0);
}

const std::vector<Material>& material_presets() {
  // name, albedo, contrast, scale, pattern, ir, specular. Fabric NIR reflectances are high
  // even for black dyes (most dyes are transparent in the near IR), which is why the paper's
  // range camera is "fairly insensitive to clothing"; ir_absorbing models the exceptions.
  static const std::vector<Material> presets = {
      {"camouflage", 0.38, 0.40, 0.04, Pattern::camouflage, 0.50, 0.0},
      {"khaki", 0.55, 0.19, 0.04, Pattern::noise, 0.60, 0.0},
      {"black_fabric", 0.05, 0.015, 0.04, Pattern::noise, 0.30, 0.0},
      {"skin", 0.55, 0.04, 0.03, Pattern::noise, 0.55, 0.0},
      {"hair", 0.12, 0.05, 0.01, Pattern::noise, 0.35, 0.0},
      {"shoe", 0.10, 0.03, 0.03, Pattern::noise, 0.25, 0.0},
      {"grey_cotton", 0.45, 0.10, 0.04, Pattern::noise, 0.55, 0.0},
      {"denim", 0.28, 0.18, 0.03, Pattern::noise, 0.45, 0.0},
      {"metal", 0.60, 0.05, 0.05, Pattern::noise, 0.03, 0.9},
      {"matte_grey", 0.45, 0.03, 0.05, Pattern::noise, 0.45, 0.0},
      {"concrete", 0.45, 0.50, 0.05, Pattern::noise, 0.40, 0.0},
      {"cardboard", 0.50, 0.22, 0.05, Pattern::noise, 0.55, 0.0},
      {"ir_absorbing", 0.08, 0.02, 0.05, Pattern::noise, 0.02, 0.0},
      {"white_paint", 0.85, 0.02, 0.05, Pattern::noise, 0.80, 0.0},
      {"robot_paint", 0.70, 0.04, 0.05, Pattern::noise, 0.65, 0.05},
      {"plastic_blue", 0.30, 0.05, 0.05, Pattern::noise, 0.45, 0.05},
      {"striped", 0.50, 0.35, 0.04, Pattern::stripes, 0.55, 0.0},
      {"wood", 0.50, 0.28, 0.05, Pattern::noise, 0.60, 0.0},
      {"safety_yellow", 0.75, 0.05, 0.04, Pattern::noise, 0.70, 0.0},
  };
  return presets;
}

MaterialLibrary::MaterialLibrary() : materials_(material_presets()) {}

int MaterialLibrary::add(Material m) {
  const int i = find(m.name);
  if (i >= 0) {
    materials_[size_t(i)] = std::move(m);
    return i;
  }
  materials_.push_back(std::move(m));
  return int(materials_.size()) - 1;
}

int MaterialLibrary::find(std::string_view name) const {
  for (size_t i = 0; i < materials_.size(); ++i)
    if (materials_[i].name == name) return int(i);
  return -1;
}

int MaterialLibrary::index_of(std::string_view name) const {
  const int i = find(name);
  if (i < 0) {
    std::string known;
    for (const auto& m : materials_) known += (known.empty() ? "" : ", ") + m.name;
    throw std::out_of_range("unknown material '" + std::string(name) + "' (known: " + known + ")");
  }
  return i;
}

std::vector<std::string> MaterialLibrary::names() const {
  std::vector<std::string> out;
  for (const auto& m : materials_) out.push_back(m.name);
  return out;
}

const std::vector<Clothing>& clothing_presets() {
  static const std::vector<Clothing> presets = {
      {"camouflage", "camouflage", "camouflage", "skin", "shoe"},
      {"navy_uniform", "khaki", "black_fabric", "skin", "shoe"},
      {"all_black", "black_fabric", "black_fabric", "skin", "shoe"},
      {"casual", "grey_cotton", "denim", "skin", "shoe"},
      {"hi_vis", "safety_yellow", "black_fabric", "skin", "shoe"},
  };
  return presets;
}

const Clothing& clothing_preset(std::string_view name) {
  for (const auto& c : clothing_presets())
    if (c.name == name) return c;
  std::string known;
  for (const auto& c : clothing_presets()) known += (known.empty() ? "" : ", ") + c.name;
  throw std::out_of_range("unknown clothing '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace cellguard::sim
