// Outputs of `cellguard eval sensors`: CSV files, Fig. 8-style charts, Fig. 9-style
// overlays and the markdown summary comparing with the paper's findings.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "eval/sensor_eval.hpp"
#include "io/image_write.hpp"
#include "io/plot.hpp"

namespace cellguard::eval {

namespace {

const char* kRegionNames[3] = {"perimeter", "interior", "all"};

std::string orientation(const SensorCase& c) { return c.facing ? "facing" : "perpendicular"; }

std::string sensor_label(Modality m) { return m == Modality::range ? "range (SR4000-like)" : "stereo (G3-like)"; }

template <class T>
std::vector<T> unique_in_order(const std::vector<SensorCase>& cases, T SensorCase::*field) {
  std::vector<T> out;
  for (const auto& c : cases)
    if (std::find(out.begin(), out.end(), c.*field) == out.end()) out.push_back(c.*field);
  return out;
}

// Grouped bars: one group per category, one bar per (sensor, region), +- one std.
void write_fig8(const SensorEvalResult& r, const std::filesystem::path& png, CsvFile& csv, const std::string& title,
                const std::vector<std::string>& categories, auto&& in_category) {
  std::vector<io::BarSeries> series;
  const Rgb8 colors[2][3] = {{{158, 202, 225}, {66, 146, 198}, {8, 69, 148}},
                             {{253, 174, 107}, {241, 105, 19}, {166, 54, 3}}};
  for (Modality m : {Modality::range, Modality::stereo})
    for (int region = 0; region < 3; ++region) {
      io::BarSeries s;
      s.label = fmt::format("{} {}", m == Modality::range ? "range" : "stereo", kRegionNames[region]);
      s.color = colors[m == Modality::range ? 0 : 1][region];
      for (size_t k = 0; k < categories.size(); ++k) {
        const RunningStats st =
            r.share(region, [&](const SensorCase& c) { return c.modality == m && in_category(c, k); });
        s.values.push_back(100.0 * st.mean());
        s.err.push_back(100.0 * st.stddev());
        csv.row(fmt::format("{},{},{},{:.5f},{:.5f},{}", categories[k], to_string(m), kRegionNames[region], st.mean(),
                            st.stddev(), st.count()));
      }
      series.push_back(std::move(s));
    }
  double top = 1.0;
  for (const auto& s : series)
    for (size_t k = 0; k < s.values.size(); ++k)
      if (std::isfinite(s.values[k])) top = std::max(top, s.values[k] + s.err[k]);
  io::BarChartSpec spec;
  spec.title = title;
  spec.y_label = "missed pixels (%)";
  spec.categories = categories;
  spec.y_min = 0.0;
  spec.y_max = top * 1.55;  // room for the legend above the bars
  spec.width_px = 900;
  spec.height_px = 480;
  io::write_bar_chart(png, spec, series);
}

std::string share_pm(const RunningStats& s) { return fmt::format("{} ± {}", percent(s.mean()), percent(s.stddev())); }

}  // namespace

std::string write_sensor_eval(const SensorEvalResult& r, const SensorEvalOptions& o, const std::filesystem::path& dir) {
  make_output_dir(dir);
  const auto clothing = unique_in_order(r.cases, &SensorCase::clothing);
  const auto actions = unique_in_order(r.cases, &SensorCase::action);
  {
    CsvFile cases(dir / "sensor_cases.csv",
                  "modality,clothing,action,orientation,frames,perimeter_mean,perimeter_std,interior_mean,"
                  "interior_std,all_mean,all_std,wrong_share_mean,person_px_mean");
    for (size_t i = 0; i < r.cases.size(); ++i) {
      const SensorCase& c = r.cases[i];
      RunningStats reg[3], wrong, px;
      for (const auto& f : r.frames) {
        if (f.case_index != int(i)) continue;
        reg[0].add(f.pixels.share_perimeter());
        reg[1].add(f.pixels.share_interior());
        reg[2].add(f.pixels.share_all());
        wrong.add(f.pixels.person ? double(f.pixels.wrong) / double(f.pixels.person) : 0.0);
        px.add(double(f.pixels.person));
      }
      cases.row(fmt::format("{},{},{},{},{},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f},{:.1f}",
                            to_string(c.modality), c.clothing, to_string(c.action), orientation(c), reg[2].count(),
                            reg[0].mean(), reg[0].stddev(), reg[1].mean(), reg[1].stddev(), reg[2].mean(),
                            reg[2].stddev(), wrong.mean(), px.mean()));
    }
    CsvFile frames(dir / "sensor_frames.csv",
                   "modality,clothing,action,orientation,repetition,time_s,person_px,perimeter_px,interior_px,missed,"
                   "missed_perimeter,missed_interior,wrong,holes");
    for (const auto& f : r.frames) {
      const SensorCase& c = r.cases[size_t(f.case_index)];
      const MissedPixels& p = f.pixels;
      frames.row(fmt::format("{},{},{},{},{},{:.4f},{},{},{},{},{},{},{},{}", to_string(c.modality), c.clothing,
                             to_string(c.action), orientation(c), f.repetition, f.time_s, p.person, p.perimeter,
                             p.interior, p.missed, p.missed_perimeter, p.missed_interior, p.wrong, p.holes.size()));
    }
  }
  {
    CsvFile a(dir / "fig8a_by_clothing.csv", "clothing,modality,region,mean,std,frames");
    write_fig8(r, dir / "fig8a_by_clothing.png", a, "Missed pixels by clothing (all actions)", clothing,
               [&](const SensorCase& c, size_t k) { return c.clothing == clothing[k]; });
    std::vector<std::string> action_names;
    for (auto act : actions) action_names.emplace_back(to_string(act));
    CsvFile b(dir / "fig8b_by_action.csv", "action,modality,region,mean,std,frames");
    write_fig8(r, dir / "fig8b_by_action.png", b, "Missed pixels by action (all clothing)", action_names,
               [&](const SensorCase& c, size_t k) { return c.action == actions[k]; });
  }
  const HoleStats holes[2] = {r.holes(Modality::range), r.holes(Modality::stereo)};
  {
    CsvFile h(dir / "sensor_holes.csv",
              "modality,holes,missed_pixels,touching_perimeter,beyond_5px,beyond_15px,over_third_body,bin_1,bin_2_3,"
              "bin_4_10,bin_11_30,bin_31_100,bin_101_300,bin_over_300");
    std::vector<io::BarSeries> series;
    for (int m = 0; m < 2; ++m) {
      const HoleStats& s = holes[m];
      std::string bins;
      for (int64_t b : s.size_bins) bins += fmt::format(",{}", b);
      h.row(fmt::format("{},{},{},{},{},{},{}{}", m == 0 ? "range" : "stereo", s.holes, s.missed_pixels, s.touching,
                        s.beyond_5px, s.beyond_15px, s.over_third_body, bins));
      io::BarSeries bs;
      bs.label = m == 0 ? "range" : "stereo";
      bs.color = m == 0 ? Rgb8{33, 113, 181} : Rgb8{230, 85, 13};
      for (int64_t b : s.size_bins) bs.values.push_back(s.holes ? 100.0 * double(b) / double(s.holes) : 0.0);
      series.push_back(std::move(bs));
    }
    io::BarChartSpec spec;
    spec.title = "Hole sizes (share of holes)";
    spec.x_label = "hole size (pixels)";
    spec.y_label = "holes (%)";
    spec.categories = HoleStats::bin_names();
    spec.y_min = 0.0;
    io::write_bar_chart(dir / "hole_sizes.png", spec, series);
  }
  for (const auto& ov : r.overlays) io::write_png(dir / (ov.name + ".png"), ov.image);

  // --- summary ---
  const auto by = [&](Modality m, int region, auto&& f) {
    return r.share(region, [&](const SensorCase& c) { return c.modality == m && f(c); });
  };
  const auto any = [](const SensorCase&) { return true; };
  std::string md = "# eval sensors — missed pixels by sensor, clothing and action (paper §IV-A, Fig. 8)\n\n";
  md += fmt::format(
      "Bench: each sensor type of the paper testbed at 1.2 m height, person {:.1f} m away, ground-truth labels "
      "from the simulator. {} frames per case ({} cases, {} frames); seed {}{}.\n\n",
      r.distance_m, r.repetitions, r.cases.size(), r.frames.size(), o.seed, o.quick ? ", quick mode" : "");
  md += "## By clothing (all actions), missed share of person pixels, mean ± std over frames\n\n";
  md += "| clothing | range perimeter | range interior | range all | stereo perimeter | stereo interior | stereo all |\n";
  md += "|---|---|---|---|---|---|---|\n";
  for (const auto& cl : clothing) {
    md += "| " + cl;
    for (Modality m : {Modality::range, Modality::stereo})
      for (int reg = 0; reg < 3; ++reg)
        md += " | " + share_pm(by(m, reg, [&](const SensorCase& c) { return c.clothing == cl; }));
    md += " |\n";
  }
  md += "\n## By action (all clothing)\n\n";
  md += "| action | range perimeter | range interior | range all | stereo perimeter | stereo interior | stereo all |\n";
  md += "|---|---|---|---|---|---|---|\n";
  for (auto act : actions) {
    md += fmt::format("| {}", to_string(act));
    for (Modality m : {Modality::range, Modality::stereo})
      for (int reg = 0; reg < 3; ++reg)
        md += " | " + share_pm(by(m, reg, [&](const SensorCase& c) { return c.action == act; }));
    md += " |\n";
  }
  md += "\n## Holes (8-connected clusters of missed person pixels)\n\n";
  md += "| | holes | touching the perimeter | > 5 px from it | > 15 px from it | 1-3 px | > 1/3 of the body |\n";
  md += "|---|---|---|---|---|---|---|\n";
  for (int m = 0; m < 2; ++m) {
    const HoleStats& s = holes[m];
    const double n = std::max<double>(1.0, double(s.holes));
    md += fmt::format("| {} | {} | {} % | {} % | {} % | {} % | {} % |\n", sensor_label(m ? Modality::stereo : Modality::range),
                      s.holes, percent(s.touching / n), percent(s.beyond_5px / n), percent(s.beyond_15px / n),
                      percent((s.size_bins[0] + s.size_bins[1]) / n), percent(s.over_third_body / n, 2));
  }
  md += "| paper, range | | > 90 % | 0 % | 0 % | most | ~0.5 % |\n";
  md += "| paper, stereo | | ~70 % | 8 % | 2.5 % | most | ~0.5 % |\n";

  // The paper's findings, checked against these numbers.
  md += "\n## Against the paper's findings\n\n";
  const auto clothing_all = [&](Modality m, const std::string& cl) {
    return by(m, 2, [&](const SensorCase& c) { return c.clothing == cl; }).mean();
  };
  if (!clothing.empty()) {
    double rmin = 1, rmax = 0, smin = 1, smax = 0;
    for (const auto& cl : clothing) {
      rmin = std::min(rmin, clothing_all(Modality::range, cl)), rmax = std::max(rmax, clothing_all(Modality::range, cl));
      smin = std::min(smin, clothing_all(Modality::stereo, cl)), smax = std::max(smax, clothing_all(Modality::stereo, cl));
    }
    md += fmt::format(
        "- *Range camera fairly insensitive to clothing*: its all-pixel share spans {}–{} % across clothing "
        "(spread {} points; its frame-to-frame std is {} points).\n",
        percent(rmin), percent(rmax), percent(rmax - rmin), percent(by(Modality::range, 2, any).stddev()));
    md += fmt::format("- *Stereo extremely sensitive to clothing*: its share spans {}–{} % (spread {} points).\n",
                      percent(smin), percent(smax), percent(smax - smin));
    const std::string& camo = clothing.front();
    const std::string& black = clothing.back();
    md += fmt::format(
        "- *Camouflage: stereo better than range; black: stereo much worse*: {}: stereo {} % vs range {} %; {}: "
        "stereo {} % vs range {} %.\n",
        camo, percent(clothing_all(Modality::stereo, camo)), percent(clothing_all(Modality::range, camo)), black,
        percent(clothing_all(Modality::stereo, black)), percent(clothing_all(Modality::range, black)));
    md += fmt::format("- *Perimeter similar for both sensors*: perimeter share range {} vs stereo {}.\n",
                      share_pm(by(Modality::range, 0, any)), share_pm(by(Modality::stereo, 0, any)));
  }
  const auto in = [](sim::Action a, std::initializer_list<sim::Action> l) {
    return std::find(l.begin(), l.end(), a) != l.end();
  };
  using A = sim::Action;
  const auto slow = [&](const SensorCase& c) { return in(c.action, {A::bend, A::crouch, A::reach, A::lie_down}); };
  const auto fast = [&](const SensorCase& c) { return in(c.action, {A::jumping_jacks, A::run, A::walk}); };
  md += fmt::format(
      "- *Range camera: slow motions better than fast ones, running worst*: range slow (bend, crouch, reach, lie) {} "
      "vs fast (jump, run, walk) {}; run alone {}.\n",
      share_pm(by(Modality::range, 2, slow)), share_pm(by(Modality::range, 2, fast)),
      share_pm(by(Modality::range, 2, [](const SensorCase& c) { return c.action == A::run; })));
  md += fmt::format("- *Stereo: actions similar (short exposure)*: stereo slow {} vs fast {}.\n",
                    share_pm(by(Modality::stereo, 2, slow)), share_pm(by(Modality::stereo, 2, fast)));
  md += fmt::format(
      "- *Holes touching the perimeter*: range {} % (paper > 90 %), stereo {} % (paper ~70 %).\n",
      percent(double(holes[0].touching) / std::max<double>(1.0, double(holes[0].holes))),
      percent(double(holes[1].touching) / std::max<double>(1.0, double(holes[1].holes))));
  md += "\nFiles: sensor_cases.csv, sensor_frames.csv, sensor_holes.csv, fig8a_by_clothing.csv/.png, "
        "fig8b_by_action.csv/.png, hole_sizes.png, fig9_*.png (missed person pixels in red).\n";
  write_text_file(dir / "summary.md", md);
  return md;
}

}  // namespace cellguard::eval
