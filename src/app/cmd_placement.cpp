// `cellguard placement [WORKCELL_OR_SCENARIO] [--out DIR] [--suggest N] [--voxel-size M]`:
// coverage and redundancy of a sensor layout (paper §III-A), and suggested mounts.
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "app/commands.hpp"
#include "core/config_error.hpp"
#include "safety/safety_zone.hpp"
#include "placement/tool.hpp"

namespace cellguard::app {

namespace {

struct PlacementArgs {
  std::string input;
  std::string out_dir;
  int suggest = 0;
  double voxel_size_m = 0.0;
  int samples = 8;
  int pixel_stride = 0;
  double spacing_m = 0.5;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string comparison_table(const placement::PlacementReport& current, const placement::PlacementReport& suggested) {
  const auto& a = current.stats;
  const auto& b = suggested.stats;
  auto pct = [](double s) { return fmt::format("{:.1f} %", 100.0 * s); };
  std::string out = "| metric | current layout | suggested |\n|---|---|---|\n";
  for (int k = 1; k <= placement::kMaxRedundancy; ++k)
    out += fmt::format("| warning zones seen by ≥ {} | {} | {} |\n", k, pct(a.warning_share_ge[k]), pct(b.warning_share_ge[k]));
  for (int k = 1; k <= placement::kMaxRedundancy; ++k)
    out += fmt::format("| free volume seen by ≥ {} | {} | {} |\n", k, pct(a.share_ge[k]), pct(b.share_ge[k]));
  out += fmt::format("| unobserved accessible | {:.3f} m³ | {:.3f} m³ |\n", a.unobserved_accessible_m3,
                     b.unobserved_accessible_m3);
  out += fmt::format("| warning zones unobserved accessible (mean) | {:.4f} m³ | {:.4f} m³ |\n",
                     a.warning_unobserved_accessible_m3_mean, b.warning_unobserved_accessible_m3_mean);
  return out;
}

int run_placement(const PlacementArgs& args) {
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<double> voxel;
  if (args.voxel_size_m > 0.0) voxel = args.voxel_size_m;
  const sim::Scenario scenario = placement::load_placement_input(args.input, voxel);
  placement::SampleOptions sample_options;
  sample_options.samples = args.samples;
  const placement::PlacementWorld world(scenario, sample_options);
  const double t_setup = seconds_since(t0);
  placement::EvaluateOptions eval;
  eval.pixel_stride = args.pixel_stride;
  eval.people = scenario.workcell.people;
  eval.access_faces = scenario.workcell.access_faces;
  eval.safety_radius_m = safety::safety_radius_m(scenario.workcell.people, scenario.workcell.timing);
  const auto t1 = std::chrono::steady_clock::now();
  const placement::PlacementReport report = placement::report_for(world, {}, eval);
  const double t_report = seconds_since(t1);
  std::string summary = placement::summary_markdown(report);
  summary += fmt::format("\nSetup (scene, robot models, zones, static analysis) {:.2f} s; layout evaluation {:.2f} s.\n",
                         t_setup, t_report);
  std::cout << summary;
  std::filesystem::path out;
  if (!args.out_dir.empty()) {
    out = args.out_dir;
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec) throw ConfigError(fmt::format("{}: cannot create the output folder: {}", out.string(), ec.message()));
    placement::write_stats_csv(out / "placement_stats.csv", report);
    for (const auto& f : placement::write_pictures(out, report)) std::cout << "wrote " << f.string() << "\n";
    std::cout << "wrote " << (out / "placement_stats.csv").string() << "\n";
  }
  if (args.suggest > 0) {
    placement::SuggestOptions so;
    so.sensors = args.suggest;
    so.spacing_m = args.spacing_m;
    const auto t2 = std::chrono::steady_clock::now();
    const placement::SuggestResult r = placement::suggest_for(world, so);
    const double t_search = seconds_since(t2);
    const std::vector<SensorConfig> sensors = placement::sensors_of(r.layout);
    placement::PlacementReport best = placement::report_for(world, sensors, eval);
    best.name += " (suggested)";
    std::string text = fmt::format(
        "\n## Suggested layout ({} sensors; {} candidates, {} layout evaluations, {:.1f} s)\n\n"
        "Search objective (search resolution): warning zones seen by >= 2 = {:.1f} % (greedy {:.1f} %, current "
        "layout {:.1f} %){}.\n\n",
        sensors.size(), r.candidates, r.evaluations, t_search, 100 * r.score.warning_ge2_share(),
        100 * r.greedy_score.warning_ge2_share(), 100 * r.current_score.warning_ge2_share(),
        r.from_current ? "; best found by improving the current layout" : "");
    text += comparison_table(report, best);
    text += "\n```yaml\n" + placement::layout_yaml(r.layout) + "```\n";
    std::cout << text;
    if (!out.empty()) {
      placement::write_stats_csv(out / "suggested_stats.csv", best);
      std::filesystem::create_directories(out / "suggested");
      for (const auto& f : placement::write_pictures(out / "suggested", best)) std::cout << "wrote " << f.string() << "\n";
      std::ofstream(out / "suggested_sensors.yaml") << placement::layout_yaml(r.layout);
      summary += text;
    }
  }
  if (!out.empty()) {
    std::ofstream md(out / "summary.md");
    md << summary;
    if (!md) throw ConfigError(fmt::format("{}: cannot write summary.md", out.string()));
  }
  return exit_ok;
}

}  // namespace

void register_placement(CLI::App& app, CommandResult& result) {
  auto* cmd = app.add_subcommand("placement",
                                 "Coverage and redundancy of a sensor layout (paper §III-A); --suggest N proposes mounts");
  auto args = std::make_shared<PlacementArgs>();
  cmd->add_option("WORKCELL_OR_SCENARIO", args->input, "workcell or scenario YAML, or 'default' (the default) / 'testbed'");
  cmd->add_option("--out", args->out_dir, "folder for the pictures, the CSV and summary.md");
  cmd->add_option("--suggest", args->suggest, "search an N-sensor layout on the frame's top edges")->check(CLI::Range(1, 16));
  cmd->add_option("--voxel-size", args->voxel_size_m, "voxel size in metres (default: the workcell's)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--samples", args->samples, "robot pose samples over one program cycle")->check(CLI::Range(1, 256));
  cmd->add_option("--pixel-stride", args->pixel_stride, "cast every k-th pixel (default: automatic, rays <= half a voxel apart)")
      ->check(CLI::Range(0, 64));
  cmd->add_option("--spacing", args->spacing_m, "candidate mount spacing along the frame's top edges, metres")
      ->check(CLI::PositiveNumber);
  cmd->callback([&result, args] { result.action = [args] { return run_placement(*args); }; });
}

}  // namespace cellguard::app
