#include "runtime/pipeline.hpp"

#include <fmt/format.h>

#include <chrono>
#include <optional>

#include <tbb/parallel_invoke.h>

#include "robot/danger_zone.hpp"
#include "robot/occupancy.hpp"
#include "background/robot_occupancy.hpp"

namespace cellguard::runtime {

Pipeline::Pipeline(WorkcellConfig cfg)
    : cfg_(std::move(cfg)),
      grid_(cfg_.grid()),
      warning_grid_(grid_.origin_m(), grid_.bounds().max_m, kWarningCoarsening * grid_.voxel_size_m()) {
  robots_.reserve(cfg_.robots.size());
  for (const auto& rc : cfg_.robots) robots_.push_back(RobotModel::load(rc, grid_));
  for (const auto& rc : cfg_.robots) warning_robots_.push_back(RobotModel::load(rc, warning_grid_));
  fusion_ = std::make_unique<fusion::FusionModel>(cfg_);
}

namespace {

Command to_command(safety::RobotCommand c) {
  switch (c) {
    case safety::RobotCommand::run: return Command::run;
    case safety::RobotCommand::slow: return Command::slow;
    case safety::RobotCommand::halt: return Command::halt;
  }
  return Command::halt;
}

std::vector<std::string> robot_ids(const WorkcellConfig& cfg) {
  std::vector<std::string> ids;
  for (const auto& r : cfg.robots) ids.push_back(r.id);
  return ids;
}

// Human-readable cause of a decision, e.g. "danger zone: track 3 (observed) at 0.12 m".
std::string describe_cause(const safety::Decision& d) {
  const safety::Cause& c = d.cause;
  switch (c.kind) {
    case safety::CauseKind::none: return "";
    case safety::CauseKind::startup: return "startup";
    case safety::CauseKind::fault:
      return fmt::format("fault {} {}: {}{}", to_string(c.fault_kind), c.fault_source, c.fault_reason,
                         c.fault_count > 1 ? fmt::format(" (+{} more)", c.fault_count - 1) : std::string());
    case safety::CauseKind::warning_zone:
    case safety::CauseKind::danger_zone: {
      std::string s = c.kind == safety::CauseKind::danger_zone ? "safety zone meets danger zone"
                                                               : "safety zone meets warning zone";
      for (size_t i = 0; i < c.contacts.size() && i < 3; ++i) {
        const auto& k = c.contacts[i];
        const char* what = k.unobserved_voxels > 0 && k.observed_voxels == 0 ? "unobserved space"
                           : k.unobserved_voxels > 0                          ? "person, partly unobserved"
                                                                              : "person";
        s += fmt::format("{} track {} ({}) at {:.2f} m", i ? ";" : ":", k.track_id, what,
                         k.danger_separation_m);
      }
      if (d.holding) s += fmt::format(" [holding {:.2f} s]", d.hold_remaining_s);
      return s;
    }
  }
  return "";
}

}  // namespace

SafetyCycle::SafetyCycle(const Pipeline& pipeline, std::optional<background::BackgroundModel> background)
    : p_(pipeline),
      cfg_(pipeline.config()),
      background_(std::move(background)),
      learning_moving_(pipeline.grid()),
      learning_fixed_(pipeline.grid()),
      frame_checker_(pipeline.config()),
      fusion_buffers_(pipeline.fusion()),
      fused_(pipeline.fusion()),
      occupied_(pipeline.grid()),
      free_(pipeline.grid()),
      unknown_(pipeline.grid()),
      all_robots_(pipeline.grid()),
      removal_mask_(pipeline.grid()),
      removal_(pipeline.config()),
      shadows_(pipeline.config()),
      support_(pipeline.grid(), pipeline.config().people, pipeline.config().access_faces),
      fixtures_(pipeline.config()),
      foreground_(pipeline.grid()),
      tracker_(pipeline.config().people.track_gate_m),
      checker_(pipeline.config()),
      decisions_(std::make_unique<safety::DecisionMaker>(robot_ids(pipeline.config()), pipeline.config().safety)) {
  if (!background_) learner_ = std::make_unique<background::BackgroundLearner>(cfg_);
  for (size_t r = 0; r < p_.robots().size(); ++r)
    robot_.push_back(RobotBuffers{RobotData(p_.robots()[r]), RobotData(p_.warning_robots()[r]), BitGrid(p_.grid()),
                                  BitGrid(p_.grid()), BitGrid(p_.grid()), BitGrid(p_.warning_grid()), false, {}});
  zones_.resize(robot_.size());
  checks_.resize(robot_.size());
  frames_.assign(cfg_.sensors.size(), nullptr);
  faults_.reserve(64);
}

void SafetyCycle::step(const CycleInput& in, CycleReport& out) {
  const auto t0 = std::chrono::steady_clock::now();
  out.cycle = in.cycle;
  out.time_s = in.time_s;
  out.latency_ms.fill(0.0);
  out.learning = false;
  faults_.clear();
  stages_ok_ = true;
  startup_ms_ = 0;
  run_stages(in, out);
  const double elapsed_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() - startup_ms_;
  if (elapsed_ms > cfg_.timing.cycle_deadline_s * 1000.0)
    faults_.push_back({FaultKind::overrun, "cycle",
                       fmt::format("cycle took {:.1f} ms, deadline {:.1f} ms", elapsed_ms,
                                   cfg_.timing.cycle_deadline_s * 1000.0)});
  decide(in, out);
  out.faults = faults_;
  out.latency_ms[size_t(Stage::total)] =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  last_time_s_ = in.time_s;
  has_last_time_ = true;
}

void SafetyCycle::run_stages(const CycleInput& in, CycleReport& out) {
  // Runs one stage, timed; an exception becomes that stage's fault (in `fault`, so two
  // stages can run side by side without sharing the fault list).
  auto attempt = [&](Stage s, auto&& body, std::optional<Fault>& fault) {
    StageTimer timer(out.latency_ms, s);
    try {
      hook(s);
      body();
    } catch (const std::exception& e) {
      fault = Fault{FaultKind::stage_exception, std::string(to_string(s)), e.what()};
    } catch (...) {
      fault = Fault{FaultKind::stage_exception, std::string(to_string(s)), "unknown exception"};
    }
  };
  auto settle = [&](std::optional<Fault>& fault) {
    if (!fault) return;
    faults_.push_back(std::move(*fault));
    stages_ok_ = false;
  };
  auto guarded = [&](Stage s, auto&& body) {
    if (!stages_ok_) return;
    std::optional<Fault> fault;
    attempt(s, body, fault);
    settle(fault);
  };
  guarded(Stage::check, [&] { stage_check(in, out); });
  if (stages_ok_) {
    // Fusion (the sensors' frames) and the robots' zones (their joint states) share no data:
    // they run side by side, and the robots' sweeps fill the cores that fusion's per-sensor
    // work leaves idle. Faults are recorded in stage order after both have finished.
    std::optional<Fault> fusion_fault, robots_fault;
    tbb::parallel_invoke([&] { attempt(Stage::fusion, [&] { stage_fusion(in); }, fusion_fault); },
                         [&] { attempt(Stage::robots, [&] { stage_robots(in); }, robots_fault); });
    settle(fusion_fault);
    settle(robots_fault);
  }
  guarded(Stage::background, [&] { stage_background(in, out); });
  if (learning() || out.learning) return;
  guarded(Stage::people, [&] { stage_people(in); });
  guarded(Stage::safety, [&] { stage_safety(); });
  // A failed stage leaves the temporal state half-updated: start again from "every
  // accessible unknown voxel may hold a person".
  if (!stages_ok_) shadows_.reset();
}

void SafetyCycle::stage_check(const CycleInput& in, CycleReport& out) {
  frame_checker_.check(in, usable_, faults_);
  out.sensors_used = 0;
  for (char u : usable_) out.sensors_used += u;
  for (size_t r = 0; r < robot_.size(); ++r) {
    static const RobotSample kAbsent{};
    const RobotSample& s = r < in.robots.size() ? in.robots[r] : kAbsent;
    auto fault = check_robot_state(cfg_.robots[r], p_.robots()[r], s, in.time_s, cfg_.timing.sync_window_s);
    robot_[r].valid = !fault.has_value();
    if (fault) faults_.push_back(std::move(*fault));
  }
}

void SafetyCycle::stage_fusion(const CycleInput& in) {
  for (size_t i = 0; i < frames_.size(); ++i) frames_[i] = usable_[i] ? &in.sensors[i].frame : nullptr;
  fusion::fuse(p_.fusion(), frames_, fusion_buffers_, fused_);
  fusion::classify(fused_, cfg_.fusion, occupied_, free_, unknown_);
}

void SafetyCycle::stage_robots(const CycleInput& in) {
  all_robots_.clear();
  for (size_t r = 0; r < robot_.size(); ++r) {
    RobotBuffers& b = robot_[r];
    const RobotModel& model = p_.robots()[r];
    if (!b.valid) {
      // Unknown pose: nothing is removed as "robot" (it stays foreground) and the robot
      // is halted by its robot_state fault.
      b.posed.clear();
      b.danger.clear();
      b.warning.clear();
      continue;
    }
    const auto& s = in.robots[r];
    // The two sweeps are independent (own scratch each): run them side by side.
    StoppingDistance sd;
    tbb::parallel_invoke(
        [&] {
          posed_occupancy(model, s.q, b.data, b.posed);
          cellguard::danger_zone(model, cfg_.timing, s.q, s.qd, b.data, b.danger);
          sd = stopping_distance(model, cfg_.timing, s.q, s.qd, b.data);
        },
        [&] {
          cellguard::warning_zone(p_.warning_robots()[r], cfg_.timing, s.q, s.qd, b.warning_data, b.warning_coarse);
          b.warning.clear();
          refine_or(b.warning_coarse, Pipeline::kWarningCoarsening, b.warning);
        });
    b.motion.speed_m_s = sd.fastest_point_speed_m_s;
    b.motion.stop_distance_m = sd.stopping_distance_m;
    b.motion.position_uncertainty_m = model.model_cell_m();
    all_robots_ |= b.posed;
  }
}

void SafetyCycle::stage_background(const CycleInput& in, CycleReport& out) {
  // A declared fixture whose inside is seen free is not there: its "inside is background"
  // no longer holds (fixture_missing halts every robot; learning skips the frame).
  fixtures_.check(free_, faults_);
  if (!background_) {
    out.learning = true;
    // Learn only from complete, healthy cycles: a missing sensor would leave its space
    // unknown and could turn open space into "inaccessible background".
    if (!faults_.empty()) return;
    learner_->add_frame(occupied_, free_);
    // The robots' bases are static (their closed pedestals become background); the links a
    // joint moves are excluded, dilated, wherever they were during learning.
    for (size_t r = 0; r < robot_.size(); ++r)
      if (robot_[r].valid)
        background::add_fixed_and_moving_occupancy(p_.robots()[r], in.robots[r].q, robot_[r].data, learning_fixed_,
                                                   learning_moving_);
    if (learner_->frames() >= cfg_.background.learn_frames) {
      // Start-up work, with every robot held: kept out of this cycle's deadline check (with
      // 18 sensors the last learning cycle took 123 ms against a 100 ms deadline).
      const auto t0 = std::chrono::steady_clock::now();
      background_ = learner_->finish(learning_moving_, learning_fixed_);
      learner_.reset();
      // Learning requires an empty cell: nobody can be hidden anywhere at this moment.
      shadows_.assume_empty_cell();
      warm_up_armed_stages();
      startup_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    return;
  }
  removal_.build(all_robots_, removal_mask_);
  const double dt_s = has_last_time_ ? in.time_s - last_time_s_ : -1.0;
  shadows_.update(*background_, occupied_, free_, unknown_, removal_mask_, dt_s, foreground_);
  // People stand on the floor: drop unobserved space no grounded person could reach.
  support_.apply(foreground_.all, foreground_.unobserved);  // reads all (before it is rebuilt)
  foreground_.all.copy_from(foreground_.observed);
  foreground_.all |= foreground_.unobserved;
}

// The people and safety stages' buffers grow to the scene on first use. Let them grow now, on
// a foreground as large as this cycle's unknown space, instead of in the first armed cycle (at
// 2 cm that cycle took 123 ms against a 100 ms deadline: people 39 ms, safety 20 ms, against
// 6 and 5-12 ms afterwards). Outputs are discarded; the people tracker is not touched.
void SafetyCycle::warm_up_armed_stages() {
  foreground_.observed.clear();
  foreground_.all.copy_from(unknown_);
  people::find_components(foreground_.all, foreground_.observed, cfg_.people.connectivity,
                          cfg_.people.min_blob_voxels, component_buffers_, components_);
  stage_safety();
  components_.clear();
  for (auto& c : checks_) c = safety::RobotCheck{};
  foreground_.all.clear();
}

void SafetyCycle::stage_people(const CycleInput& in) {
  people::find_components(foreground_.all, foreground_.observed, cfg_.people.connectivity,
                          cfg_.people.min_blob_voxels, component_buffers_, components_);
  tracker_.update(in.time_s, components_);
}

void SafetyCycle::stage_safety() {
  for (size_t r = 0; r < robot_.size(); ++r)
    zones_[r] = safety::RobotZones{&robot_[r].danger, &robot_[r].warning, robot_[r].motion};
  checker_.check(foreground_.all, foreground_.observed, components_, component_buffers_, zones_,
                 collision_buffers_, checks_);
}

void SafetyCycle::decide(const CycleInput& in, CycleReport& out) {
  out.robots.resize(robot_.size());
  out.components = int(components_.size());
  const double voxels = double(p_.grid().voxel_count());
  out.free_share = double(free_.count()) / voxels;
  out.unknown_share = double(unknown_.count()) / voxels;
  out.possibly_person_voxels = out.learning ? 0 : foreground_.unobserved.count();
  if (out.learning) {
    for (auto& r : out.robots) {
      r = RobotReport{};
      r.command = Command::halt;
      r.cause = "startup: learning the background";
    }
    return;
  }
  if (!stages_ok_ || checks_.size() != robot_.size()) {
    checks_.resize(robot_.size());
    for (auto& c : checks_) c = safety::RobotCheck{};
    out.components = 0;
  }
  try {
    const auto& ds = decisions_->update(in.time_s, checks_, faults_);
    for (size_t r = 0; r < robot_.size(); ++r) {
      const safety::Decision& d = ds[r];
      RobotReport& rr = out.robots[r];
      rr.command = to_command(d.command);
      rr.min_separation_m = std::isfinite(d.min_danger_separation_m) ? d.min_danger_separation_m : -1.0;
      rr.protective_distance_m = d.iso.total_m();
      rr.cause = describe_cause(d);
      rr.fault = d.cause.kind == safety::CauseKind::fault;
      rr.tracks.clear();
      rr.unobserved = false;
      rr.has_where = false;
      for (const auto& k : d.cause.contacts) {
        rr.tracks.push_back(k.track_id);
        rr.unobserved |= !k.person_point_observed;
      }
      if (!d.cause.contacts.empty()) {
        const auto& k = d.cause.contacts.front();
        rr.where_m = k.in_danger ? k.danger_point_m : k.warning_point_m;
        rr.has_where = true;
      }
    }
  } catch (const std::exception& e) {
    // Last line of defence: the decision stage itself failed. Halt everything.
    faults_.push_back({FaultKind::stage_exception, "decision", e.what()});
    for (auto& r : out.robots) {
      r = RobotReport{};
      r.command = Command::halt;
      r.fault = true;
      r.cause = fmt::format("fault stage_exception decision: {}", e.what());
    }
  }
}

}  // namespace cellguard::runtime
