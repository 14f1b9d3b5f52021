// cellguard robot URDF: load a robot model and show what cellguard makes of it (links,
// joints, limits, voxel models), and for a state the posed occupancy and the danger and
// warning zones, optionally as a picture; --property-cases runs the zone safety property.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <iostream>

#include "app/commands.hpp"
#include "core/config_error.hpp"
#include "core/workcell_config.hpp"
#include "io/draw.hpp"
#include "io/image_write.hpp"
#include "robot/danger_zone.hpp"
#include "robot/occupancy.hpp"
#include "robot/zone_property.hpp"

namespace cellguard::app {
namespace {

struct RobotArgs {
  std::string urdf;
  std::vector<double> q, qd;
  std::string png;
  double voxel_size_m = 0.05;
  double max_accel = 6.0;
  bool visual = false;
  int64_t property_cases = 0;
  uint32_t seed = 1;
};

std::string box_text(const BitGrid& g) {
  bool any = false;
  Vec3i lo = Vec3i::Constant(1 << 30), hi = Vec3i::Constant(-(1 << 30));
  g.for_each_set([&](int x, int y, int z) {
    any = true;
    lo = lo.cwiseMin(Vec3i(x, y, z));
    hi = hi.cwiseMax(Vec3i(x, y, z));
  });
  if (!any) return "empty";
  const Vec3d a = g.geometry().min_corner_of(lo), b = g.geometry().min_corner_of(hi + Vec3i::Ones());
  return fmt::format("[{:.2f} {:.2f} {:.2f}] .. [{:.2f} {:.2f} {:.2f}] m", a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
}

void print_model(const RobotModel& m) {
  fmt::print("robot '{}' ({}), {} links, {} moving joints, {} dof, model cell {:.3f} m, reach bound {:.2f} m\n",
             m.urdf_name(), m.urdf().string(), m.links().size(), m.joints().size(), m.dof(), m.model_cell_m(),
             m.reach_bound_m());
  fmt::print("links (parents first):\n");
  for (const Link& l : m.links()) {
    std::string merged;
    for (size_t i = 1; i < l.merged.size(); ++i) merged += (i > 1 ? ", " : " + ") + l.merged[i];
    fmt::print("  {:<18} parent {:>2}  {:>5} triangles  {:>6} voxels ({} surface, {} interior, {} shell points)  {}{}\n",
               l.name, l.parent, l.mesh.triangle_count(), l.voxels.points_m.size(), l.voxels.surface_cells,
               l.voxels.interior_cells, l.voxels.shell_count,
               l.mesh.empty() ? "no geometry" : (l.voxels.watertight ? "watertight" : "NOT watertight (surface kept)"),
               merged);
  }
  fmt::print("joints (q order):\n");
  for (const Joint& j : m.joints()) {
    fmt::print("  {:<20} {:<10} axis ({:+.2f} {:+.2f} {:+.2f})  [{:+.4f}, {:+.4f}]  v_max {:.3f}  a_max {:.2f}{}\n", j.name,
               to_string(j.type), j.axis.x(), j.axis.y(), j.axis.z(), j.lower, j.upper, j.max_velocity, j.max_accel,
               j.is_mimic ? fmt::format("  mimic of {} (x{} + {})", j.mimic_of, j.mimic_multiplier, j.mimic_offset)
                          : fmt::format("  q[{}]", j.q_index));
  }
}

// Three orthographic views (top x-y, front x-z, side y-z): zone colours by depth count.
Image<Rgb8> render(const BitGrid& posed, const BitGrid& danger, const BitGrid& warning, int scale) {
  const GridGeometry& g = posed.geometry();
  const int nx = g.nx(), ny = g.ny(), nz = g.nz(), gap = 4, header = 22;
  Image<Rgb8> img((nx + ny + nx + 2 * gap) * scale, (std::max(ny, nz) * scale) + header, Rgb8{255, 255, 255});
  auto paint = [&](int ox, int w, int h, auto project) {
    std::vector<int> level(size_t(w) * h, 0);
    auto mark = [&](const BitGrid& b, int lv) {
      b.for_each_set([&](int x, int y, int z) {
        const auto [u, v] = project(x, y, z);
        int& c = level[size_t(v) * w + size_t(u)];
        c = std::max(c, lv);
      });
    };
    mark(warning, 1), mark(danger, 2), mark(posed, 3);
    const Rgb8 colors[4] = {{235, 235, 235}, {250, 210, 80}, {225, 60, 50}, {40, 40, 60}};
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u)
        for (int a = 0; a < scale; ++a)
          for (int b = 0; b < scale; ++b) img.at(ox + u * scale + a, header + v * scale + b) = colors[level[size_t(v) * w + size_t(u)]];
  };
  paint(0, nx, ny, [&](int x, int y, int) { return std::pair{x, ny - 1 - y}; });
  paint((nx + gap) * scale, nx, nz, [&](int x, int, int z) { return std::pair{x, nz - 1 - z}; });
  paint((2 * nx + 2 * gap) * scale, ny, nz, [&](int, int y, int z) { return std::pair{y, nz - 1 - z}; });
  io::draw_text(img, 2, 16, "top (x right, y up)", Rgb8{0, 0, 0});
  io::draw_text(img, (nx + gap) * scale + 2, 16, "front (x right, z up)", Rgb8{0, 0, 0});
  io::draw_text(img, (2 * nx + 2 * gap) * scale + 2, 16, "side (y, z up) robot/danger/warning", Rgb8{0, 0, 0});
  return img;
}

int run_property(const RobotModel& m, const TimingConfig& timing, const RobotArgs& a) {
  ZonePropertyOptions o;
  o.profiles_per_state = 10;
  o.states = int((a.property_cases + o.profiles_per_state - 1) / o.profiles_per_state);
  o.horizon_s = timing.danger_horizon_s();
  o.seed = a.seed;
  const auto t0 = std::chrono::steady_clock::now();
  const ZonePropertyResult r = check_zone_property(m, o);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fmt::print("property: {} cases ({} states x {} profiles, {} times each, horizon {:.2f} s, seed {}): {} posed grids checked, "
             "{} escaped voxels in {} cases [{:.1f} s]\n",
             r.cases, o.states, o.profiles_per_state, o.time_samples, o.horizon_s, o.seed, r.checks, r.escaped_voxels,
             r.escaping_cases, s);
  fmt::print("property: {}\n", r.escaped_voxels == 0 ? "PASS (zero escapes)" : "FAIL");
  return r.escaped_voxels == 0 ? int(exit_ok) : int(exit_internal);
}

// A 4 m x 4 m x 2.5 m cell with the base at its centre, on the floor. Its voxel size goes
// through the workcell's own check (set_voxel_size), so that `robot` refuses the same
// sizes as `run` and `validate` (at most 200 million voxels) instead of running out of memory.
GridGeometry robot_cell(double voxel_size_m) {
  WorkcellConfig cell;
  cell.bounds_min_m = {-2.0, -2.0, -0.25};
  cell.bounds_max_m = {2.0, 2.0, 2.25};
  set_voxel_size(cell, voxel_size_m);
  return cell.grid();
}

int run_robot(const RobotArgs& a) {
  RobotConfig cfg = robot_config_for(a.urdf, a.max_accel, "robot");
  cfg.geometry = a.visual ? GeometrySource::visual : GeometrySource::collision;
  const GridGeometry grid = robot_cell(a.voxel_size_m);
  const RobotModel m = RobotModel::load(cfg, grid);
  print_model(m);
  const TimingConfig timing;
  if (a.property_cases > 0) return run_property(m, timing, a);
  if (a.q.empty() && a.qd.empty() && a.png.empty()) return exit_ok;
  std::vector<double> q = a.q, qd = a.qd;
  if (q.empty()) q.assign(size_t(m.dof()), 0.0);
  if (qd.empty()) qd.assign(size_t(m.dof()), 0.0);
  if (int(q.size()) != m.dof() || int(qd.size()) != m.dof())
    throw ConfigError(fmt::format("--q / --qd: expected {} values each, found {} and {}", m.dof(), q.size(), qd.size()));
  for (size_t j = 0; j < q.size(); ++j)
    if (!std::isfinite(q[j]) || !std::isfinite(qd[j]))
      throw ConfigError(fmt::format("--q / --qd: joint {}: expected finite numbers, got {} and {}", j, q[j], qd[j]));
  if (!a.q.empty()) check_joint_limits(m, q, "--q");
  RobotData d(m);
  BitGrid posed(grid), danger(grid), warning(grid);
  posed_occupancy(m, q, d, posed);
  const auto t0 = std::chrono::steady_clock::now();
  danger_zone(m, timing, q, qd, d, danger);
  const auto t1 = std::chrono::steady_clock::now();
  warning_zone(m, timing, q, qd, d, warning);
  const double voxel_m3 = std::pow(grid.voxel_size_m(), 3);
  fmt::print("state: posed {} voxels ({:.3f} m^3), box {}\n", posed.count(), posed.count() * voxel_m3, box_text(posed));
  fmt::print("danger zone (horizon {:.2f} s): {} voxels ({:.3f} m^3), box {}  [{:.2f} ms]\n", timing.danger_horizon_s(),
             danger.count(), danger.count() * voxel_m3, box_text(danger),
             std::chrono::duration<double, std::milli>(t1 - t0).count());
  fmt::print("warning zone (horizon {:.2f} s): {} voxels ({:.3f} m^3), box {}\n", timing.warning_horizon_s(),
             warning.count(), warning.count() * voxel_m3, box_text(warning));
  const StoppingDistance s = stopping_distance(m, timing, q, qd, d);
  fmt::print("ISO/TS 15066: fastest point {:.3f} m/s (link {}), S_r {:.3f} m + S_s {:.3f} m = {:.3f} m\n",
             s.fastest_point_speed_m_s, s.fastest_link >= 0 ? m.links()[size_t(s.fastest_link)].name : "-",
             s.reaction_distance_m, s.stopping_distance_m, s.total_m());
  if (!a.png.empty()) {
    io::write_png(a.png, render(posed, danger, warning, std::max(2, int(std::lround(0.2 / grid.voxel_size_m())))));
    fmt::print("wrote {}\n", a.png);
  }
  return exit_ok;
}

}  // namespace

void register_robot(CLI::App& app, CommandResult& result) {
  auto* cmd = app.add_subcommand("robot", "Load a robot (URDF + meshes); show its model, posed occupancy and zones");
  auto a = std::make_shared<RobotArgs>();
  cmd->add_option("URDF", a->urdf, "robot URDF file")->required();
  cmd->add_option("--q", a->q, "joint positions (rad / m), one per dof");
  cmd->add_option("--qd", a->qd, "joint velocities (rad/s / m/s), one per dof");
  cmd->add_option("--png", a->png, "write a picture of the robot, danger and warning zones");
  cmd->add_option("--voxel-size", a->voxel_size_m, "fused voxel size [m] (default 0.05)")->check(finite_positive());
  cmd->add_option("--max-accel", a->max_accel, "max acceleration of every joint [rad/s^2] (default 6)")
      ->check(finite_positive());
  cmd->add_flag("--visual", a->visual, "voxelize the <visual> geometry instead of <collision>");
  cmd->add_option("--property-cases", a->property_cases,
                  "run the danger-zone safety property on this many random cases and report escapes")
      ->check(finite_non_negative());
  cmd->add_option("--seed", a->seed, "seed of the property run (default 1)");
  cmd->callback([&result, a] { result.action = [a] { return run_robot(*a); }; });
}

}  // namespace cellguard::app
