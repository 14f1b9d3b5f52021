#include "runtime/run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "core/config_error.hpp"
#include "io/depth_image.hpp"
#include "io/recording.hpp"
#include "runtime/pictures.hpp"
#include "runtime/sinks.hpp"
#include "runtime/truth_monitor.hpp"
#include "sim/simulator.hpp"

namespace cellguard::runtime {

namespace {

int default_picture_sensor(const WorkcellConfig& cfg) {
  for (size_t i = 0; i < cfg.sensors.size(); ++i)
    if (cfg.sensors[i].modality == Modality::stereo) return int(i);
  return 0;
}

double speed_factor(Command c, const SafetyConfig& s) {
  return c == Command::run ? 1.0 : c == Command::slow ? s.slow_speed_factor : 0.0;
}

}  // namespace

std::string summary_table(const WorkcellConfig& cfg, const SummaryBuilder& summary) {
  std::string t = fmt::format("\n{} cycles, {:.2f} s simulated\n", summary.cycles(), summary.duration_s());
  t += fmt::format("{:<12} {:>6} {:>6} {:>10} {:>10}", "robot", "halts", "slows", "halted_s", "slowed_s");
  if (summary.has_truth())
    t += fmt::format(" {:>9} {:>7} {:>6} {:>10} {:>12}", "true_viol", "missed", "late", "collisions",
                     "false_halt_s");
  t += "\n";
  for (size_t r = 0; r < summary.totals().size(); ++r) {
    const auto& x = summary.totals()[r];
    t += fmt::format("{:<12} {:>6} {:>6} {:>10.2f} {:>10.2f}", cfg.robots[r].id, x.halts, x.slows, x.halted_s,
                     x.slowed_s);
    if (summary.has_truth())
      t += fmt::format(" {:>9} {:>7} {:>6} {:>10} {:>12.2f}", x.true_violations, x.missed_violations, x.late_halts,
                       x.collisions, x.halted_without_true_violation_s);
    t += "\n";
  }
  const Percentiles p = summary.latency().of(Stage::total);
  t += fmt::format("cycle latency: p50 {:.2f} ms, p99 {:.2f} ms, max {:.2f} ms", p.p50_ms, p.p99_ms, p.max_ms);
  t += fmt::format("\nfused grid (mean over armed cycles): free {:.1f} %, unknown {:.1f} %, possibly a person {:.2f} m³",
                   100 * summary.mean_free_share(), 100 * summary.mean_unknown_share(),
                   summary.mean_possibly_person_m3());
  return t;
}

RunResult run_safety(const Pipeline& pipeline, FrameSource& source, sim::Simulator* sim, RobotCommandSink* sink,
                     const RunOptions& options) {
  const WorkcellConfig& cfg = pipeline.config();
  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  if (ec) throw ConfigError(fmt::format("{}: cannot create output folder: {}", options.out_dir.string(), ec.message()));
  const auto pictures_dir = options.out_dir / "pictures";
  if (options.pictures) std::filesystem::create_directories(pictures_dir, ec);

  std::optional<background::BackgroundModel> background;
  if (options.background_file) background = background::BackgroundModel::load(*options.background_file, cfg);
  SafetyCycle cycle(pipeline, std::move(background));
  if (options.stage_hook) cycle.set_stage_hook(options.stage_hook);

  EventLog events(cfg, options.out_dir / "events.jsonl");
  CycleCsv csv(cfg, options.out_dir / "cycles.csv");
  Console console(cfg, options.quiet);
  SummaryBuilder summary(cfg, options.scenario_name);
  std::unique_ptr<TruthMonitor> truth_monitor;
  if (sim) truth_monitor = std::make_unique<TruthMonitor>(pipeline);
  const int picture_sensor = options.picture_sensor >= 0 ? options.picture_sensor : default_picture_sensor(cfg);
  Pictures pictures(pipeline, picture_sensor);
  std::vector<TimelineSample> timeline;

  CycleInput in;
  CycleReport report;
  std::vector<std::optional<HidingPath>> explanations;
  Explainer explainer(cfg.timing.sensor_period_s);
  std::vector<RobotTruth> truth;
  RunResult result;
  const auto wall_start = std::chrono::steady_clock::now();
  int pictures_written = 0;
  int expected_cycles = sim ? sim->cycle_count() : -1;
  if (auto* rec = dynamic_cast<io::RecordingSource*>(&source)) expected_cycles = rec->cycle_count();
  const int periodic_every =
      expected_cycles > 0 && options.periodic_pictures > 0 ? std::max(1, expected_cycles / options.periodic_pictures) : 0;
  bool was_learning = true;
  double last_time_s = -cfg.timing.sensor_period_s;

  for (int k = 0; options.max_cycles < 0 || k < options.max_cycles; ++k) {
    bool more = true;
    try {
      more = source.next(in);
    } catch (const std::exception& e) {
      // Bad input at run time (an unreadable recorded frame, ...): this cycle has no sensor
      // data; the frame checks turn that into faults and the robots halt.
      in.cycle = k;
      in.time_s = last_time_s + cfg.timing.sensor_period_s;
      for (auto& s : in.sensors) s.present = false, s.error = std::string("source error: ") + e.what();
      console.line(fmt::format("source error at cycle {}: {}", k, e.what()));
    }
    if (!more) break;
    last_time_s = in.time_s;
    if (sim && options.quantize_mm)
      for (auto& s : in.sensors)
        if (s.present) io::quantize_depth_mm(s.frame.depth_m, s.frame.depth_m);
    if (options.input_hook) options.input_hook(in);
    if (options.recorder) options.recorder->write_cycle(in);

    cycle.step(in, report);
    if (options.cycle_hook) options.cycle_hook(cycle, report);

    // Closed loop: the command takes effect after the processing latency.
    if (sink)
      for (size_t r = 0; r < report.robots.size(); ++r)
        sink->command(int(r), in.time_s + cfg.timing.processing_latency_s,
                      speed_factor(report.robots[r].command, cfg.safety));

    const std::vector<RobotTruth>* truth_ptr = nullptr;
    if (sim && truth_monitor) {
      const sim::GroundTruth& gt = sim->truth();
      truth_monitor->evaluate(gt.person_occupancy, gt.robots, truth);
      truth_ptr = &truth;
    }
    if (options.explain) explainer.update(k, report, cycle, explanations);
    else explanations.clear();
    for (const auto& line : events.add(report, explanations)) console.line(line);
    csv.add(report);
    summary.add(report, truth_ptr);
    result.commands.emplace_back();
    result.fault_caused.emplace_back();
    for (const auto& rr : report.robots) {
      result.commands.back().push_back(rr.command);
      result.fault_caused.back().push_back(rr.fault);
    }

    TimelineSample ts;
    ts.time_s = report.time_s;
    for (const auto& rr : report.robots) {
      ts.command.push_back(int(rr.command));
      ts.separation_m.push_back(rr.min_separation_m >= 0 ? rr.min_separation_m : std::nan(""));
    }
    timeline.push_back(std::move(ts));

    if (options.pictures && !report.learning) {
      bool changed = was_learning;
      if (result.commands.size() >= 2) {
        const auto& prev = result.commands[result.commands.size() - 2];
        for (size_t r = 0; r < prev.size(); ++r) changed |= prev[r] != result.commands.back()[r];
      }
      const bool periodic = periodic_every > 0 && k % periodic_every == periodic_every / 2;
      if ((changed && pictures_written < options.max_pictures) || periodic) {
        const auto& s = in.sensors[size_t(picture_sensor)];
        pictures.write_cycle(pictures_dir, fmt::format("cycle_{:05d}", k), cycle, s.present ? &s.frame : nullptr,
                             report);
        ++pictures_written;
      }
    }
    was_learning = report.learning;
    console.progress(report);
    if (options.realtime) {
      const auto due = wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        std::chrono::duration<double>((k + 1) * source.period_s()));
      std::this_thread::sleep_until(due);
    }
    ++result.cycles;
  }
  console.finish();
  if (options.recorder) options.recorder->close();
  summary.set_fault_counts(events.fault_events(), events.faults_by_kind());
  summary.write(options.out_dir / "summary.json");
  if (const auto* bg = cycle.background()) bg->save(options.out_dir / "background.bin");
  if (options.pictures)
    Pictures::write_timeline(options.out_dir / "timeline.png", cfg, timeline, cycle.safety_radius_m());
  if (!options.quiet) console.line(summary_table(cfg, summary));
  result.summary_json = summary.json();
  result.totals = summary.totals();
  result.has_truth = summary.has_truth();
  result.fault_events = events.fault_events();
  return result;
}

}  // namespace cellguard::runtime
