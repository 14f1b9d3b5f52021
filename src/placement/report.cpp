#include "placement/report.hpp"

#include <fmt/format.h>

#include <fstream>

#include "core/config_error.hpp"

namespace cellguard::placement {

PlacementReport make_report(std::string name, const SceneAtSample& scene_at, const StaticAnalysis& statics,
                            std::span<const SensorView> sensors, std::span<const RobotSample> samples,
                            std::vector<double> sample_times_s, const EvaluateOptions& options) {
  PlacementReport r;
  r.name = std::move(name);
  r.sensors.assign(sensors.begin(), sensors.end());
  r.sample_times_s = std::move(sample_times_s);
  r.observations = evaluate_layout(scene_at, statics, sensors, samples, options);
  r.stats = coverage_stats(r.observations);
  r.faults = single_fault_view(r.observations, r.stats);
  min_count_grid(r.observations, r.min_count);
  return r;
}

namespace {

std::string pct(double share) { return fmt::format("{:.1f} %", 100.0 * share); }

}  // namespace

std::string summary_markdown(const PlacementReport& r) {
  const CoverageStats& s = r.stats;
  const GridGeometry& g = r.observations.grid();
  std::string out = fmt::format("## Sensor placement: {}\n\n", r.name);
  out += fmt::format("{} sensors, grid {} x {} x {} voxels of {:.3f} m, {} robot pose sample(s)\n\n", r.sensors.size(),
                     g.nx(), g.ny(), g.nz(), g.voxel_size_m(), r.observations.poses.size());
  out += "| metric | value |\n|---|---|\n";
  out += fmt::format("| monitored volume | {:.2f} m³ |\n", s.monitored_m3);
  out += fmt::format("| free volume (not static scene, not robot at every sample) | {:.2f} m³ |\n", s.domain_m3);
  for (int k = 1; k <= kMaxRedundancy; ++k)
    out += fmt::format("| seen by ≥ {} sensor{} (worst over samples) | {} |\n", k, k > 1 ? "s" : "", pct(s.share_ge[k]));
  out += fmt::format("| unobserved | {:.3f} m³ |\n", s.unobserved_m3);
  out += fmt::format("| unobserved and accessible | {:.3f} m³ |\n", s.unobserved_accessible_m3);
  out += fmt::format("| warning zones (mean over samples) | {:.3f} m³ |\n", s.warning_m3_mean);
  for (int k = 1; k <= kMaxRedundancy; ++k)
    out += fmt::format("| warning zones seen by ≥ {} | {} |\n", k, pct(s.warning_share_ge[k]));
  out += fmt::format("| warning zones unobserved and accessible (mean / worst sample) | {:.4f} / {:.4f} m³ |\n",
                     s.warning_unobserved_accessible_m3_mean, s.warning_unobserved_accessible_m3_max);
  if (s.person_possible_m3 >= 0) {
    out += fmt::format("| possibly a person (unobserved accessible, within reach of a possible foot; any sample) | "
                       "{:.3f} m³ |\n", s.person_possible_m3);
    out += fmt::format("| warning zones possibly a person (mean / worst sample) | {:.4f} / {:.4f} m³ |\n",
                       s.warning_person_possible_m3_mean, s.warning_person_possible_m3_max);
  }
  const auto sample_time = [&](int k) {
    return k >= 0 && size_t(k) < r.sample_times_s.size() ? r.sample_times_s[size_t(k)] : 0.0;
  };
  // The rows of one halt check; label prefixes them ("" for the static view).
  const auto halt_rows = [&](const HaltStats& h, const std::string& label) {
    out += fmt::format("| {}samples at which possibly a person comes within the safety radius ({:.2f} m) of a danger "
                       "zone: the robot halts in the empty cell | {} of {} |\n",
                       label, r.observations.safety_radius_m, h.samples, r.observations.poses.size());
    if (h.sample >= 0)
      out += fmt::format("| {}closest possibly-a-person voxel to a danger zone | {:.2f} m: ({:.2f}, {:.2f}, {:.2f}) to "
                         "({:.2f}, {:.2f}, {:.2f}) at t = {:.2f} s |\n",
                         label, h.separation_m, h.person_m.x(), h.person_m.y(), h.person_m.z(), h.danger_m.x(),
                         h.danger_m.y(), h.danger_m.z(), sample_time(h.sample));
  };
  if (s.halt.samples >= 0) halt_rows(s.halt, "");
  if (s.face_sample >= 0)
    out += fmt::format("| nearest access face to a danger zone (someone may stand just outside it; below the safety "
                       "radius the robot halts whatever the sensors see) | {:.2f} m: {} at t = {:.2f} s{} |\n",
                       s.face_separation_m, to_string(s.face_nearest), sample_time(s.face_sample),
                       s.face_separation_m < r.observations.safety_radius_m ? " (below the safety radius)" : "");
  if (s.empty_start.samples >= 0) {
    out += fmt::format("| from an empty start (the runtime after learning: possibly-a-person space enters through the "
                       "access faces, through unobserved space only): possibly a person | {:.3f} m³ |\n",
                       s.empty_start_person_m3);
    halt_rows(s.empty_start, "from an empty start: ");
  }
  out += fmt::format("| worst height (most unobserved accessible volume) | {:.3f} m |\n\n", worst_height_m(r));
  out += "Single-fault view (the layout with one sensor failed):\n\n";
  out += "| failed sensor | seen by ≥ 1 | ≥ 2 | unobserved accessible | warning ≥ 1 | warning ≥ 2 | seen only by it |\n";
  out += "|---|---|---|---|---|---|---|\n";
  for (const SensorContribution& c : r.faults)
    out += fmt::format("| {} | {} | {} | {:.3f} m³ | {} | {} | {:.3f} m³ |\n", r.sensors[size_t(c.sensor)].id,
                       pct(c.without.share_ge[1]), pct(c.without.share_ge[2]), c.without.unobserved_accessible_m3,
                       pct(c.without.warning_share_ge[1]), pct(c.without.warning_share_ge[2]), c.exclusive_m3);
  return out;
}

namespace {

void stats_rows(std::ostream& os, const std::string& prefix, const CoverageStats& s) {
  os << prefix << "domain_m3," << s.domain_m3 << "\n";
  for (int k = 1; k <= kMaxRedundancy; ++k) os << prefix << "share_ge" << k << "," << s.share_ge[k] << "\n";
  os << prefix << "unobserved_m3," << s.unobserved_m3 << "\n";
  os << prefix << "unobserved_accessible_m3," << s.unobserved_accessible_m3 << "\n";
  os << prefix << "warning_m3_mean," << s.warning_m3_mean << "\n";
  for (int k = 1; k <= kMaxRedundancy; ++k)
    os << prefix << "warning_share_ge" << k << "," << s.warning_share_ge[k] << "\n";
  os << prefix << "warning_unobserved_accessible_m3_mean," << s.warning_unobserved_accessible_m3_mean << "\n";
  os << prefix << "warning_unobserved_accessible_m3_max," << s.warning_unobserved_accessible_m3_max << "\n";
  if (s.person_possible_m3 >= 0) {
    os << prefix << "person_possible_m3," << s.person_possible_m3 << "\n";
    os << prefix << "warning_person_possible_m3_mean," << s.warning_person_possible_m3_mean << "\n";
    os << prefix << "warning_person_possible_m3_max," << s.warning_person_possible_m3_max << "\n";
  }
  if (s.halt.samples >= 0) {
    os << prefix << "halt_samples," << s.halt.samples << "\n";
    os << prefix << "halt_separation_m," << s.halt.separation_m << "\n";
  }
  if (s.face_sample >= 0) os << prefix << "access_face_separation_m," << s.face_separation_m << "\n";
  if (s.empty_start.samples >= 0) {
    os << prefix << "empty_start_person_possible_m3," << s.empty_start_person_m3 << "\n";
    os << prefix << "empty_start_halt_samples," << s.empty_start.samples << "\n";
    os << prefix << "empty_start_halt_separation_m," << s.empty_start.separation_m << "\n";
  }
}

}  // namespace

void write_stats_csv(const std::filesystem::path& file, const PlacementReport& r) {
  std::ofstream os(file);
  if (!os) throw ConfigError(fmt::format("{}: cannot write the statistics CSV", file.string()));
  os << "sensor,metric,value\n";
  os << "all,monitored_m3," << r.stats.monitored_m3 << "\n";
  os << "all,voxel_m3," << r.stats.voxel_m3 << "\n";
  stats_rows(os, "all,", r.stats);
  os << "all,worst_height_m," << worst_height_m(r) << "\n";
  for (const SensorContribution& c : r.faults) {
    const std::string prefix = "without_" + r.sensors[size_t(c.sensor)].id + ",";
    stats_rows(os, prefix, c.without);
    os << prefix << "exclusive_m3," << c.exclusive_m3 << "\n";
  }
  if (!os) throw ConfigError(fmt::format("{}: writing the statistics CSV failed", file.string()));
}

double worst_height_m(const PlacementReport& r) {
  const LayoutObservations& o = r.observations;
  const GridGeometry& g = o.grid();
  int best_z = 0;
  int64_t best = -1;
  for (int z = 0; z < g.nz(); ++z) {
    int64_t n = 0;
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x)
        n += r.min_count.at(x, y, z) == 0 && o.accessible.test(x, y, z) && !o.static_occupied.test(x, y, z);
    if (n > best) {
      best = n;
      best_z = z;
    }
  }
  return g.center_of({0, 0, best_z}).z();
}

}  // namespace cellguard::placement
