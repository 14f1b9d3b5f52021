// Outputs of `cellguard eval detection`: one CSV row per trial, per-group aggregates, plots
// (detection delay histogram, separation at halt against speed) and the markdown summary.
#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "eval/detection_eval.hpp"
#include "eval/output.hpp"
#include "eval/trial_scene.hpp"
#include "io/plot.hpp"

namespace cellguard::eval {

namespace {

struct Group {
  std::string name;
  int trials = 0, violating = 0, missed_trials = 0, late_trials = 0, false_halt_trials = 0, collision_trials = 0;
  int64_t missed = 0, late = 0, collisions = 0, true_violations = 0;
  int max_delay = -1, never_moved = 0, halted_before = 0;
  int64_t present = 0, uncovered = 0, uncovered_inside = 0;
  int uncovered_inside_trials = 0;
  int max_uncovered_after_entry = -1;  // cycles from entering the volume to the last uncovered cycle
  RunningStats seen_delay;
  double false_halt_s = 0, duration_s = 0;
  RunningStats delay, separation;
};

std::string speed_name(int c, double design) {
  return c == 0 ? fmt::format("<= {:.1f} m/s", design) : fmt::format("{:.1f}-2.0 m/s", design);
}

std::string group_key(const TrialSpec& s, double design) {
  return fmt::format("{}, {}, {}", to_string(s.object), speed_name(s.speed_class, design),
                     s.occluded ? "occluded" : "open");
}

void add(Group& g, const TrialResult& t) {
  const auto& x = t.totals;
  ++g.trials;
  g.violating += x.true_violations > 0;
  g.never_moved += t.moving_s <= 0;
  g.halted_before += t.halted_before_violation;
  g.present += t.present_cycles;
  g.uncovered += t.uncovered_cycles;
  g.uncovered_inside += t.uncovered_inside_cycles;
  g.uncovered_inside_trials += t.uncovered_inside_cycles > 0;
  if (t.first_seen_cycle >= 0 && t.first_present_cycle >= 0) g.seen_delay.add(t.first_seen_cycle - t.first_present_cycle);
  if (t.last_uncovered_cycle >= 0 && t.first_present_cycle >= 0)
    g.max_uncovered_after_entry = std::max(g.max_uncovered_after_entry, t.last_uncovered_cycle - t.first_present_cycle);
  g.missed += x.missed_violations;
  g.missed_trials += x.missed_violations > 0;
  g.late += x.late_halts;
  g.late_trials += x.late_halts > 0;
  g.collisions += x.collisions;
  g.collision_trials += x.collisions > 0;
  g.true_violations += x.true_violations;
  g.false_halt_s += x.halted_without_true_violation_s;
  g.false_halt_trials += x.halted_without_true_violation_s > 0;
  g.duration_s += t.spec.duration_s;
  g.max_delay = std::max(g.max_delay, x.max_halt_delay_cycles);
  if (t.detection_delay_cycles >= 0) g.delay.add(t.detection_delay_cycles);
  if (t.first_halt_cycle >= 0 && t.true_separation_at_halt_m >= 0) g.separation.add(t.true_separation_at_halt_m);
}

std::string perception_row(const Group& g) {
  return fmt::format("| {} | {} | {} | {} % | {} | {} ({} trials) | {} |\n", g.name, g.trials, g.present,
                     percent(g.present ? double(g.uncovered) / double(g.present) : 0.0),
                     g.max_uncovered_after_entry < 0 ? "—" : fmt::format("{}", g.max_uncovered_after_entry),
                     g.uncovered_inside,
                     g.uncovered_inside_trials,
                     g.seen_delay.count() ? fmt::format("{:.1f} (max {:.0f})", g.seen_delay.mean(), g.seen_delay.max())
                                          : "—");
}

std::string group_row(const Group& g) {
  return fmt::format("| {} | {} | {} | {} | {} | {} ({} trials) | {} | {} | {} | {:.2f} s ({} trials) | {} | {} |\n",
                     g.name, g.trials, g.never_moved, g.violating, g.halted_before, g.missed, g.missed_trials, g.late,
                     g.max_delay < 0 ? 0 : g.max_delay,
                     g.collisions, g.false_halt_s, g.false_halt_trials,
                     g.delay.count() ? fmt::format("{:.2f} (max {:.0f})", g.delay.mean(), g.delay.max()) : "—",
                     g.separation.count() ? fmt::format("{:.2f} m (min {:.2f})", g.separation.mean(), g.separation.min())
                                          : "—");
}

}  // namespace

std::string write_detection_eval(const DetectionEvalResult& r, const DetectionEvalOptions& o,
                                 const std::filesystem::path& dir) {
  make_output_dir(dir);
  {
    CsvFile csv(dir / "trials.csv",
                "index,seed,object,detail,layout,speed_class,speed_m_s,approach_deg,start_x,start_y,stop_x,stop_y,"
                "height_m,robot_phase_s,duration_s,cycles,true_violations,missed_violations,late_halts,"
                "max_halt_delay_cycles,collisions,halts,halted_without_true_violation_s,first_violation_cycle,"
                "first_halt_cycle,detection_delay_cycles,true_separation_at_halt_m,measured_separation_at_halt_m,"
                "moving_s,halted_before_violation,present_cycles,first_present_cycle,first_seen_cycle,uncovered_cycles,"
                "uncovered_inside_cycles,last_uncovered_cycle,recording");
    for (const auto& t : r.trials) {
      const auto& s = t.spec;
      const auto& x = t.totals;
      csv.row(fmt::format("{},{},{},{},{},{},{:.3f},{:.1f},{:.3f},{:.3f},{:.3f},{:.3f},{:.2f},{:.2f},{:.2f},{},{},{},{},"
                          "{},{},{},{:.2f},{},{},{},{:.3f},{:.3f},{:.2f},{},{},{},{},{},{},{}",
                          s.index, s.seed, to_string(s.object), s.detail, s.occluded ? "occluded" : "open",
                          s.speed_class, s.speed_m_s, s.approach_deg, s.start_m.x(), s.start_m.y(), s.stop_m.x(),
                          s.stop_m.y(), s.height_m, s.robot_phase_s, s.duration_s, t.cycles, x.true_violations,
                          x.missed_violations, x.late_halts, x.max_halt_delay_cycles, x.collisions, x.halts,
                          x.halted_without_true_violation_s, t.first_violation_cycle, t.first_halt_cycle,
                          t.detection_delay_cycles, t.true_separation_at_halt_m, t.measured_separation_at_halt_m, t.moving_s,
                          int(t.halted_before_violation), t.present_cycles, t.first_present_cycle, t.first_seen_cycle,
                          t.uncovered_cycles, t.uncovered_inside_cycles, t.last_uncovered_cycle, t.recording.string()));
    }
  }
  std::map<std::string, Group> groups;
  Group design, above, all;
  design.name = fmt::format("all, <= {:.1f} m/s", r.design_speed_m_s);
  above.name = fmt::format("all, {:.1f}-2.0 m/s", r.design_speed_m_s);
  all.name = "all trials";
  for (const auto& t : r.trials) {
    Group& g = groups[group_key(t.spec, r.design_speed_m_s)];
    g.name = group_key(t.spec, r.design_speed_m_s);
    add(g, t);
    add(t.spec.speed_class == 0 ? design : above, t);
    add(all, t);
  }
  {
    CsvFile csv(dir / "groups.csv",
                "group,trials,violating_trials,missed_violations,missed_trials,late_halts,max_halt_delay_cycles,"
                "collisions,false_halt_s,false_halt_trials,mean_delay_cycles,mean_separation_at_halt_m");
    for (auto& [k, g] : groups)
      csv.row(fmt::format("\"{}\",{},{},{},{},{},{},{},{:.2f},{},{:.3f},{:.3f}", k, g.trials, g.violating, g.missed,
                          g.missed_trials, g.late, g.max_delay, g.collisions, g.false_halt_s, g.false_halt_trials,
                          g.delay.mean(), g.separation.mean()));
  }
  // Detection delay histogram and separation at halt against speed.
  {
    std::vector<double> bins(6, 0.0);
    std::vector<double> bins_above(6, 0.0);
    for (const auto& t : r.trials)
      if (t.detection_delay_cycles >= 0)
        (t.spec.speed_class == 0 ? bins : bins_above)[size_t(std::min(t.detection_delay_cycles, 5))] += 1;
    io::BarChartSpec spec;
    spec.title = "Detection delay: first true violation to HALT";
    spec.x_label = "cycles";
    spec.y_label = "trials";
    spec.categories = {"0", "1", "2", "3", "4", ">=5"};
    spec.y_min = 0.0;
    spec.show_values = true;
    std::vector<io::BarSeries> series = {{speed_name(0, r.design_speed_m_s), bins, {}, {49, 130, 189}},
                                         {speed_name(1, r.design_speed_m_s), bins_above, {}, {230, 85, 13}}};
    io::write_bar_chart(dir / "detection_delay.png", spec, series);

    std::vector<io::Series> dots;
    const Rgb8 colors[3] = {{31, 119, 180}, {44, 160, 44}, {214, 39, 40}};
    for (TestObject obj : {TestObject::body, TestObject::arm, TestObject::human}) {
      io::Series s;
      s.label = std::string(to_string(obj));
      s.style = io::Style::dots;
      s.color = colors[int(obj)];
      for (const auto& t : r.trials)
        if (t.spec.object == obj && t.first_halt_cycle >= 0 && t.true_separation_at_halt_m >= 0) {
          s.x.push_back(t.spec.speed_m_s);
          s.y.push_back(t.true_separation_at_halt_m);
        }
      if (s.x.size() >= 2) dots.push_back(std::move(s));
    }
    if (!dots.empty()) {
      io::PlotSpec ps;
      ps.title = "True separation (person to danger zone) at the first HALT";
      ps.x_label = "approach speed (m/s)";
      ps.y_label = "separation (m)";
      ps.y_min = 0.0;
      ps.h_lines = {{r.safety_radius_m, "safety radius", {150, 150, 150}}};
      io::write_line_plot(dir / "separation_at_halt.png", ps, dots);
    }
  }

  std::string md = "# eval detection — randomized approach trials against the working robot\n\n";
  md += fmt::format(
      "Scenario '{}': test objects come in through its {} face; layouts: open (the scene as it is) and occluded (plus "
      "a declared 0.4 x 0.8 x 1.8 m cabinet inside that face, at one end). "
      "{} trials; voxel {:.0f} cm, cycle {:.0f} ms, design speed people.max_speed_m_s = {:.1f} m/s, safety radius "
      "{:.3f} m; seed {}{}. Robot loop: {}.\n\n",
      r.scenario, r.entry_face, r.trials.size(), 100 * r.voxel_size_m, 1000 * r.cycle_s, r.design_speed_m_s, r.safety_radius_m, o.seed,
      o.quick ? ", quick mode" : "",
      r.closed_loop ? "closed (the simulated robot obeys SLOW/HALT, stopping over robot_stop_time_s)"
                    : "open (the simulator had no command input: the robot keeps its program whatever the "
                      "commands; missed violations and delays are judged against the commands, collisions are "
                      "not meaningful)");
  md += "| group | trials | robot never moved | with true violation | already halted at violation | missed violations "
        "(cycles) | late halts | max halt delay (cycles) | collisions | halted without true violation | detection delay "
        "(cycles) | true separation at halt |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [k, g] : groups) md += group_row(g);
  md += group_row(design);
  md += group_row(above);
  md += group_row(all);
  md += "\n## Perception, independent of the robot's state\n\n";
  md += "Whether every true voxel of the object lay inside some safety zone (potential-person blob of at least N_p "
        "voxels grown by the safety radius): a cycle where it did not, while the object was inside the robot's true "
        "danger zone, is a miss waiting to happen had the robot been running (latent miss). Seen delay: cycles from "
        "the object's first voxel inside the monitored volume to the first cycle observed foreground meets it. An object "
        "just entering shows fewer than N_p voxels, which is not yet a person (paper §III-E), so uncovered cycles "
        "right after entering, far from the robot, are the N_p rule's price; the column after them says how long "
        "after entering the last one came.\n\n";
  md += "| group | trials | cycles present | cycles with uncovered object voxels | last uncovered cycle after entering "
        "(max) | latent misses (cycles) | seen delay (cycles) |\n|---|---|---|---|---|---|---|\n";
  for (const auto& [k, g] : groups) md += perception_row(g);
  md += perception_row(design);
  md += perception_row(above);
  md += perception_row(all);
  md += fmt::format(
      "\nMissed violations within the design speed: {}; above it: {}. ", design.missed, above.missed);
  if (all.never_moved > 0)
    md += fmt::format(
        "In {} of {} trials the robot never ran (held in HALT throughout, typically by unobserved accessible space "
        "next to it or a fault): those trials cannot miss, and say nothing about detection. ",
        all.never_moved, all.trials);
  md += "A missed violation is a cycle in which the true object volume lies inside the robot's true danger zone while "
        "the robot is not halted; a late halt is a violation episode whose HALT came more than one cycle after it "
        "began (runtime summary.json definitions).\n";
  if (above.trials > 0)
    md += fmt::format(
        "\nAbove {:.1f} m/s the safety radius (v·Δt + Z_d with v = {:.1f} m/s) no longer covers how far the object "
        "moves in Δt, so misses there are expected from the design, not a defect; they are counted, not hidden.\n",
        r.design_speed_m_s, r.design_speed_m_s);
  int recorded = 0;
  for (const auto& t : r.trials)
    if (!t.recording.empty()) {
      if (recorded++ == 0) md += "\n## Recordings of trials with a miss\n\n";
      md += fmt::format("- `{}`: {}\n", t.recording.string(), describe(t.spec));
    }
  md += "\nFiles: trials.csv, groups.csv, detection_delay.png, separation_at_halt.png";
  md += recorded ? ", recordings/ (replay: `cellguard replay DIR`).\n" : ".\n";
  write_text_file(dir / "summary.md", md);
  return md;
}

}  // namespace cellguard::eval
