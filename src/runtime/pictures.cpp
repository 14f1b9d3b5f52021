#include "runtime/pictures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string_view>

#include "background/dilation.hpp"
#include "io/draw.hpp"
#include "io/image_write.hpp"
#include "io/plot.hpp"
#include "sensors/camera_model.hpp"

namespace cellguard::runtime {

namespace {

const Rgb8 kDanger{230, 30, 30}, kWarning{255, 150, 0}, kSafety{40, 200, 60}, kRobot{70, 110, 230},
    kBackground{150, 150, 150}, kObserved{20, 150, 40}, kUnobserved{160, 60, 200}, kWhite{255, 255, 255},
    kBlack{0, 0, 0};

const char* command_name(Command c) { return c == Command::run ? "RUN" : c == Command::slow ? "SLOW" : "HALT"; }

}  // namespace

Pictures::Pictures(const Pipeline& pipeline, int sensor)
    : p_(pipeline), sensor_(sensor), safety_(pipeline.grid()), hidden_in_danger_(pipeline.grid()),
      seen_people_(pipeline.grid()) {}

bool Pictures::project(const Vec3d& p_world, Vec2d& uv, double& depth_m) const {
  const SensorConfig& s = p_.config().sensors[size_t(sensor_)];
  const Vec3d p = s.T_world_sensor.inverse() * p_world;
  depth_m = p.z();
  return CameraModel::from_config(s).project(p, uv);
}

// Marks the image footprint of every voxel of `zone` (a square of the voxel's projected size).
void Pictures::splat(const BitGrid& zone, Image<uint8_t>& mask) const {
  const SensorConfig& s = p_.config().sensors[size_t(sensor_)];
  const GridGeometry& g = zone.geometry();
  zone.for_each_set([&](int x, int y, int z) {
    Vec2d uv;
    double d = 0;
    if (!project(g.center_of({x, y, z}), uv, d) || d <= 0.05) return;
    const int half = std::max(1, int(std::ceil(0.5 * s.intrinsics.fx * g.voxel_size_m() / d)));
    const int u0 = int(std::lround(uv.x())), v0 = int(std::lround(uv.y()));
    for (int v = v0 - half; v <= v0 + half; ++v)
      for (int u = u0 - half; u <= u0 + half; ++u)
        if (mask.inside(u, v)) mask.at(u, v) = 255;
  });
}

// Unobserved foreground inside any robot's danger zone: what holds a robot when nobody is seen.
const BitGrid& Pictures::unseen_in_danger(const SafetyCycle& cycle) {
  hidden_in_danger_.clear();
  for (size_t r = 0; r < p_.robots().size(); ++r) hidden_in_danger_ |= cycle.danger_zone(int(r));
  hidden_in_danger_ &= cycle.foreground().unobserved;
  return hidden_in_danger_;
}

Image<Rgb8> Pictures::sensor_view(const SafetyCycle& cycle, const DepthFrame* frame, const CycleReport& report) {
  const SensorConfig& s = p_.config().sensors[size_t(sensor_)];
  Image<Rgb8> img(s.width_px, s.height_px, Rgb8{40, 40, 40});
  if (frame && !frame->intensity.empty())
    for (int64_t i = 0; i < img.size(); ++i) {
      // Lightened so the zones stand out (the paper's note on its own Fig. 1).
      const uint8_t g = uint8_t(80 + frame->intensity[i] * 175 / 255);
      img[i] = {g, g, g};
    }
  Image<uint8_t> mask(s.width_px, s.height_px, 0);
  for (size_t r = 0; r < p_.robots().size(); ++r) {
    mask.fill(0);
    splat(cycle.warning_zone(int(r)), mask);
    io::blend_mask(img, mask, kWarning, 0.30);
    mask.fill(0);
    splat(cycle.danger_zone(int(r)), mask);
    io::blend_mask(img, mask, kDanger, 0.40);
  }
  if (!cycle.learning()) {
    // Safety zones around what the sensors see (people); unseen space is drawn only where it
    // lies in a danger zone (elsewhere, in an unobserved cell, it would tint the whole view).
    if (!safety_dilator_ || safety_dilator_->radius_m() != cycle.safety_radius_m())
      safety_dilator_ = std::make_unique<background::BallDilator>(p_.grid(), cycle.safety_radius_m());
    // People seen: the observed voxels of components with at least N_p of them (single noisy
    // voxels are components of their own and would zone the whole view).
    seen_people_.clear();
    const auto& buffers = cycle.component_buffers();
    for (size_t i = 0; i < buffers.runs.size(); ++i) {
      const int32_t id = buffers.run_label[i];
      if (id < 0 || cycle.components()[size_t(id)].observed_voxels < p_.config().people.min_blob_voxels) continue;
      const auto& run = buffers.runs[i];
      for (int x = run.x0; x <= run.x1; ++x) seen_people_.set(x, run.y, run.z);
    }
    seen_people_ &= cycle.foreground().observed;
    safety_dilator_->apply(seen_people_, safety_);
    mask.fill(0);
    splat(safety_, mask);
    io::blend_mask(img, mask, kSafety, 0.35);
    io::outline_mask(img, mask, kSafety);
    mask.fill(0);
    splat(unseen_in_danger(cycle), mask);
    io::blend_mask(img, mask, kUnobserved, 0.55);
  }
  for (size_t r = 0; r < report.robots.size(); ++r) {
    const RobotReport& rr = report.robots[r];
    Vec2d uv;
    double d = 0;
    if (rr.has_where && rr.command != Command::run && project(rr.where_m, uv, d) && d > 0) {
      const int radius = std::max(10, int(0.3 * s.intrinsics.fx / d));
      io::draw_circle(img, int(uv.x()), int(uv.y()), radius, rr.command == Command::halt ? kDanger : kWarning, 2);
    }
  }
  std::string text = fmt::format("{} t={:.2f}s", s.id, report.time_s);
  for (size_t r = 0; r < report.robots.size(); ++r)
    text += fmt::format("  {} {}", p_.config().robots[r].id, command_name(report.robots[r].command));
  io::fill_rect(img, 0, 0, s.width_px - 1, 14, kBlack);
  io::draw_text(img, 3, 11, text, kWhite, 11.0);
  return img;
}

// Top-down map, every column projected (any height). Layers, back to front: unobserved
// possibly-a-person space (pale: in an unobserved cell it is most of the map), warning and
// danger zones, unobserved space inside a danger zone (the usual cause of a HALT with nobody
// seen: strong), the static scene, the robots, observed people; circles where a robot's
// nearest contact is; a legend below.
Image<Rgb8> Pictures::top_view(const SafetyCycle& cycle, const CycleReport& report) {
  const GridGeometry& g = p_.grid();
  const int scale = std::max(1, 480 / std::max(g.nx(), g.ny()));
  constexpr int kTitle_px = 16, kLegend_px = 34;
  const int map_h = g.ny() * scale;
  Image<Rgb8> img(g.nx() * scale, kTitle_px + map_h + kLegend_px, kWhite);
  const auto cell_v = [&](int y) { return (g.ny() - 1 - y) * scale + kTitle_px; };  // +y up in the picture
  auto paint = [&](const BitGrid& grid, Rgb8 color, int min_z = 0) {
    grid.for_each_set([&](int x, int y, int z) {
      if (z < min_z) return;
      io::fill_rect(img, x * scale, cell_v(y), x * scale + scale - 1, cell_v(y) + scale - 1, color);
    });
  };
  const Rgb8 kUnobservedPale{228, 210, 242}, kWarningPale{255, 215, 160}, kDangerPale{250, 160, 160};
  if (!cycle.learning()) paint(cycle.foreground().unobserved, kUnobservedPale);
  for (size_t r = 0; r < p_.robots().size(); ++r) paint(cycle.warning_zone(int(r)), kWarningPale);
  for (size_t r = 0; r < p_.robots().size(); ++r) paint(cycle.danger_zone(int(r)), kDangerPale);
  if (!cycle.learning()) paint(unseen_in_danger(cycle), kUnobserved);
  // The static scene from 0.15 m above the floor's own layers up (lower, the floor's noisy
  // hit band would speckle the whole map).
  if (const auto* bg = cycle.background())
    paint(bg->static_occupied(), kBackground, bg->floor_layers() + int(std::ceil(0.15 / g.voxel_size_m())));
  for (size_t r = 0; r < p_.robots().size(); ++r) paint(cycle.robot_posed(int(r)), kRobot);
  if (!cycle.learning()) paint(cycle.foreground().observed, kObserved);
  for (const auto& s : p_.config().sensors) {
    const Vec3i v = g.voxel_of(s.T_world_sensor.translation());
    const int u = std::clamp(v.x(), 0, g.nx() - 1) * scale, vv = cell_v(std::clamp(v.y(), 0, g.ny() - 1));
    io::fill_circle(img, u + scale / 2.0, vv + scale / 2.0, 5, kBlack);
  }
  for (const RobotReport& rr : report.robots) {
    if (!rr.has_where || rr.command == Command::run) continue;
    const Vec3i v = g.voxel_of(rr.where_m);
    const int u = std::clamp(v.x(), 0, g.nx() - 1) * scale + scale / 2, vv = cell_v(std::clamp(v.y(), 0, g.ny() - 1)) + scale / 2;
    io::draw_circle(img, u, vv, 4 * scale, rr.command == Command::halt ? kDanger : kWarning, 2);
  }
  std::string text = fmt::format("top view t={:.2f}s", report.time_s);
  for (size_t r = 0; r < report.robots.size(); ++r)
    text += fmt::format("  {} {}", p_.config().robots[r].id, command_name(report.robots[r].command));
  io::draw_text(img, 3, 12, text, kBlack, 11.0);
  const struct { Rgb8 color; const char* label; } legend[] = {
      {kBackground, "static"},          {kRobot, "robot"},          {kDangerPale, "danger zone"},
      {kWarningPale, "warning zone"},   {kObserved, "person seen"}, {kUnobservedPale, "unseen, could be a person"},
      {kUnobserved, "unseen in a danger zone"}};
  int u = 3, v = kTitle_px + map_h + 4;
  for (const auto& e : legend) {
    const int w = 13 + int(7.6 * double(std::string_view(e.label).size())) + 12;
    if (u + w > img.width()) u = 3, v += 15;
    io::fill_rect(img, u, v, u + 9, v + 9, e.color);
    io::draw_text(img, u + 13, v + 9, e.label, kBlack, 10.0);
    u += w;
  }
  return img;
}

void Pictures::write_cycle(const std::filesystem::path& dir, const std::string& stem, const SafetyCycle& cycle,
                           const DepthFrame* frame, const CycleReport& report) {
  io::write_png(dir / (stem + "_view.png"), sensor_view(cycle, frame, report));
  io::write_png(dir / (stem + "_top.png"), top_view(cycle, report));
}

void Pictures::write_timeline(const std::filesystem::path& file, const WorkcellConfig& cfg,
                              const std::vector<TimelineSample>& samples, double warning_distance_m) {
  if (samples.size() < 2) return;
  std::vector<Image<Rgb8>> panels;
  const Rgb8 palette[] = {{31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {148, 103, 189}};
  {
    io::PlotSpec spec;
    spec.title = "Robot commands";
    spec.x_label = "time [s]";
    spec.height_px = 260;
    spec.y_min = -0.3;
    spec.y_max = 2.3;
    spec.y_ticks = {{0, "RUN"}, {1, "SLOW"}, {2, "HALT"}};
    std::vector<io::Series> series;
    for (size_t r = 0; r < cfg.robots.size(); ++r) {
      io::Series s;
      s.label = cfg.robots[r].id;
      s.style = io::Style::step;
      s.color = palette[r % 4];
      for (const auto& t : samples) {
        s.x.push_back(t.time_s);
        s.y.push_back(t.command[r] + 0.04 * double(r));
      }
      series.push_back(std::move(s));
    }
    panels.push_back(io::render_line_plot(spec, series));
  }
  {
    io::PlotSpec spec;
    spec.title = "Separation: nearest person to danger zone";
    spec.x_label = "time [s]";
    spec.y_label = "distance [m]";
    spec.height_px = 300;
    spec.y_min = 0.0;
    spec.h_lines = {{warning_distance_m, "safety radius", Rgb8{200, 60, 60}}};
    std::vector<io::Series> series;
    for (size_t r = 0; r < cfg.robots.size(); ++r) {
      io::Series s;
      s.label = cfg.robots[r].id;
      s.color = palette[r % 4];
      for (const auto& t : samples) {
        s.x.push_back(t.time_s);
        s.y.push_back(t.separation_m[r]);
      }
      series.push_back(std::move(s));
    }
    panels.push_back(io::render_line_plot(spec, series));
  }
  io::write_png(file, io::stack_vertical(panels));
}

}  // namespace cellguard::runtime
