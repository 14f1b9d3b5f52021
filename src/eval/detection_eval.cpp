#include "eval/detection_eval.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "eval/trial_scene.hpp"
#include "io/depth_image.hpp"
#include "io/recording.hpp"
#include "runtime/pipeline.hpp"
#include "runtime/truth_monitor.hpp"
#include "safety/safety_zone.hpp"
#include "sim/simulator.hpp"

namespace cellguard::eval {

namespace {

// The simulator's closed-loop input (Simulator::command_robot) when it has one: then a HALT
// really stops the robot (over robot_stop_time_s), and collisions mean what they say.
// Without it the robot keeps its program (open loop): missed violations and delays still
// count against the commands, collisions do not mean much.
template <class S>
constexpr bool has_closed_loop = requires(S& s) { s.command_robot(0, 0.0, 0.0); };

template <class S>
void command(S& simulator, int robot, double t_s, double factor) {
  if constexpr (has_closed_loop<S>) simulator.command_robot(robot, t_s, factor);
}

double speed_factor(runtime::Command c, const SafetyConfig& s) {
  return c == runtime::Command::run ? 1.0 : c == runtime::Command::slow ? s.slow_speed_factor : 0.0;
}

// One trial, started as `cellguard run` starts: the background is learned from the first
// frames (nobody inside yet, the robot held), so the trial begins from the state the
// product is in when someone first walks in. (Starting from a stored background instead
// trusts nothing at first: P_0 = every accessible unknown voxel, ShadowTracker. That is right
// for a restart, and made the robot slow or wait for unobserved space that the start-up's
// partial frames had left behind, before the object even set off.)
TrialResult run_trial(const runtime::Pipeline& pipeline, const sim::Scenario& layout, const TrialSpec& spec,
                      io::RecordingWriter* recorder, bool verbose) {
  const WorkcellConfig& cfg = pipeline.config();
  sim::SimulatorOptions so;
  so.truth_images = recorder != nullptr;  // the per-pixel labels go into recordings only
  sim::Simulator simulator(trial_scenario(layout, spec), so);
  runtime::SafetyCycle cycle(pipeline, std::nullopt);
  runtime::TruthMonitor monitor(pipeline);
  runtime::SummaryBuilder summary(cfg, simulator.scenario().name);
  CycleInput in;
  runtime::CycleReport report;
  std::vector<runtime::RobotTruth> truth;
  TrialResult r;
  r.spec = spec;
  r.closed_loop = has_closed_loop<sim::Simulator>;
  bool seen_moving = false;
  runtime::Command last_command = runtime::Command::halt;
  const safety::ZoneStencil stencil(safety::ZoneRadius(cycle.safety_radius_m(), cfg.voxel_size_m));
  BitGrid object(pipeline.grid()), zone(pipeline.grid());
  std::string last_cause;
  while (simulator.next(in)) {
    for (auto& s : in.sensors)
      if (s.present) io::quantize_depth_mm(s.frame.depth_m, s.frame.depth_m);
    if (recorder) recorder->write_cycle(in);
    cycle.step(in, report);
    for (size_t k = 0; k < report.robots.size(); ++k)
      command(simulator, int(k), in.time_s + cfg.timing.processing_latency_s,
              speed_factor(report.robots[k].command, cfg.safety));
    const sim::GroundTruth& gt = simulator.truth();
    const std::vector<BitGrid>& objects = spec.object == TestObject::human ? gt.person_occupancy : gt.object_occupancy;
    monitor.evaluate(objects, gt.robots, truth);
    summary.add(report, &truth);
    object.clear();
    for (const BitGrid& g : objects)
      if (g.geometry() == object.geometry()) object |= g;
    if (object.any()) {
      ++r.present_cycles;
      if (r.first_present_cycle < 0) r.first_present_cycle = r.cycles;
      if (r.first_seen_cycle < 0 && object.intersects(cycle.foreground().observed)) r.first_seen_cycle = r.cycles;
      zone.clear();
      safety::materialize_safety_zone(cycle.component_buffers(), -1, stencil, zone);
      object.and_not(zone);
      if (object.any()) {
        ++r.uncovered_cycles;
        r.last_uncovered_cycle = r.cycles;
        if (!truth.empty() && truth[0].inside) ++r.uncovered_inside_cycles;
      }
    }
    if (!report.robots.empty() && !truth.empty()) {
      const runtime::RobotReport& rr = report.robots[0];
      const bool halted = rr.command == runtime::Command::halt;
      if (verbose && (r.cycles == 0 || rr.command != last_command || rr.cause != last_cause))
        std::fprintf(stderr, "  trial %d cycle %d t %.2f: %s (%s) sep %.2f true_sep %.2f violation %d inside %d\n",
                     spec.index, r.cycles, in.time_s, std::string(runtime::to_string(rr.command)).c_str(),
                     rr.cause.c_str(), rr.min_separation_m, truth[0].true_separation_m, int(truth[0].violation),
                     int(truth[0].inside));
      last_command = rr.command;
      last_cause = rr.cause;
      seen_moving |= !halted;
      if (!halted) r.moving_s += cfg.timing.sensor_period_s;
      if (truth[0].violation && r.first_violation_cycle < 0) {
        r.first_violation_cycle = r.cycles;
        r.halted_before_violation = halted;
      }
      if (halted && seen_moving && r.first_halt_cycle < 0) {
        r.first_halt_cycle = r.cycles;
        r.true_separation_at_halt_m = truth[0].true_separation_m;
        r.measured_separation_at_halt_m = rr.min_separation_m;
      }
      if (halted && r.first_violation_cycle >= 0 && r.detection_delay_cycles < 0)
        r.detection_delay_cycles = r.cycles - r.first_violation_cycle;
    }
    ++r.cycles;
  }
  if (!summary.totals().empty()) r.totals = summary.totals()[0];
  return r;
}

uint64_t mix(uint64_t a, uint64_t b) {
  uint64_t z = a * 0x9e3779b97f4a7c15ull + b + 0x632be59bd9b4e019ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

void record_trial(const runtime::Pipeline& pipeline, const sim::Scenario& layout, TrialResult& r,
                  const std::filesystem::path& root, double voxel_override) {
  const WorkcellConfig& cfg = pipeline.config();
  const auto dir = root / fmt::format("trial_{:03d}_seed_{}", r.spec.index, r.spec.seed);
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  std::filesystem::create_directories(dir.parent_path(), ec);
  io::RecordingWriterOptions wo;
  wo.description = fmt::format("cellguard eval detection: missed trial {} (seed {}): {}", r.spec.index, r.spec.seed,
                               describe(r.spec));
  wo.workcell_base_dir = cfg.base_dir;
  if (voxel_override > 0) wo.voxel_size_m = voxel_override;
  io::RecordingWriter writer(dir, cfg.source_text, wo);
  run_trial(pipeline, layout, r.spec, &writer, false);
  writer.write_ground_truth_file("trial.txt", describe(r.spec) + "\n");
  writer.close();
  r.recording = dir;
}

}  // namespace

std::string_view to_string(TestObject o) {
  switch (o) {
    case TestObject::body: return "body_200mm";
    case TestObject::arm: return "arm_70mm";
    case TestObject::human: return "human";
  }
  return "?";
}

int64_t DetectionEvalResult::missed_violations() const {
  int64_t n = 0;
  for (const auto& t : trials) n += t.totals.missed_violations;
  return n;
}

int64_t DetectionEvalResult::collisions() const {
  int64_t n = 0;
  for (const auto& t : trials) n += t.totals.collisions;
  return n;
}

DetectionEvalResult run_detection_eval(const DetectionEvalOptions& o) {
  DetectionEvalResult result;
  sim::Scenario base = sim::scenario_by_name(o.scenario);
  // Overrides apply to each layout's workcell (the occluded one is re-read with its fixture).
  const auto adjust = [&o](WorkcellConfig& w) {
    if (o.voxel_size_m > 0) set_voxel_size(w, o.voxel_size_m);
    if (o.cycle_deadline_s > 0) w.timing.cycle_deadline_s = o.cycle_deadline_s;
    if (o.sensor_scale != 1.0)
      for (SensorConfig& s : w.sensors) {
        s.width_px = int(std::lround(s.width_px * o.sensor_scale));
        s.height_px = int(std::lround(s.height_px * o.sensor_scale));
        Intrinsics& k = s.intrinsics;
        k.fx *= o.sensor_scale, k.fy *= o.sensor_scale;
        k.cx = (k.cx + 0.5) * o.sensor_scale - 0.5, k.cy = (k.cy + 0.5) * o.sensor_scale - 0.5;
      }
  };
  adjust(base.workcell);
  const WorkcellConfig& cfg = base.workcell;
  result.scenario = base.name;
  result.entry_face = std::string(to_string(entry_face(cfg)));
  result.design_speed_m_s = cfg.people.max_speed_m_s;
  result.safety_radius_m = safety::safety_radius_m(cfg.people, cfg.timing);
  result.voxel_size_m = cfg.voxel_size_m;
  result.cycle_s = cfg.timing.sensor_period_s;
  result.closed_loop = has_closed_loop<sim::Simulator>;

  const std::vector<TestObject> objects =
      o.objects.empty() ? std::vector<TestObject>{TestObject::body, TestObject::arm, TestObject::human} : o.objects;
  const std::vector<int> speeds = o.speed_classes.empty() ? std::vector<int>{0, 1} : o.speed_classes;
  const std::vector<int> layouts = o.occluder_layouts.empty() ? std::vector<int>{0, 1} : o.occluder_layouts;
  const int per_group = o.trials_per_group > 0 ? o.trials_per_group : o.quick ? 1 : 8;
  int index = 0;
  for (int layout_id : layouts) {
    sim::Scenario layout = layout_scenario(sim::scenario_by_name(o.scenario), layout_id == 1);
    adjust(layout.workcell);
    const runtime::Pipeline pipeline(layout.workcell);
    for (TestObject object : objects)
      for (int speed_class : speeds)
        for (int i = 0; i < per_group; ++i) {
          const uint64_t seed = mix(o.seed, uint64_t(index) + 1);
          const TrialSpec spec = sample_trial(layout, object, speed_class, layout_id == 1, cfg.people.max_speed_m_s,
                                              index, seed);
          if (o.verbose) std::fprintf(stderr, "%s\n", describe(spec).c_str());
          TrialResult r = run_trial(pipeline, layout, spec, nullptr, o.verbose);
          if (r.totals.missed_violations > 0 && o.record_misses && !o.out_dir.empty() && o.sensor_scale == 1.0)
            record_trial(pipeline, layout, r, o.out_dir / "recordings", o.voxel_size_m);
          result.trials.push_back(std::move(r));
          ++index;
        }
  }
  return result;
}

}  // namespace cellguard::eval
