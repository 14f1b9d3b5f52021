#include "app/workcell_summary.hpp"

#include <fmt/format.h>

#include <numbers>

#include "sensors/floor_band.hpp"

namespace cellguard::app {

std::string floor_band_line(const WorkcellConfig& cfg) {
  const FloorBand fb = floor_hit_band(cfg);
  std::string s = fmt::format(
      "  floor band  floor hits reach up to {:.3f} m (median {:.3f} m; worst: {} at ({:.2f}, {:.2f})); "
      "people.floor_clearance_m {:.3f} m\n",
      fb.max_m, fb.p50_m, fb.worst_sensor.empty() ? "-" : fb.worst_sensor, fb.worst_xy_m.x(), fb.worst_xy_m.y(),
      cfg.people.floor_clearance_m);
  if (fb.max_m > cfg.people.floor_clearance_m)
    s += "  WARNING     people.floor_clearance_m lies below the floor's hit band: its mixed evidence above the "
         "clearance counts as possible feet and holds robots (docs/background.md, \"Floor band\")\n";
  return s;
}

std::string workcell_summary(const WorkcellConfig& cfg) {
  const GridGeometry g = cfg.grid();
  const Vec3d size = cfg.bounds_max_m - cfg.bounds_min_m;
  std::string s;
  s += fmt::format("workcell '{}' ({})\n", cfg.name, cfg.source_name);
  s += fmt::format("  volume      {:.2f} x {:.2f} x {:.2f} m = {:.2f} m^3, from ({:.2f}, {:.2f}, {:.2f})\n",
                   size.x(), size.y(), size.z(), size.prod(), cfg.bounds_min_m.x(), cfg.bounds_min_m.y(),
                   cfg.bounds_min_m.z());
  const double log_odds_mb = double(g.voxel_count()) * sizeof(float) / (1024.0 * 1024.0);
  const double bits_mb = double(g.voxel_count()) / 8.0 / (1024.0 * 1024.0);
  s += fmt::format("  grid        {} x {} x {} voxels of {:.3f} m = {} voxels\n", g.nx(), g.ny(), g.nz(),
                   cfg.voxel_size_m, g.voxel_count());
  s += fmt::format("  memory      {:.1f} MiB per evidence grid (float), {:.2f} MiB per bit grid\n", log_odds_mb,
                   bits_mb);
  const auto& t = cfg.timing;
  s += fmt::format("  timing      cycle {:.3f} s + latency {:.3f} s + robot stop {:.3f} s = danger horizon {:.3f} s; "
                   "warning horizon {:.3f} s\n",
                   t.sensor_period_s, t.processing_latency_s, t.robot_stop_time_s, t.danger_horizon_s(),
                   t.warning_horizon_s());
  s += fmt::format("  people      max speed {:.2f} m/s -> safety radius {:.3f} m (+{:.3f} m allowance), N_p = {}\n",
                   cfg.people.max_speed_m_s, cfg.people.max_speed_m_s * t.danger_horizon_s(),
                   cfg.people.intrusion_allowance_m + cfg.people.measurement_uncertainty_m, cfg.people.min_blob_voxels);
  s += floor_band_line(cfg);
  std::string faces;
  for (auto f : cfg.access_faces) faces += std::string(faces.empty() ? "" : ", ") + std::string(to_string(f));
  s += fmt::format("  access      {}\n", faces.empty() ? "none" : faces);
  s += fmt::format("  sensors     {}\n", cfg.sensors.size());
  for (const auto& sc : cfg.sensors) {
    const Vec3d p = sc.T_world_sensor.translation();
    const Vec3d z = sc.T_world_sensor.linear().col(2);
    s += fmt::format("    {:<12} {:<6} {}x{} @ {:.0f} Hz, fx {:.1f}, range {:.2f}-{:.2f} m, at ({:.2f}, {:.2f}, {:.2f}) "
                     "looking ({:.2f}, {:.2f}, {:.2f})\n",
                     sc.id, to_string(sc.modality), sc.width_px, sc.height_px, sc.frame_rate_hz, sc.intrinsics.fx,
                     sc.min_range_m, sc.max_range_m, p.x(), p.y(), p.z(), z.x(), z.y(), z.z());
  }
  s += fmt::format("  robots      {}\n", cfg.robots.size());
  for (const auto& r : cfg.robots) {
    const Vec3d p = r.T_world_base.translation();
    s += fmt::format("    {:<12} {} at ({:.2f}, {:.2f}, {:.2f}), {} tool(s)\n", r.id, r.urdf.string(), p.x(), p.y(),
                     p.z(), r.tools.size());
  }
  if (!cfg.fixtures.empty()) {
    s += fmt::format("  fixtures    {} (declared closed and solid: their inside is background)\n", cfg.fixtures.size());
    for (const auto& f : cfg.fixtures)
      s += fmt::format("    {:<12} box {:.2f} x {:.2f} x {:.2f} m at ({:.2f}, {:.2f}, {:.2f}), yaw {:.0f} deg\n", f.id,
                       f.size_m.x(), f.size_m.y(), f.size_m.z(), f.at_m.x(), f.at_m.y(), f.at_m.z(),
                       f.yaw_rad * 180.0 / std::numbers::pi);
  }
  return s;
}

}  // namespace cellguard::app
