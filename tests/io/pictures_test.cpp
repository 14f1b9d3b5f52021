// PNG writing, colour maps, drawing primitives and plots: files are written with the right
// size, shapes colour exactly the pixels they should, and charts show their data.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/config_error.hpp"
#include "io/colormap.hpp"
#include "io/draw.hpp"
#include "io/image_read.hpp"
#include "io/image_write.hpp"
#include "io/plot.hpp"
#include "io_test_util.hpp"

namespace cellguard::io {
namespace {

namespace fs = std::filesystem;
constexpr Rgb8 k_white{255, 255, 255};
constexpr Rgb8 k_red{220, 20, 30};

int64_t count_color(const Image<Rgb8>& img, Rgb8 c) {
  int64_t n = 0;
  for (int64_t i = 0; i < img.size(); ++i) n += img[i] == c;
  return n;
}

double luminance(Rgb8 c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

TEST(Pictures, PngRoundTripKeepsChannelOrderAndSize) {
  const fs::path dir = test::fresh_temp_dir("png");
  std::mt19937 rng(3);
  Image<Rgb8> rgb(37, 19);
  for (int64_t i = 0; i < rgb.size(); ++i) rgb[i] = {uint8_t(rng()), uint8_t(rng()), uint8_t(rng())};
  rgb.at(0, 0) = {255, 0, 0};
  write_png(dir / "rgb.png", rgb);
  const auto h = read_png_header(dir / "rgb.png");
  ASSERT_TRUE(h);
  EXPECT_EQ(h->width_px, 37);
  EXPECT_EQ(h->height_px, 19);
  EXPECT_EQ(h->bit_depth, 8);
  EXPECT_EQ(h->color_type, 2);
  const Image<Rgb8> back = read_rgb_image(dir / "rgb.png");
  EXPECT_TRUE(back == rgb);
  EXPECT_EQ(back.at(0, 0), (Rgb8{255, 0, 0}));  // red stays red (no BGR swap)
  Image<uint8_t> g(5, 4, 9);
  write_png(dir / "g.png", g);
  EXPECT_TRUE(read_gray8_image(dir / "g.png") == g);
  EXPECT_THROW(write_png(dir / "no_such_folder" / "x.png", g), ConfigError);
  fs::remove_all(dir);
}

TEST(Pictures, ThirtyTwoBitLabelsRoundTripLosslessly) {
  const fs::path dir = test::fresh_temp_dir("labels");
  std::mt19937 rng(5);
  Image<uint32_t> labels(23, 17);
  for (int64_t i = 0; i < labels.size(); ++i) labels[i] = uint32_t(rng());
  labels[0] = 0, labels[1] = 0xffffffffu, labels[2] = 0x000000ffu;  // alpha byte extremes
  write_label_png(dir / "l.png", labels);
  EXPECT_TRUE(read_label_image(dir / "l.png") == labels);
  Image<uint16_t> l16(4, 4, 40000);
  write_png(dir / "l16.png", l16);
  EXPECT_EQ(read_label_image(dir / "l16.png").at(3, 3), 40000u);
  write_png(dir / "rgb.png", Image<Rgb8>(4, 4));
  EXPECT_THROW(read_label_image(dir / "rgb.png"), ConfigError);
  fs::remove_all(dir);
}

TEST(Pictures, FilledCircleColoursExactlyThePixelsInside) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> c(-10.0, 70.0), r(0.0, 25.0);
  for (int trial = 0; trial < 200; ++trial) {
    Image<Rgb8> img(64, 48, k_white);
    const double cu = c(rng), cv = c(rng), rad = r(rng);
    fill_circle(img, cu, cv, rad, k_red);
    for (int v = 0; v < img.height(); ++v)
      for (int u = 0; u < img.width(); ++u) {
        const bool inside = (u - cu) * (u - cu) + (v - cv) * (v - cv) <= rad * rad;
        ASSERT_EQ(img.at(u, v) == k_red, inside) << trial << " " << u << "," << v;
      }
  }
  Image<Rgb8> img(21, 21, k_white);
  fill_circle(img, 10, 10, 3, k_red);
  EXPECT_EQ(count_color(img, k_red), 29);  // lattice points with u^2 + v^2 <= 9
}

TEST(Pictures, ShapesClipAndStayWhereTheyBelong) {
  Image<Rgb8> img(40, 30, k_white);
  fill_rect(img, -5, -5, 4, 2, k_red);  // partly outside
  EXPECT_EQ(count_color(img, k_red), 5 * 3);
  fill_rect(img, 100, 100, 200, 200, k_red);  // wholly outside: nothing
  EXPECT_EQ(count_color(img, k_red), 15);
  Image<Rgb8> lines(40, 30, k_white);
  draw_line(lines, 5, 20, 35, 20, k_red);
  draw_rect(lines, 2, 2, 10, 8, k_red);
  draw_circle(lines, 30, 8, 5, k_red);
  draw_line(lines, -100, -100, 500, 500, k_red);  // clipped, no crash
  for (int v = 0; v < 30; ++v)
    for (int u = 0; u < 40; ++u) {
      const bool near_shape = std::abs(v - 20) <= 1 || (u <= 11 && v <= 9) ||
                              std::hypot(u - 30, v - 8) <= 6.5 || std::abs(u - v) <= 2;
      if (!near_shape) {
        ASSERT_EQ(lines.at(u, v), k_white) << u << "," << v;
      }
    }
  EXPECT_NE(lines.at(20, 20), k_white);
  EXPECT_EQ(lines.at(2, 5), k_red);  // the rectangle's left edge (not antialiased)
}

TEST(Pictures, BlendAndOutlineMask) {
  Image<Rgb8> img(10, 10, Rgb8{100, 200, 0});
  Image<uint8_t> mask(10, 10, 0);
  for (int v = 2; v <= 6; ++v)
    for (int u = 3; u <= 7; ++u) mask.at(u, v) = 1;
  blend_mask(img, mask, Rgb8{200, 0, 255}, 0.5);
  EXPECT_EQ(img.at(4, 4), (Rgb8{150, 100, 128}));  // 127.5 rounds up
  EXPECT_EQ(img.at(0, 0), (Rgb8{100, 200, 0}));
  outline_mask(img, mask, k_red);
  EXPECT_EQ(img.at(3, 2), k_red);
  EXPECT_EQ(img.at(7, 6), k_red);
  EXPECT_EQ(img.at(5, 4), (Rgb8{150, 100, 128}));  // interior untouched
  EXPECT_EQ(count_color(img, k_red), 16);           // the 5x5 square's rim
  EXPECT_THROW(blend_mask(img, Image<uint8_t>(3, 3), k_red, 0.5), std::invalid_argument);
}

TEST(Pictures, TextLandsInsideItsMeasuredBox) {
  Image<Rgb8> img(200, 40, k_white);
  const TextSize s = measure_text("HALT 12.5 s", 14);
  EXPECT_GT(s.width_px, 50);
  EXPECT_NEAR(s.height_px, 14, 2);
  draw_text(img, 100, 25, "HALT 12.5 s", k_red, 14, TextAnchor::center);
  int64_t changed = 0;
  for (int v = 0; v < 40; ++v)
    for (int u = 0; u < 200; ++u)
      if (img.at(u, v) != k_white) {
        ++changed;
        ASSERT_GE(u, 100 - s.width_px / 2 - 2);
        ASSERT_LE(u, 100 + s.width_px / 2 + 2);
        ASSERT_GE(v, 25 - s.height_px - 2);
        ASSERT_LE(v, 25 + s.baseline_px + 2);
      }
  EXPECT_GT(changed, 50);
}

TEST(Pictures, ColourMaps) {
  double last = -1;
  for (int i = 0; i <= 100; ++i) {
    const double l = luminance(heat_color(i / 100.0));
    EXPECT_GE(l, last - 1.0) << i;  // monotonic (up to rounding)
    last = l;
  }
  EXPECT_EQ(heat_color(-1), heat_color(0));
  EXPECT_EQ(heat_color(NAN), heat_color(0));
  EXPECT_EQ(heat_color(2), heat_color(1));
  Image<float> counts(3, 1);
  counts[0] = 0, counts[1] = 5, counts[2] = 10;
  const auto hm = heat_map(counts);
  EXPECT_EQ(hm[0], (Rgb8{0, 0, 0}));
  EXPECT_EQ(hm[2], heat_color(1.0));
  EXPECT_GT(luminance(hm[2]), luminance(hm[1]));
  Image<float> depth(4, 1);
  depth[0] = 0, depth[1] = NAN, depth[2] = 0.5, depth[3] = 5.0;
  const auto dc = colorize_depth(depth, 0.5, 5.0);
  EXPECT_EQ(dc[0], (Rgb8{0, 0, 0}));
  EXPECT_EQ(dc[1], (Rgb8{0, 0, 0}));
  EXPECT_GT(dc[2].r, dc[2].b);  // near is warm
  EXPECT_GT(dc[3].b, dc[3].r);  // far is cool
  EXPECT_EQ(label_color(0), (Rgb8{0, 0, 0}));
  EXPECT_NE(label_color(1), label_color(2));
  EXPECT_EQ(upscale_nearest(dc, 3).width(), 12);
  EXPECT_EQ(upscale_nearest(dc, 3).at(7, 2), dc[2]);
}

TEST(Plots, LinePlotHasSizeAxesDataAndLegend) {
  const fs::path dir = test::fresh_temp_dir("plots");
  Series sep{"separation [m]", {}, {}, {}, palette_color(0), Style::line, 2};
  Series state{"ur10e", {}, {}, {}, palette_color(3), Style::step, 2};
  for (int i = 0; i <= 200; ++i) {
    const double t = i * 0.05;
    sep.x.push_back(t);
    sep.y.push_back(2.5 - 2.0 * std::exp(-std::pow(t - 5, 2) / 2.0));
    state.x.push_back(t);
    state.y.push_back(t > 4 && t < 6 ? 2 : (t > 3 && t < 7 ? 1 : 0));
  }
  sep.y[100] = NAN;  // a gap
  PlotSpec spec;
  spec.title = "Separation distance";
  spec.x_label = "time [s]";
  spec.y_label = "distance [m]";
  spec.width_px = 800;
  spec.height_px = 300;
  spec.h_lines = {{1.0, "warning distance", Rgb8{255, 140, 0}}};
  spec.x_bands = {{4.0, 6.0, Rgb8{255, 220, 220}}};
  const Series both[] = {sep};
  const Image<Rgb8> img = render_line_plot(spec, both);
  EXPECT_EQ(img.width(), 800);
  EXPECT_EQ(img.height(), 300);
  EXPECT_GT(count_color(img, palette_color(0)), 300);           // the curve
  EXPECT_GT(count_color(img, Rgb8{255, 220, 220}), 5000);        // the halt band
  EXPECT_EQ(img.at(0, 0), k_white);
  write_line_plot(dir / "separation.png", spec, both);

  PlotSpec states = spec;
  states.title = "Robot state";
  states.y_label = "";
  states.h_lines.clear();
  states.y_ticks = {{0, "RUN"}, {1, "SLOW"}, {2, "HALT"}};
  const Series s2[] = {state};
  const Image<Rgb8> st = render_line_plot(states, s2);
  const Image<Rgb8> panels[] = {st, img};
  const Image<Rgb8> stacked = stack_vertical(panels);
  EXPECT_EQ(stacked.height(), 600);
  write_png(dir / "timeline.png", stacked);
  const auto h = read_png_header(dir / "timeline.png");
  ASSERT_TRUE(h);
  EXPECT_EQ(h->width_px, 800);
  EXPECT_EQ(h->height_px, 600);

  const Series bad[] = {Series{"bad", {1, 2}, {1}, {}, k_red, Style::line, 1}};
  EXPECT_THROW(render_line_plot(spec, bad), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(Plots, DotsWithErrorBars) {
  Series fp{"false positives", {0, 1, 2, 3}, {1, 4, 2, 3}, {0.5, 1, 0.2, 0.3}, palette_color(1), Style::line_dots, 2};
  Series fn{"false negatives", {0, 1, 2, 3}, {0, 0.5, 0.1, 0}, {}, palette_color(2), Style::dots, 2};
  PlotSpec spec;
  spec.x_label = "position [m]";
  spec.width_px = 500;
  spec.height_px = 320;
  const Series s[] = {fp, fn};
  const Image<Rgb8> img = render_line_plot(spec, s);
  EXPECT_GT(count_color(img, palette_color(1)), 50);
  EXPECT_GT(count_color(img, palette_color(2)), 20);
}

TEST(Plots, GroupedBarsAreProportionalToTheirValues) {
  BarChartSpec spec;
  spec.title = "Missed pixels by clothing";
  spec.y_label = "missed pixels [%]";
  spec.categories = {"camo", "navy", "black"};
  spec.width_px = 600;
  spec.height_px = 400;
  const Rgb8 a = palette_color(0), b = palette_color(1);
  const BarSeries s[] = {{"stereo", {2, 6, 40}, {1, 2, 5}, a}, {"range", {4, 4, 20}, {}, b}};
  const Image<Rgb8> img = render_bar_chart(spec, s);
  // Bar heights: the tallest column of each series' colour (the "black" group, 40 vs 20).
  const auto column_height = [&](Rgb8 c) {
    int best = 0;
    for (int u = 0; u < img.width(); ++u) {
      int n = 0;
      for (int v = 0; v < img.height(); ++v) n += img.at(u, v) == c;
      best = std::max(best, n);
    }
    return best;
  };
  const int tall_a = column_height(a), tall_b = column_height(b);
  EXPECT_NEAR(double(tall_a) / tall_b, 2.0, 0.1);  // 40 vs 20
  const fs::path dir = test::fresh_temp_dir("bars");
  write_bar_chart(dir / "fig8.png", spec, s);
  const auto h = read_png_header(dir / "fig8.png");
  ASSERT_TRUE(h);
  EXPECT_EQ(h->width_px, 600);
  const BarSeries wrong[] = {{"x", {1, 2}, {}, a}};
  EXPECT_THROW(render_bar_chart(spec, wrong), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(Plots, NiceTicks) {
  EXPECT_EQ(nice_ticks(0, 10, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(nice_ticks(0.03, 0.97, 4), (std::vector<double>{0.2, 0.4, 0.6000000000000001, 0.8}));
  const auto t = nice_ticks(-1.3, 2.7, 8);
  EXPECT_EQ(t.front(), -1.0);
  EXPECT_EQ(t.back(), 2.5);
}

}  // namespace
}  // namespace cellguard::io
