// Outputs of `cellguard eval zones`: CSV, a bar chart of escapes and the markdown summary.
#include <fmt/format.h>

#include "eval/output.hpp"
#include "eval/zones_eval.hpp"
#include "io/plot.hpp"

namespace cellguard::eval {

std::string write_zones_eval(const ZonesEvalResult& r, const ZonesEvalOptions& o, const std::filesystem::path& dir) {
  make_output_dir(dir);
  {
    CsvFile csv(dir / "danger_zone.csv", "robot,states,cases,checks,escaped_voxels,escaping_cases,coverage,seconds");
    for (const auto& d : r.danger)
      csv.row(fmt::format("{},{},{},{},{},{},{:.4f},{:.2f}", d.robot, d.states, d.cases, d.checks, d.escaped_voxels,
                          d.escaping_cases, d.coverage, d.seconds));
    CsvFile s(dir / "safety_zone.csv", "kind,cases,checks,escapes,escaping_cases,max_escape_m,seconds");
    std::vector<SafetyZoneRow> rows = r.safety;
    rows.insert(rows.end(), r.human_by_action.begin(), r.human_by_action.end());
    for (const auto& z : rows)
      s.row(fmt::format("{},{},{},{},{},{:.4f},{:.2f}", z.kind, z.cases, z.checks, z.escapes, z.escaping_cases,
                        z.max_escape_m, z.seconds));
  }
  {
    io::BarSeries cases, esc;
    cases.label = "cases (thousands)";
    cases.color = {49, 130, 189};
    esc.label = "escaping cases";
    esc.color = {222, 45, 38};
    io::BarChartSpec spec;
    spec.title = "Containment property runs";
    spec.y_label = "count";
    spec.y_min = 0.0;
    spec.show_values = true;
    for (const auto& d : r.danger) {
      spec.categories.push_back(d.robot);
      cases.values.push_back(double(d.cases) / 1000.0);
      esc.values.push_back(double(d.escaping_cases));
    }
    for (const auto& z : r.safety) {
      spec.categories.push_back("safety " + z.kind);
      cases.values.push_back(double(z.cases) / 1000.0);
      esc.values.push_back(double(z.escaping_cases));
    }
    const std::vector<io::BarSeries> series = {cases, esc};
    io::write_bar_chart(dir / "zones.png", spec, series);
  }
  std::string md = "# eval zones — containment properties, long run\n\n";
  md += fmt::format(
      "Danger horizon Δt = {:.2f} s, voxel {:.0f} cm, people.max_speed_m_s = {:.1f}, safety radius {:.3f} m; seed "
      "{}{}.\n\n",
      r.horizon_s, 100 * r.voxel_size_m, r.max_speed_m_s, r.safety_radius_m, o.seed, o.quick ? ", quick mode" : "");
  md += "## Danger zone: posed occupancy within the swept zone (robot/zone_property.hpp)\n\n";
  md += fmt::format(
      "Random admissible states × acceleration profiles (bang-bang, extremal, piecewise constant; |q̈| ≤ 6 rad/s² "
      "assumed for every joint), {} profiles per state, {} time samples over Δt; CPU seconds summed over the "
      "parallel chunks.\n\n",
      o.profiles_per_state, o.time_samples);
  md += "| robot | states | cases | posed grids checked | escaped voxels | escaping cases | zone covered by samples | "
        "CPU time (s) |\n";
  md += "|---|---|---|---|---|---|---|---|\n";
  int64_t total_escapes = 0;
  for (const auto& d : r.danger) {
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} % | {:.1f} |\n", d.robot, d.states, d.cases, d.checks,
                      d.escaped_voxels, d.escaping_cases, percent(d.coverage), d.seconds);
    total_escapes += d.escaped_voxels;
  }
  md += "\n## Safety zone (paper §III-F)\n\n";
  md += "| property | cases | checks | escapes | escaping cases | farthest escape beyond the radius | time (s) |\n";
  md += "|---|---|---|---|---|---|---|\n";
  std::vector<SafetyZoneRow> rows = r.safety;
  rows.insert(rows.end(), r.human_by_action.begin(), r.human_by_action.end());
  for (const auto& z : rows)
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", z.kind, z.cases, z.checks, z.escapes, z.escaping_cases,
                      z.kind.starts_with("human") ? fmt::format("{:.3f} m", z.max_escape_m) : "—",
                      z.seconds > 0 ? fmt::format("{:.1f}", z.seconds) : "");
  md += "\npoints: random voxel bodies, points anywhere in their voxel cubes moved along random paths of length up "
        "to v·Δt, plus the collision check reporting a one-voxel danger zone at the end point. human: the "
        "articulated human model in random actions and facings, walking/running at up to v; its voxelization at "
        "t + kΔt/8 against the safety zone of its voxelization at t.\n";
  md += fmt::format("\nDanger-zone escapes in total: {}.\n", total_escapes);
  write_text_file(dir / "summary.md", md);
  return md;
}

}  // namespace cellguard::eval
