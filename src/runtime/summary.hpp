#pragma once
// summary.json: per-robot halts/slows and time in each state, faults, per-stage latency
// percentiles, and — when the source knows the truth (simulator) — the ground-truth view:
//   true_violations   cycles where a true person volume dilated by the safety radius meets the
//                     robot's true danger zone (the standard's criterion with perfect perception)
//   late_halts        violation episodes whose HALT came more than one cycle after they began
//   missed_violations cycles where a true person volume itself lies in the true danger zone while
//                     the robot is not halted (the person is within reach before it could stop)
//   collisions        cycles where a true person volume touches a moving robot's true volume
//   halted_without_true_violation_s  the price of conservatism
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/workcell_config.hpp"
#include "runtime/latency.hpp"
#include "runtime/report.hpp"

namespace cellguard::runtime {

// Ground truth of one robot in one cycle.
struct RobotTruth {
  bool violation = false;  // dilated true person ∩ true danger zone
  bool inside = false;     // true person ∩ true danger zone
  bool collision = false;  // true person ∩ true robot volume, robot moving
  double true_separation_m = -1;  // true person to true danger zone, < 0 when no person
};

class SummaryBuilder {
 public:
  SummaryBuilder(const WorkcellConfig& cfg, std::string scenario_name);
  void add(const CycleReport& r, const std::vector<RobotTruth>* truth);
  void set_fault_counts(int events, const std::map<std::string, int>& by_kind);
  const LatencyStats& latency() const { return latency_; }
  std::string json() const;  // the whole summary.json text
  void write(const std::filesystem::path& file) const;

  struct RobotTotals {
    int halts = 0, slows = 0;
    // learning_s: start-up (learning, then the resume hold until first released); halted_s
    // and slowed_s count the time after it.
    double halted_s = 0, slowed_s = 0, learning_s = 0;
    int true_violations = 0, missed_violations = 0, collisions = 0;
    int violation_episodes = 0, late_halts = 0, max_halt_delay_cycles = 0;
    double halted_without_true_violation_s = 0;
    double min_true_separation_m = -1;
    // episode state
    bool in_episode = false;
    int episode_start = 0;
    bool episode_halted = false;
    Command last = Command::run;
    bool seen = false;
    bool released = false;  // commanded RUN or SLOW once since learning ended
    bool in_startup = false;  // the last cycle was part of the start-up
  };
  const std::vector<RobotTotals>& totals() const { return totals_; }
  bool has_truth() const { return has_truth_; }
  int cycles() const { return cycles_; }
  // Means over the armed cycles (0 when none).
  double mean_free_share() const { return mean(free_share_sum_); }
  double mean_unknown_share() const { return mean(unknown_share_sum_); }
  double mean_possibly_person_m3() const;
  double duration_s() const { return duration_s_; }

 private:
  void close_episode(RobotTotals& t, int cycle);
  const WorkcellConfig& cfg_;
  std::string scenario_;
  std::vector<RobotTotals> totals_;
  LatencyStats latency_;
  int cycles_ = 0;
  double duration_s_ = 0;
  double learning_end_s_ = -1.0;  // time of the first cycle after learning; < 0 while learning
  bool has_truth_ = false;
  int fault_events_ = 0;
  int fault_cycles_ = 0;
  std::map<std::string, int> faults_by_kind_;
  // Sums over the armed cycles (those latency_ holds) of the fused grid's free / unknown
  // shares and of the possibly-a-person voxels.
  double mean(double sum) const { return latency_.cycles() ? sum / double(latency_.cycles()) : 0.0; }
  double free_share_sum_ = 0, unknown_share_sum_ = 0, possibly_person_sum_ = 0;
};

}  // namespace cellguard::runtime
