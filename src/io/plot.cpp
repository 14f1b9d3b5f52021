// Plot rendering with OpenCV drawing primitives on a white canvas.
#include "io/plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "io/draw.hpp"
#include "io/image_write.hpp"
#include "io/internal/cv_view.hpp"

namespace cellguard::io {

using internal::as_mat;
using internal::scalar;

namespace {

constexpr Rgb8 k_black{0, 0, 0};
constexpr Rgb8 k_text{30, 30, 30};
constexpr Rgb8 k_grid{228, 228, 228};
constexpr double k_tick_font_px = 12;
constexpr double k_label_font_px = 14;
constexpr double k_title_font_px = 17;
constexpr int k_shift = 4;  // sub-pixel bits for antialiased polylines
constexpr double k_sub = 1 << k_shift;

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
};

// The plot area in canvas pixels and the data window it shows.
struct Axes {
  int left = 0, top = 0, right = 0, bottom = 0;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  double px(double x) const { return left + (x - x0) / (x1 - x0) * (right - left); }
  double py(double y) const { return bottom - (y - y0) / (y1 - y0) * (bottom - top); }
  cv::Point sub(double x, double y) const {  // fixed-point for cv's `shift`
    return {int(std::lround(px(x) * k_sub)), int(std::lround(py(y) * k_sub))};
  }
};

void widen_if_flat(double& lo, double& hi) {
  if (hi > lo) return;
  const double pad = lo == 0 ? 1.0 : std::abs(lo) * 0.1;
  lo -= pad, hi += pad;
}

int decimals_for(double step) { return std::max(0, int(-std::floor(std::log10(step) + 1e-9))); }

std::string tick_label(double v, double step) {
  if (std::abs(v) < step * 1e-6) v = 0;  // no "-0.0"
  return fmt::format("{:.{}f}", v, decimals_for(step));
}

std::vector<Tick> auto_ticks(double lo, double hi, int target) {
  const auto values = nice_ticks(lo, hi, target);
  const double step = values.size() > 1 ? values[1] - values[0] : 1.0;
  std::vector<Tick> out;
  for (double v : values) out.push_back({v, tick_label(v, step)});
  return out;
}

void draw_text_rotated(Image<Rgb8>& canvas, int cu, int cv, const std::string& text, double height_px) {
  const TextSize s = measure_text(text, height_px);
  Image<Rgb8> strip(s.width_px + 4, s.height_px + s.baseline_px + 4, Rgb8{255, 255, 255});
  draw_text(strip, 2, 2 + s.height_px, text, k_text, height_px);
  cv::Mat rotated;
  cv::rotate(as_mat(strip), rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int u0 = cu - rotated.cols / 2, v0 = cv - rotated.rows / 2;
  for (int v = 0; v < rotated.rows; ++v)
    for (int u = 0; u < rotated.cols; ++u)
      if (canvas.inside(u0 + u, v0 + v)) {
        const auto& p = rotated.at<cv::Vec3b>(v, u);
        canvas.at(u0 + u, v0 + v) = {p[0], p[1], p[2]};
      }
}

// Margins from the label sizes, then the frame, grid, ticks and labels.
Axes layout(const std::string& title, const std::string& x_label, const std::string& y_label, int width, int height,
            const std::vector<Tick>& y_ticks) {
  int tick_w = 0;
  for (const auto& t : y_ticks) tick_w = std::max(tick_w, measure_text(t.label, k_tick_font_px).width_px);
  Axes a;
  a.left = 10 + (y_label.empty() ? 0 : 24) + tick_w + 10;
  a.right = width - 20;
  a.top = title.empty() ? 14 : 40;
  a.bottom = height - (x_label.empty() ? 30 : 56);
  if (a.right - a.left < 20 || a.bottom - a.top < 20)
    throw std::invalid_argument(fmt::format("plot '{}': {}x{} px is too small for its labels", title, width, height));
  return a;
}

void draw_frame(Image<Rgb8>& img, const Axes& a, const std::vector<Tick>& x_ticks, const std::vector<Tick>& y_ticks,
                const std::string& title, const std::string& x_label, const std::string& y_label) {
  for (const auto& t : y_ticks) {
    const int v = int(std::lround(a.py(t.value)));
    if (v < a.top || v > a.bottom) continue;
    draw_line(img, a.left, v, a.right, v, k_grid);
    draw_line(img, a.left - 5, v, a.left, v, k_black);
    draw_text(img, a.left - 8, v + int(k_tick_font_px / 2), t.label, k_text, k_tick_font_px, TextAnchor::right);
  }
  for (const auto& t : x_ticks) {
    const int u = int(std::lround(a.px(t.value)));
    if (u < a.left || u > a.right) continue;
    draw_line(img, u, a.top, u, a.bottom, k_grid);
    draw_line(img, u, a.bottom, u, a.bottom + 5, k_black);
    draw_text(img, u, a.bottom + 20, t.label, k_text, k_tick_font_px, TextAnchor::center);
  }
  draw_rect(img, a.left, a.top, a.right, a.bottom, k_black);
  if (!title.empty()) draw_text(img, (a.left + a.right) / 2, 26, title, k_black, k_title_font_px, TextAnchor::center);
  if (!x_label.empty())
    draw_text(img, (a.left + a.right) / 2, img.height() - 12, x_label, k_text, k_label_font_px, TextAnchor::center);
  if (!y_label.empty()) draw_text_rotated(img, 18, (a.top + a.bottom) / 2, y_label, k_label_font_px);
}

struct LegendEntry {
  std::string label;
  Rgb8 color;
  bool line, dot, box;
};

void draw_legend(Image<Rgb8>& img, const Axes& a, const std::vector<LegendEntry>& entries) {
  if (entries.empty()) return;
  int w = 0;
  for (const auto& e : entries) w = std::max(w, measure_text(e.label, k_tick_font_px).width_px);
  const int row_h = 20, box_w = w + 48, box_h = int(entries.size()) * row_h + 10;
  const int u0 = a.right - box_w - 8, v0 = a.top + 8;
  fill_rect(img, u0, v0, u0 + box_w, v0 + box_h, Rgb8{255, 255, 255});
  draw_rect(img, u0, v0, u0 + box_w, v0 + box_h, Rgb8{160, 160, 160});
  for (size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    const int v = v0 + 15 + int(i) * row_h;
    if (e.box) fill_rect(img, u0 + 8, v - 6, u0 + 30, v + 6, e.color);
    if (e.line) draw_line(img, u0 + 8, v, u0 + 30, v, e.color, 2);
    if (e.dot) fill_circle(img, u0 + 19, v, 3.5, e.color);
    draw_text(img, u0 + 38, v + 5, e.label, k_text, k_tick_font_px);
  }
}

void check_series(const Series& s) {
  if (s.x.size() != s.y.size() || (!s.err.empty() && s.err.size() != s.y.size()))
    throw std::invalid_argument(fmt::format("plot series '{}': x, y and err sizes differ ({}, {}, {})", s.label,
                                            s.x.size(), s.y.size(), s.err.size()));
}

Axes fit_line_axes(const PlotSpec& spec, std::span<const Series> series, std::vector<Tick>& x_ticks,
                   std::vector<Tick>& y_ticks) {
  Range xr, yr;
  for (const Series& s : series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i])) continue;
      xr.add(s.x[i]);
      const double e = s.err.empty() ? 0.0 : std::abs(s.err[i]);
      yr.add(s.y[i] - e);
      yr.add(s.y[i] + e);
    }
  for (const auto& t : spec.y_ticks) yr.add(t.value);
  for (const auto& h : spec.h_lines) yr.add(h.y);
  double x0 = spec.x_min.value_or(xr.valid() ? xr.lo : 0.0), x1 = spec.x_max.value_or(xr.valid() ? xr.hi : 1.0);
  double y0 = yr.valid() ? yr.lo : 0.0, y1 = yr.valid() ? yr.hi : 1.0;
  widen_if_flat(x0, x1);
  widen_if_flat(y0, y1);
  const double pad = 0.06 * (y1 - y0);
  y0 = spec.y_min.value_or(y0 - pad);
  y1 = spec.y_max.value_or(y1 + pad);
  widen_if_flat(y0, y1);
  y_ticks = spec.y_ticks.empty() ? auto_ticks(y0, y1, std::max(3, spec.height_px / 70)) : spec.y_ticks;
  Axes a = layout(spec.title, spec.x_label, spec.y_label, spec.width_px, spec.height_px, y_ticks);
  a.x0 = x0, a.x1 = x1, a.y0 = y0, a.y1 = y1;
  x_ticks = auto_ticks(x0, x1, std::max(3, (a.right - a.left) / 90));
  return a;
}

// Polyline pieces between NaNs, in fixed-point canvas coordinates relative to the plot area.
void draw_series(cv::Mat& area, const Axes& a, const Series& s) {
  const cv::Point origin(int(a.left * k_sub), int(a.top * k_sub));
  std::vector<cv::Point> piece;
  const auto flush = [&] {
    if (piece.size() >= 2 && s.style != Style::dots)
      cv::polylines(area, piece, false, scalar(s.color), std::max(1, s.line_width_px), cv::LINE_AA, k_shift);
    piece.clear();
  };
  for (size_t i = 0; i < s.x.size(); ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
      flush();
      continue;
    }
    if (s.style == Style::step && !piece.empty()) piece.push_back(a.sub(s.x[i], s.y[i - 1]) - origin);
    piece.push_back(a.sub(s.x[i], s.y[i]) - origin);
  }
  flush();
  for (size_t i = 0; i < s.x.size(); ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
    const cv::Point p = a.sub(s.x[i], s.y[i]) - origin;
    if (!s.err.empty() && std::isfinite(s.err[i]) && s.err[i] != 0) {
      const cv::Point lo = a.sub(s.x[i], s.y[i] - s.err[i]) - origin, hi = a.sub(s.x[i], s.y[i] + s.err[i]) - origin;
      const cv::Point cap(int(4 * k_sub), 0);
      for (const auto& [p0, p1] : {std::pair{lo, hi}, std::pair{lo - cap, lo + cap}, std::pair{hi - cap, hi + cap}})
        cv::line(area, p0, p1, scalar(s.color), 1, cv::LINE_AA, k_shift);
    }
    if (s.style == Style::dots || s.style == Style::line_dots)
      cv::circle(area, p, int(3.5 * k_sub), scalar(s.color), cv::FILLED, cv::LINE_AA, k_shift);
  }
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;  // in [1, 10): round to the nearest of 1, 2, 5, 10
  double step = (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * mag;
  std::vector<double> out;
  for (int attempt = 0; attempt < 4; ++attempt, step /= 2) {
    out.clear();
    for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + step * 1e-9; k += 1) out.push_back(k * step);
    if (out.size() >= 2) break;  // a single tick says nothing about scale
  }
  return out;
}

Image<Rgb8> render_line_plot(const PlotSpec& spec, std::span<const Series> series) {
  for (const Series& s : series) check_series(s);
  std::vector<Tick> x_ticks, y_ticks;
  const Axes a = fit_line_axes(spec, series, x_ticks, y_ticks);
  Image<Rgb8> img(spec.width_px, spec.height_px, Rgb8{255, 255, 255});
  for (const Band& b : spec.x_bands) {
    const double u0 = std::clamp(a.px(std::min(b.x0, b.x1)), double(a.left), double(a.right));
    const double u1 = std::clamp(a.px(std::max(b.x0, b.x1)), double(a.left), double(a.right));
    if (u1 > u0) fill_rect(img, int(std::lround(u0)), a.top, int(std::lround(u1)), a.bottom, b.color);
  }
  draw_frame(img, a, x_ticks, y_ticks, spec.title, spec.x_label, spec.y_label);
  cv::Mat canvas = as_mat(img);
  cv::Mat area = canvas(cv::Rect(a.left, a.top, a.right - a.left + 1, a.bottom - a.top + 1));  // clips the data
  for (const RefLine& h : spec.h_lines) {
    const int v = int(std::lround(a.py(h.y)));
    if (v < a.top || v > a.bottom) continue;
    for (int u = a.left; u < a.right; u += 12) draw_line(img, u, v, std::min(u + 6, a.right), v, h.color);  // dashed
    draw_text(img, a.left + 6, v - 4, h.label, h.color, k_tick_font_px);
  }
  for (const Series& s : series) draw_series(area, a, s);
  draw_rect(img, a.left, a.top, a.right, a.bottom, k_black);
  std::vector<LegendEntry> legend;
  for (const Series& s : series)
    if (!s.label.empty())
      legend.push_back({s.label, s.color, s.style != Style::dots, s.style == Style::dots || s.style == Style::line_dots, false});
  if (spec.show_legend) draw_legend(img, a, legend);
  return img;
}

void write_line_plot(const std::filesystem::path& file, const PlotSpec& spec, std::span<const Series> series) {
  write_png(file, render_line_plot(spec, series));
}

Image<Rgb8> render_bar_chart(const BarChartSpec& spec, std::span<const BarSeries> series) {
  const size_t nc = spec.categories.size();
  if (nc == 0 || series.empty()) throw std::invalid_argument(fmt::format("bar chart '{}': no categories or no series", spec.title));
  Range yr;
  yr.add(0.0);
  for (const BarSeries& s : series) {
    if (s.values.size() != nc || (!s.err.empty() && s.err.size() != nc))
      throw std::invalid_argument(fmt::format("bar series '{}': expected {} values (and errors), got {} ({})", s.label, nc,
                                              s.values.size(), s.err.size()));
    for (size_t c = 0; c < nc; ++c) {
      const double e = s.err.empty() || !std::isfinite(s.err[c]) ? 0.0 : std::abs(s.err[c]);
      yr.add(s.values[c] + e);
      yr.add(s.values[c] - e);
    }
  }
  double y0 = spec.y_min.value_or(yr.lo), y1 = spec.y_max.value_or(yr.hi + 0.08 * (yr.hi - yr.lo));
  widen_if_flat(y0, y1);
  const auto y_ticks = auto_ticks(y0, y1, std::max(3, spec.height_px / 70));
  Axes a = layout(spec.title, spec.x_label, spec.y_label, spec.width_px, spec.height_px, y_ticks);
  a.x0 = 0, a.x1 = double(nc), a.y0 = y0, a.y1 = y1;
  Image<Rgb8> img(spec.width_px, spec.height_px, Rgb8{255, 255, 255});
  draw_frame(img, a, {}, y_ticks, spec.title, spec.x_label, spec.y_label);
  const double group_w = double(a.right - a.left) / double(nc), inner = 0.75 * group_w;
  const double bar_w = inner / double(series.size());
  const double base = std::clamp(0.0, y0, y1);
  for (size_t c = 0; c < nc; ++c) {
    const double g0 = a.left + double(c) * group_w + (group_w - inner) / 2;
    draw_text(img, int(std::lround(a.left + (double(c) + 0.5) * group_w)), a.bottom + 20, spec.categories[c], k_text,
              k_tick_font_px, TextAnchor::center);
    for (size_t s = 0; s < series.size(); ++s) {
      const BarSeries& b = series[s];
      const double v = b.values[c];
      if (!std::isfinite(v)) continue;
      const int u0 = int(std::lround(g0 + double(s) * bar_w)), u1 = int(std::lround(g0 + double(s + 1) * bar_w)) - 2;
      const int vb = int(std::lround(a.py(base))), vt = int(std::lround(a.py(std::clamp(v, y0, y1))));
      fill_rect(img, u0, std::min(vb, vt), u1, std::max(vb, vt), b.color);
      const int uc = (u0 + u1) / 2;
      int label_v = std::min(vt, vb);
      if (!b.err.empty() && std::isfinite(b.err[c]) && b.err[c] != 0) {
        const int lo = int(std::lround(a.py(std::clamp(v - std::abs(b.err[c]), y0, y1))));
        const int hi = int(std::lround(a.py(std::clamp(v + std::abs(b.err[c]), y0, y1))));
        const int cap = std::max(2, int(bar_w * 0.2));
        draw_line(img, uc, lo, uc, hi, Rgb8{40, 40, 40});
        draw_line(img, uc - cap, lo, uc + cap, lo, Rgb8{40, 40, 40});
        draw_line(img, uc - cap, hi, uc + cap, hi, Rgb8{40, 40, 40});
        label_v = std::min(label_v, hi);
      }
      if (spec.show_values)
        draw_text(img, uc, label_v - 4, fmt::format("{:.3g}", v), k_text, k_tick_font_px - 2, TextAnchor::center);
    }
  }
  draw_rect(img, a.left, a.top, a.right, a.bottom, k_black);
  std::vector<LegendEntry> legend;
  for (const BarSeries& s : series)
    if (!s.label.empty()) legend.push_back({s.label, s.color, false, false, true});
  if (spec.show_legend) draw_legend(img, a, legend);
  return img;
}

void write_bar_chart(const std::filesystem::path& file, const BarChartSpec& spec, std::span<const BarSeries> series) {
  write_png(file, render_bar_chart(spec, series));
}

Image<Rgb8> stack_vertical(std::span<const Image<Rgb8>> panels) {
  int w = 0, h = 0;
  for (const auto& p : panels) w = std::max(w, p.width()), h += p.height();
  Image<Rgb8> out(w, h, Rgb8{255, 255, 255});
  int v0 = 0;
  for (const auto& p : panels) {
    for (int v = 0; v < p.height(); ++v)
      for (int u = 0; u < p.width(); ++u) out.at(u, v0 + v) = p.at(u, v);
    v0 += p.height();
  }
  return out;
}

}  // namespace cellguard::io
