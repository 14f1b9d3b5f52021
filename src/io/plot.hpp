#pragma once
// A small plotting library for readable PNG charts: axes with "nice" ticks, grid, labels,
// title and legend. Line / step / dot plots (robot-state timelines, separation distance
// over time, false positives vs position) and grouped bar charts with error bars (the
// paper's Fig. 8: missed pixels by clothing / action, +- one standard deviation).
// Value types in, an Image<Rgb8> (or a PNG) out; NaN values leave gaps.
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/image.hpp"

namespace cellguard::io {

enum class Style {
  line,       // straight segments between points
  step,       // value holds until the next x (states over time)
  dots,       // markers only
  line_dots,  // segments and markers
};

struct Series {
  std::string label;        // empty: left out of the legend
  std::vector<double> x, y;
  std::vector<double> err;  // empty, or one per point: error bar y +- err
  Rgb8 color{31, 119, 180};
  Style style = Style::line;
  int line_width_px = 2;
};

struct Tick {
  double value = 0;
  std::string label;
};
struct RefLine {  // a horizontal reference line, e.g. a distance threshold
  double y = 0;
  std::string label;
  Rgb8 color{120, 120, 120};
};
struct Band {  // a shaded x interval behind the data, e.g. while a robot was halted
  double x0 = 0, x1 = 0;
  Rgb8 color{255, 225, 225};
};

struct PlotSpec {
  std::string title, x_label, y_label;
  int width_px = 960;
  int height_px = 540;
  std::optional<double> x_min, x_max, y_min, y_max;  // unset: from the data
  std::vector<Tick> y_ticks;  // non-empty: replaces the automatic y ticks (e.g. RUN / SLOW / HALT)
  std::vector<RefLine> h_lines;
  std::vector<Band> x_bands;
  bool show_legend = true;
};

// std::invalid_argument when a series' x, y (and err) sizes differ or the size is too small.
Image<Rgb8> render_line_plot(const PlotSpec& spec, std::span<const Series> series);
void write_line_plot(const std::filesystem::path& file, const PlotSpec& spec, std::span<const Series> series);

struct BarSeries {
  std::string label;
  std::vector<double> values;  // one per category
  std::vector<double> err;     // empty, or one per category: +- err
  Rgb8 color{31, 119, 180};
};

struct BarChartSpec {
  std::string title, x_label, y_label;
  int width_px = 800;
  int height_px = 500;
  std::vector<std::string> categories;  // groups along x
  std::optional<double> y_min, y_max;
  bool show_legend = true;
  bool show_values = false;  // print each bar's value above it
};

Image<Rgb8> render_bar_chart(const BarChartSpec& spec, std::span<const BarSeries> series);
void write_bar_chart(const std::filesystem::path& file, const BarChartSpec& spec, std::span<const BarSeries> series);

// Panels one above the other (narrower ones padded white on the right).
Image<Rgb8> stack_vertical(std::span<const Image<Rgb8>> panels);

// "Nice" tick values (1, 2, 5 x 10^k steps) covering [lo, hi] with about `target` ticks.
std::vector<double> nice_ticks(double lo, double hi, int target);

}  // namespace cellguard::io
