// Heat-map pictures of the observation count: horizontal slices and a top view of the
// lowest count over height, with the sensors drawn (position, optical axis, id).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "io/draw.hpp"
#include "io/image_write.hpp"
#include "placement/report.hpp"

namespace cellguard::placement {

namespace {

constexpr Rgb8 kStatic{110, 110, 110};
constexpr Rgb8 kRobot{70, 90, 140};
constexpr Rgb8 kUnseenAccessible{220, 20, 60};
constexpr Rgb8 kUnseenInaccessible{55, 35, 70};
constexpr Rgb8 kCount[] = {{250, 200, 60}, {150, 210, 90}, {60, 170, 90}, {20, 110, 70}};  // 1, 2, 3, >= 4
constexpr Rgb8 kWhite{255, 255, 255};
constexpr Rgb8 kBlack{0, 0, 0};
constexpr int kLegendPx = 44;
constexpr int kTitlePx = 22;

Rgb8 voxel_color(uint8_t count, bool is_static, bool accessible) {
  if (is_static) return kStatic;
  if (count == kNotInDomain) return kRobot;
  if (count == 0) return accessible ? kUnseenAccessible : kUnseenInaccessible;
  return kCount[std::min<int>(count, 4) - 1];
}

struct Canvas {
  Image<Rgb8> image;
  int scale = 1;
  int ny = 0;
  Vec3d origin = Vec3d::Zero();
  double voxel_m = 1.0;
  // World x, y -> pixel (x right, y up).
  Vec2d to_px(double x, double y) const {
    return {(x - origin.x()) / voxel_m * scale, kTitlePx + (ny - (y - origin.y()) / voxel_m) * scale};
  }
};

Canvas make_canvas(const GridGeometry& g) {
  Canvas c;
  c.scale = std::max(1, 480 / std::max(g.nx(), g.ny()));
  c.ny = g.ny();
  c.origin = g.origin_m();
  c.voxel_m = g.voxel_size_m();
  c.image = Image<Rgb8>(g.nx() * c.scale, g.ny() * c.scale + kTitlePx + kLegendPx, kWhite);
  return c;
}

void paint_cell(Canvas& c, int x, int y, Rgb8 color) {
  const int u0 = x * c.scale, v0 = kTitlePx + (c.ny - 1 - y) * c.scale;
  io::fill_rect(c.image, u0, v0, u0 + c.scale - 1, v0 + c.scale - 1, color);
}

void draw_sensors(Canvas& c, std::span<const SensorView> sensors) {
  for (const SensorView& s : sensors) {
    const Vec3d o = s.T_world_sensor.translation();
    const Vec3d axis = s.T_world_sensor.linear().col(2);
    const Vec2d p = c.to_px(o.x(), o.y());
    const Vec2d q = c.to_px(o.x() + 0.6 * axis.x(), o.y() + 0.6 * axis.y());
    io::draw_line(c.image, int(p.x()), int(p.y()), int(q.x()), int(q.y()), kBlack, 2);
    io::fill_circle(c.image, p.x(), p.y(), 6.0, kBlack);
    io::fill_circle(c.image, p.x(), p.y(), 4.0, kWhite);
    const bool right = p.x() < 0.5 * c.image.width();
    const bool below = p.y() < 0.5 * c.image.height();
    io::draw_text(c.image, int(p.x()) + (right ? 9 : -9), int(p.y()) + (below ? 18 : -10), s.id, kBlack, 11.0,
                  right ? io::TextAnchor::left : io::TextAnchor::right);
  }
}

void draw_legend(Canvas& c, const std::string& title) {
  io::draw_text(c.image, 4, 16, title, kBlack, 12.0);
  struct Item {
    Rgb8 color;
    const char* label;
  };
  const Item items[] = {{kUnseenAccessible, "0 accessible"}, {kUnseenInaccessible, "0 closed"}, {kCount[0], "1"},
                        {kCount[1], "2"},   {kCount[2], "3"},  {kCount[3], ">=4"},
                        {kStatic, "static"}, {kRobot, "robot"}};
  const int v0 = c.image.height() - kLegendPx + 8;
  int u = 4;
  for (const Item& it : items) {
    io::fill_rect(c.image, u, v0, u + 12, v0 + 12, it.color);
    io::draw_rect(c.image, u, v0, u + 12, v0 + 12, kBlack);
    io::draw_text(c.image, u + 16, v0 + 11, it.label, kBlack, 10.0);
    u += 18 + io::measure_text(it.label, 10.0).width_px + 8;
  }
  io::draw_text(c.image, 4, v0 + 30, "colour = sensors observing the voxel (worst over robot samples)", kBlack, 10.0);
}

void paint_slice(Canvas& c, const PlacementReport& r, int z) {
  const LayoutObservations& o = r.observations;
  const GridGeometry& g = o.grid();
  for (int y = 0; y < g.ny(); ++y)
    for (int x = 0; x < g.nx(); ++x)
      paint_cell(c, x, y, voxel_color(r.min_count.at(x, y, z), o.static_occupied.test(x, y, z), o.accessible.test(x, y, z)));
}

int layer_of(const GridGeometry& g, double h_m) {
  return std::clamp(g.voxel_of(Vec3d(g.origin_m().x(), g.origin_m().y(), h_m)).z(), 0, g.nz() - 1);
}

}  // namespace

std::vector<std::filesystem::path> write_pictures(const std::filesystem::path& dir, const PlacementReport& r,
                                                  std::span<const double> heights_m) {
  const LayoutObservations& o = r.observations;
  const GridGeometry& g = o.grid();
  std::vector<std::filesystem::path> written;
  auto save = [&](Canvas& c, const std::string& title, const std::string& name) {
    draw_sensors(c, r.sensors);
    draw_legend(c, title);
    const std::filesystem::path file = dir / name;
    io::write_png(file, c.image);
    written.push_back(file);
  };
  for (double h : heights_m) {
    const int z = layer_of(g, h);
    Canvas c = make_canvas(g);
    paint_slice(c, r, z);
    save(c, fmt::format("{}: slice at {:.3f} m", r.name, g.center_of({0, 0, z}).z()), fmt::format("slice_{:.1f}m.png", h));
  }
  {
    const int z = layer_of(g, worst_height_m(r));
    Canvas c = make_canvas(g);
    paint_slice(c, r, z);
    save(c, fmt::format("{}: worst height {:.3f} m (most unobserved accessible)", r.name, g.center_of({0, 0, z}).z()),
         "top_worst.png");
  }
  // Per column the lowest count over the person band [kBandLow_m, kBandHigh_m] (static and
  // robot-only voxels skipped); red where a voxel of the column is unobserved and accessible.
  constexpr double kBandLow_m = 0.1, kBandHigh_m = 1.8;
  Canvas c = make_canvas(g);
  for (int y = 0; y < g.ny(); ++y)
    for (int x = 0; x < g.nx(); ++x) {
      int lowest = 256;
      bool unseen_accessible = false, any = false;
      for (int z = layer_of(g, kBandLow_m); z <= layer_of(g, kBandHigh_m); ++z) {
        if (o.static_occupied.test(x, y, z)) continue;
        const uint8_t n = r.min_count.at(x, y, z);
        if (n == kNotInDomain) continue;
        any = true;
        lowest = std::min<int>(lowest, n);
        unseen_accessible |= n == 0 && o.accessible.test(x, y, z);
      }
      const Rgb8 color = !any ? kStatic : lowest == 0 ? (unseen_accessible ? kUnseenAccessible : kUnseenInaccessible)
                                                      : kCount[std::min(lowest, 4) - 1];
      paint_cell(c, x, y, color);
    }
  save(c, fmt::format("{}: lowest count over heights {:.1f}-{:.1f} m", r.name, kBandLow_m, kBandHigh_m), "top_lowest.png");
  return written;
}

}  // namespace cellguard::placement
