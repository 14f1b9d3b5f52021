#include "runtime/summary.hpp"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

#include "core/config_error.hpp"

namespace cellguard::runtime {

SummaryBuilder::SummaryBuilder(const WorkcellConfig& cfg, std::string scenario_name)
    : cfg_(cfg), scenario_(std::move(scenario_name)), totals_(cfg.robots.size()) {}

void SummaryBuilder::close_episode(RobotTotals& t, int cycle) {
  if (!t.in_episode) return;
  t.in_episode = false;
  if (!t.episode_halted) {
    // never halted during the episode: as late as it gets
    ++t.late_halts;
    t.max_halt_delay_cycles = std::max(t.max_halt_delay_cycles, cycle - t.episode_start);
  }
}

void SummaryBuilder::add(const CycleReport& r, const std::vector<RobotTruth>* truth) {
  ++cycles_;
  const double dt = cfg_.timing.sensor_period_s;
  duration_s_ = r.time_s;
  if (!r.faults.empty()) ++fault_cycles_;
  if (!r.learning) {
    latency_.add(r.latency_ms);
    free_share_sum_ += r.free_share;
    unknown_share_sum_ += r.unknown_share;
    possibly_person_sum_ += double(r.possibly_person_voxels);
  }
  if (r.learning) learning_end_s_ = -1.0;
  else if (learning_end_s_ < 0) learning_end_s_ = r.time_s;
  for (size_t i = 0; i < totals_.size() && i < r.robots.size(); ++i) {
    RobotTotals& t = totals_[i];
    const Command c = r.robots[i].command;
    // Start-up: learning, then the resume hold (safety.resume_hold_s; the release comes in
    // the cycle after it) before the robot can first be released. That hold is no false
    // halt: the robot has not started yet. A robot still held after it is held for a reason,
    // and that counts as halted.
    if (!r.learning && c != Command::halt) t.released = true;
    const bool startup =
        r.learning || (!t.released && r.time_s < learning_end_s_ + cfg_.safety.resume_hold_s + dt - 1e-9);
    if (startup) {
      t.learning_s += dt;
    } else {
      if (c == Command::halt) t.halted_s += dt;
      if (c == Command::slow) t.slowed_s += dt;
      // A HALT that outlasts the start-up hold is a halt of its own.
      if (!t.seen || c != t.last || t.in_startup) {
        if (c == Command::halt) ++t.halts;
        if (c == Command::slow) ++t.slows;
      }
    }
    t.in_startup = startup;
    t.last = c;
    t.seen = true;
    if (!truth || i >= truth->size()) continue;
    has_truth_ = true;
    const RobotTruth& g = (*truth)[i];
    const bool halted = c == Command::halt;
    if (g.true_separation_m >= 0 &&
        (t.min_true_separation_m < 0 || g.true_separation_m < t.min_true_separation_m))
      t.min_true_separation_m = g.true_separation_m;
    if (g.violation) {
      ++t.true_violations;
      if (!t.in_episode) {
        t.in_episode = true;
        t.episode_start = r.cycle;
        t.episode_halted = false;
        ++t.violation_episodes;
      }
      if (halted && !t.episode_halted) {
        t.episode_halted = true;
        const int delay = r.cycle - t.episode_start;
        t.max_halt_delay_cycles = std::max(t.max_halt_delay_cycles, delay);
        if (delay > 1) ++t.late_halts;
      }
    } else {
      close_episode(t, r.cycle);
      if (halted && !startup) t.halted_without_true_violation_s += dt;
    }
    if (g.inside && !halted) ++t.missed_violations;
    if (g.collision) ++t.collisions;
  }
}

void SummaryBuilder::set_fault_counts(int events, const std::map<std::string, int>& by_kind) {
  fault_events_ = events;
  faults_by_kind_ = by_kind;
}

std::string SummaryBuilder::json() const {
  using nlohmann::json;
  json robots = json::object();
  json truth = json::object();
  int tv = 0, lh = 0, mv = 0, col = 0, maxd = 0;
  double hw = 0;
  for (size_t i = 0; i < totals_.size(); ++i) {
    RobotTotals t = totals_[i];
    if (t.in_episode && !t.episode_halted) {  // an episode still open at the end and never halted
      ++t.late_halts;
      t.max_halt_delay_cycles = std::max(t.max_halt_delay_cycles, cycles_ - t.episode_start);
    }
    robots[cfg_.robots[i].id] = {{"halts", t.halts},       {"slows", t.slows},
                                 {"halted_s", t.halted_s}, {"slowed_s", t.slowed_s},
                                 {"startup_hold_s", t.learning_s}};
    if (has_truth_) {
      truth[cfg_.robots[i].id] = {{"true_violations", t.true_violations},
                                  {"violation_episodes", t.violation_episodes},
                                  {"late_halts", t.late_halts},
                                  {"max_halt_delay_cycles", t.max_halt_delay_cycles},
                                  {"missed_violations", t.missed_violations},
                                  {"collisions", t.collisions},
                                  {"halted_without_true_violation_s", t.halted_without_true_violation_s},
                                  {"min_true_separation_m", t.min_true_separation_m}};
      tv += t.true_violations, lh += t.late_halts, mv += t.missed_violations, col += t.collisions;
      maxd = std::max(maxd, t.max_halt_delay_cycles);
      hw += t.halted_without_true_violation_s;
    }
  }
  json gt = nullptr;
  if (has_truth_)
    gt = {{"true_violations", tv}, {"late_halts", lh}, {"max_halt_delay_cycles", maxd}, {"missed_violations", mv},
          {"collisions", col},     {"halted_without_true_violation_s", hw}, {"per_robot", truth}};
  json lat = json::object();
  for (int s = 0; s < kStageCount; ++s) {
    const Percentiles p = latency_.of(Stage(s));
    lat[std::string(to_string(Stage(s)))] = {{"p50", p.p50_ms}, {"p99", p.p99_ms}, {"max", p.max_ms}};
  }
  json faults = {{"events", fault_events_}, {"cycles_with_faults", fault_cycles_}, {"by_kind", faults_by_kind_}};
  json fused = {{"armed_cycles", latency_.cycles()},
                {"mean_free_share", mean_free_share()},
                {"mean_unknown_share", mean_unknown_share()},
                {"mean_possibly_person_m3", mean_possibly_person_m3()}};
  json s = {{"scenario", scenario_},   {"workcell", cfg_.name}, {"cycles", cycles_},
            {"duration_s", duration_s_}, {"voxel_size_m", cfg_.voxel_size_m}, {"robots", robots},
            {"ground_truth", gt},      {"faults", faults},     {"latency_ms", lat},
            {"fused_grid", fused}};
  return s.dump(2);
}

double SummaryBuilder::mean_possibly_person_m3() const {
  return mean(possibly_person_sum_) * std::pow(cfg_.voxel_size_m, 3);
}

void SummaryBuilder::write(const std::filesystem::path& file) const {
  std::ofstream out(file);
  if (!out) throw ConfigError(fmt::format("{}: cannot open for writing", file.string()));
  out << json() << "\n";
}

}  // namespace cellguard::runtime
