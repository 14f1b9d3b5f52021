#include "fusion/fusion_model.hpp"

#include <fmt/format.h>

#include <bit>
#include <cmath>

#include "core/config_error.hpp"
#include "fusion/internal/integrators.hpp"
#include "sensors/camera_model.hpp"
#include "sensors/noise_model.hpp"

namespace cellguard::fusion {

int8_t to_evidence_units(double log_odds, std::string_view field) {
  const double units = std::round(log_odds * kEvidenceUnitsPerLogOdds);
  if (!(std::abs(units) <= 127.0) || units == 0.0)
    throw ConfigError(fmt::format("fusion.{}: expected a log-odds value with 1/32 <= |value| <= 127/32 "
                                  "(per-sensor evidence is stored in 1/32 units), got {}",
                                  field, log_odds));
  return int8_t(units);
}

BandTable::BandTable(const SensorConfig& s, double band_sigmas, double min_band_m, double step_m) {
  const double top_m = s.max_range_m + step_m;
  last_ = int(std::ceil(top_m / step_m)) + 1;
  inv_step_ = float(1.0 / step_m);
  table_.resize(size_t(last_) + 1);
  auto band = [&](double d) { return std::max(min_band_m, band_sigmas * depth_sigma_m(s, d)); };
  // Entry i covers depths in [(i-1) step, i step]: keep the larger end.
  for (int i = 0; i <= last_; ++i)
    table_[size_t(i)] = float(std::max(band(std::max(0.0, (i - 1) * step_m)), band(i * step_m)));
  for (int i = 1; i <= last_; ++i) table_[size_t(i)] = std::max(table_[size_t(i)], table_[size_t(i - 1)]);  // monotone
}

namespace {

PyramidLayout pyramid_layout(int w, int h) {
  PyramidLayout p;
  int64_t off = 0;
  for (int k = 0;; ++k) {
    const int s = std::max(k - 1, 0);
    const int wk = k == 0 ? w : ((w - 1) >> s) + 1;
    const int hk = k == 0 ? h : ((h - 1) >> s) + 1;
    p.width.push_back(wk);
    p.height.push_back(hk);
    p.offset.push_back(off);
    off += int64_t(wk) * hk;
    if (k >= 1 && wk == 1 && hk == 1) break;
  }
  p.cells = off;
  return p;
}

std::vector<int32_t> rectify_map(const SensorConfig& s) {
  const CameraModel cam = CameraModel::from_config(s);
  std::vector<int32_t> map(size_t(s.width_px) * size_t(s.height_px), -1);
  const auto& k = s.intrinsics;
  for (int v = 0; v < s.height_px; ++v)
    for (int u = 0; u < s.width_px; ++u) {
      const Vec2d xy = cam.distort({(u - k.cx) / k.fx, (v - k.cy) / k.fy});
      const double pu = k.fx * xy.x() + k.cx, pv = k.fy * xy.y() + k.cy;
      // Far outside the image (or not finite): no source pixel; lround would be undefined.
      if (!(std::abs(pu) < 1e9 && std::abs(pv) < 1e9)) continue;
      const long ru = std::lround(pu), rv = std::lround(pv);
      if (ru >= 0 && ru < s.width_px && rv >= 0 && rv < s.height_px)
        map[size_t(v) * size_t(s.width_px) + size_t(u)] = int32_t(rv * s.width_px + ru);
    }
  return map;
}

SensorFusionModel sensor_model(const SensorConfig& s, const WorkcellConfig& cfg, const FusionModelOptions& o) {
  SensorFusionModel m;
  m.config = s;
  m.width = s.width_px;
  m.height = s.height_px;
  m.fx = float(s.intrinsics.fx);
  m.fy = float(s.intrinsics.fy);
  m.cx = float(s.intrinsics.cx);
  m.cy = float(s.intrinsics.cy);
  m.range = DepthRange::of(s);
  m.R_world_sensor = s.T_world_sensor.rotation().cast<float>();
  m.R_sensor_world = m.R_world_sensor.transpose();
  m.eye_world_m = s.T_world_sensor.translation().cast<float>();
  m.t_sensor_world = -(m.R_sensor_world * m.eye_world_m);
  const float half = float(cfg.voxel_size_m * 0.5);
  m.voxel_half_extent = m.R_sensor_world.cwiseAbs() * Vec3f::Constant(half);
  m.band = BandTable(s, o.band_sigmas, std::max(cfg.voxel_size_m * 0.5, cfg.fusion.band_min_m),
                     o.band_table_step_m);
  m.free_units = to_evidence_units(cfg.fusion.log_odds_free, "log_odds_free");
  m.occupied_units = to_evidence_units(cfg.fusion.log_odds_occupied, "log_odds_occupied");
  m.filter_mixed_pixels = cfg.fusion.mixed_pixel_filter && s.modality == Modality::range;
  m.mixed_pixel = o.mixed_pixel;
  if (s.intrinsics.has_distortion()) m.rectify_map = rectify_map(s);
  m.pyramid = pyramid_layout(s.width_px, s.height_px);
  return m;
}

}  // namespace

FusionModel::FusionModel(const WorkcellConfig& cfg, const FusionModelOptions& options)
    : grid_(cfg.grid()), config_(cfg.fusion), options_(options) {
  if (cfg.sensors.size() > size_t(kMaxSensors))
    throw ConfigError(fmt::format("{}: sensors: expected at most {} sensors for fusion, got {}",
                                  cfg.source_name, kMaxSensors, cfg.sensors.size()));
  if (!(options.band_sigmas > 0.0) || !(options.band_table_step_m > 0.0))
    throw ConfigError("fusion options: expected band_sigmas > 0 and band_table_step_m > 0");
  int b = options.block_voxels;
  // 4 voxels at every size: at 2 cm, 8 (16 cm blocks) left more voxels to the per-voxel rule
  // than the 8x more block classifications cost (static views: two reads of four cells);
  // 2 loses the row kernels' lanes (docs/fusion.md, session 12).
  if (b == 0) b = 4;
  if (b < 1 || b > 64 || !std::has_single_bit(unsigned(b)))
    throw ConfigError(fmt::format("fusion options: block_voxels: expected a power of two in [1, 64], got {}", b));
  block_voxels_ = b;
  block_shift_ = std::countr_zero(unsigned(b));
  for (const auto& s : cfg.sensors) {
    if (s.width_px < 1 || s.height_px < 1 || !(s.intrinsics.fx > 0) || !(s.intrinsics.fy > 0))
      throw ConfigError(fmt::format("{}: sensors.{}: expected a positive resolution and focal length",
                                    cfg.source_name, s.id));
    sensors_.push_back(sensor_model(s, cfg, options));
  }
  const Vec3i& n = grid_.dims();
  block_dims_ = (n.array() + (b - 1)) / b;
  const double vs = grid_.voxel_size_m();
  block_center_.resize(size_t(block_count()));
  block_half_.resize(size_t(block_count()));
  for (int64_t i = 0; i < block_count(); ++i) {
    const Vec3i bc = block_coords(i);
    const Vec3i lo = bc * b;
    const Vec3i hi = (lo.array() + b).min(n.array());
    const Vec3d lo_m = grid_.origin_m() + lo.cast<double>() * vs;
    const Vec3d hi_m = grid_.origin_m() + hi.cast<double>() * vs;
    block_center_[size_t(i)] = ((lo_m + hi_m) * 0.5).cast<float>();
    block_half_[size_t(i)] = ((hi_m - lo_m) * 0.5).cast<float>();
  }
  for (int i = 0; i < sensor_count(); ++i) sensors_[size_t(i)].projective = internal::projective_view(*this, i);
}

}  // namespace cellguard::fusion
