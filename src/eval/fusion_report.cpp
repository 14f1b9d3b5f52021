// Outputs of `cellguard eval fusion`: per-sample and per-position CSV, Fig. 11-style plots
// (false positives / negatives against the position along the track, static vs moving) and
// the markdown summary.
#include <fmt/format.h>

#include <algorithm>
#include <array>

#include "eval/fusion_eval.hpp"
#include "eval/output.hpp"
#include "io/plot.hpp"

namespace cellguard::eval {

namespace {

constexpr double kFullyInView = 0.95;

void plot_rate(const FusionEvalResult& r, bool fp, const std::filesystem::path& file) {
  const auto stats = r.static_positions();
  io::Series st, mv;
  st.label = "static (mean ± std per position)";
  st.style = io::Style::line_dots;
  st.color = {31, 119, 180};
  for (const auto& p : stats) {
    if (p.samples == 0) continue;
    st.x.push_back(p.x_m);
    st.y.push_back(100.0 * (fp ? p.fp_mean : p.fn_mean));
    st.err.push_back(100.0 * (fp ? p.fp_std : p.fn_std));
  }
  mv.label = "moving (one dot per cycle)";
  mv.style = io::Style::dots;
  mv.color = {214, 39, 40};
  for (const auto& s : r.samples)
    if (s.moving) {
      mv.x.push_back(s.x_m);
      mv.y.push_back(100.0 * (fp ? s.rates.false_positive : s.rates.false_negative));
    }
  std::vector<io::Series> series = {st};
  if (mv.x.size() >= 2) series.push_back(mv);
  io::PlotSpec spec;
  spec.title = fp ? "False positives (Fig. 11a)" : "False negatives (Fig. 11b)";
  spec.x_label = "distance along the track (m)";
  spec.y_label = fp ? "false positive rate (%)" : "false negative rate (%)";
  spec.y_min = 0.0;
  spec.width_px = 800;
  spec.height_px = 450;
  spec.h_lines = {{5.0, "5 %", {150, 150, 150}}, {10.0, "10 %", {150, 150, 150}}};
  io::write_line_plot(file, spec, series);
}

}  // namespace

std::string write_fusion_eval(const FusionEvalResult& r, const FusionEvalOptions& o, const std::filesystem::path& dir) {
  make_output_dir(dir);
  {
    CsvFile csv(dir / "fusion_samples.csv", "mode,position,time_s,x_m,false_positive,false_negative,sensor_voxels,"
                                            "model_voxels,visible_share");
    for (const auto& s : r.samples)
      csv.row(fmt::format("{},{},{:.3f},{:.4f},{:.5f},{:.5f},{},{},{:.4f}", s.moving ? "moving" : "static", s.position,
                          s.time_s, s.x_m, s.rates.false_positive, s.rates.false_negative, s.rates.sensor_voxels,
                          s.rates.model_voxels, s.visible_share));
  }
  const auto stats = r.static_positions();
  // Moving samples binned to the nearest static position.
  std::vector<RunningStats> mfp(stats.size()), mfn(stats.size());
  const double half = stats.size() >= 2 ? 0.5 * (stats[1].x_m - stats[0].x_m) : 0.15;
  for (const auto& s : r.samples) {
    if (!s.moving) continue;
    for (size_t i = 0; i < stats.size(); ++i)
      if (std::abs(s.x_m - stats[i].x_m) <= half) {
        mfp[i].add(s.rates.false_positive);
        mfn[i].add(s.rates.false_negative);
        break;
      }
  }
  {
    CsvFile csv(dir / "fusion_positions.csv", "x_m,visible_share,static_fp_mean,static_fp_std,static_fn_mean,"
                                              "static_fn_std,static_samples,moving_fp_mean,moving_fn_mean,moving_samples,"
                                              "raycast_fp_mean,raycast_fn_mean,sensor_d2_0,sensor_d2_1,sensor_d2_2,"
                                              "sensor_d2_3,sensor_d2_4plus");
    for (size_t i = 0; i < stats.size(); ++i) {
      const auto& p = stats[i];
      const auto& h = p.sensor_by_dist2;
      csv.row(fmt::format("{:.2f},{:.4f},{:.5f},{:.5f},{:.5f},{:.5f},{},{:.5f},{:.5f},{},{:.5f},{:.5f},{},{},{},{},{}",
                          p.x_m, p.visible, p.fp_mean, p.fp_std, p.fn_mean, p.fn_std, p.samples, mfp[i].mean(),
                          mfn[i].mean(), mfp[i].count(), p.raycast_fp_mean, p.raycast_fn_mean, h[0], h[1], h[2], h[3],
                          h[4]));
    }
  }
  plot_rate(r, true, dir / "fig11a_false_positive.png");
  plot_rate(r, false, dir / "fig11b_false_negative.png");

  std::string md = "# eval fusion — fused-grid accuracy on a box pulled along a track (paper §IV-B, Fig. 11)\n\n";
  md += fmt::format(
      "Box {:.2f} × {:.2f} × {:.2f} m on a 0.25 m cart, track through the default testbed (four sensors, no robot), "
      "voxel {:.0f} cm; static: {} positions {:.0f} cm apart, {} cycles evaluated each (spread over the hold); moving at "
      "{:.0f} cm/s; seed {}{}. "
      "Model = the box's visible voxel shell, sensor = fused occupied voxels within {} voxels of it above the cart "
      "(region of interest, no background subtraction); measure exactly as in the paper "
      "(Score = exp(ln 0.95 · Dist⁴)).\n\n",
      r.box_size_m.x(), r.box_size_m.y(), r.box_size_m.z(), 100 * r.voxel_size_m, stats.size(),
      stats.size() >= 2 ? 100 * (stats[1].x_m - stats[0].x_m) : 0.0, stats.empty() ? 0 : std::max_element(stats.begin(), stats.end(), [](const auto& a, const auto& b) {
                                             return a.samples < b.samples;
                                           })->samples,
      100 * o.speed_m_s, o.seed, o.quick ? ", quick mode" : "", 3);
  md += "| position (m) | shell observed | static FP % | static FN % | moving FP % | moving FN % | ray-cast static "
        "FP % | ray-cast static FN % |\n";
  md += "|---|---|---|---|---|---|---|---|\n";
  RunningStats in_view_fp, in_view_fn;
  double in_view_fp_max = 0, in_view_fn_max = 0;
  int in_view = 0;
  for (size_t i = 0; i < stats.size(); ++i) {
    const auto& p = stats[i];
    if (p.samples == 0 && mfp[i].count() == 0) continue;
    md += fmt::format("| {:.2f} | {} % | {} ± {} | {} ± {} | {} | {} | {} | {} |\n", p.x_m, percent(p.visible),
                      percent(p.fp_mean), percent(p.fp_std), percent(p.fn_mean), percent(p.fn_std),
                      percent(mfp[i].mean()), percent(mfn[i].mean()), percent(p.raycast_fp_mean),
                      percent(p.raycast_fn_mean));
    if (p.visible >= kFullyInView) {
      ++in_view;
      in_view_fp.add(p.fp_mean);
      in_view_fn.add(p.fn_mean);
      in_view_fp_max = std::max(in_view_fp_max, p.fp_mean);
      in_view_fn_max = std::max(in_view_fn_max, p.fn_mean);
    }
  }
  std::array<int64_t, 5> d2{};
  for (const auto& p : stats)
    if (p.visible >= kFullyInView)
      for (size_t b = 0; b < d2.size(); ++b) d2[b] += p.sensor_by_dist2[b];
  const double d2_total = std::max<double>(1.0, double(d2[0] + d2[1] + d2[2] + d2[3] + d2[4]));
  RunningStats mv_fp, mv_fn;
  for (const auto& s : r.samples)
    if (s.moving) {
      mv_fp.add(s.rates.false_positive);
      mv_fn.add(s.rates.false_negative);
    }
  md += "\n## Against the paper\n\n";
  md += fmt::format(
      "- Static, box fully in view (≥ {:.0f} % of its shell observed; {} of {} positions): FP {}–{} %, FN {}–{} % "
      "(paper: 5–10 % once fully in view).\n",
      100 * kFullyInView, in_view, stats.size(), percent(in_view_fp.min()), percent(in_view_fp_max),
      percent(in_view_fn.min()), percent(in_view_fn_max));
  if (mv_fp.count() > 0)
    md += fmt::format(
        "- Moving at {:.0f} cm/s ({} cycles): FP {} ± {} % (range {}–{} %), FN {} ± {} % (range {}–{} %) (paper: FP "
        "5–15 %, FN 5–10 %).\n",
        100 * o.speed_m_s, mv_fp.count(), percent(mv_fp.mean()), percent(mv_fp.stddev()), percent(mv_fp.min()),
        percent(mv_fp.max()), percent(mv_fn.mean()), percent(mv_fn.stddev()), percent(mv_fn.min()),
        percent(mv_fn.max()));
  md += fmt::format(
      "- Where the static false positives sit (fully in view, projective): sensor voxels at distance 0: {} %, 1: {} %, "
      "√2: {} %, √3: {} %, ≥ 2 voxels: {} % (scores 1, 0.95, 0.81, 0.63, ≤ 0.44).\n",
      percent(d2[0] / d2_total), percent(d2[1] / d2_total), percent(d2[2] / d2_total), percent(d2[3] / d2_total),
      percent(d2[4] / d2_total));
  if (!stats.empty() && stats[0].samples > 0)
    md += fmt::format("- Start of the track (one side hidden in the paper): static FP {} %, FN {} %, shell observed {} %.\n",
                      percent(stats[0].fp_mean), percent(stats[0].fn_mean), percent(stats[0].visible));
  md += "\nFiles: fusion_samples.csv, fusion_positions.csv, fig11a_false_positive.png, fig11b_false_negative.png.\n";
  write_text_file(dir / "summary.md", md);
  return md;
}

}  // namespace cellguard::eval
