#pragma once
// Per-stage latency statistics over a run (p50, p99, max), measured with a steady clock.
#include <array>
#include <chrono>
#include <string_view>
#include <vector>

namespace cellguard::runtime {

enum class Stage { check, fusion, robots, background, people, safety, total, count_ };
inline constexpr int kStageCount = int(Stage::count_);
std::string_view to_string(Stage s);

using StageTimes = std::array<double, kStageCount>;  // milliseconds

struct Percentiles {
  double p50_ms = 0, p99_ms = 0, max_ms = 0;
};

class LatencyStats {
 public:
  void reserve(size_t cycles);
  void add(const StageTimes& t);
  Percentiles of(Stage s) const;
  size_t cycles() const { return samples_[0].size(); }

 private:
  std::array<std::vector<double>, kStageCount> samples_;
};

// Times a scope into one slot of StageTimes.
class StageTimer {
 public:
  StageTimer(StageTimes& times, Stage s) : slot_(times[size_t(s)]), t0_(std::chrono::steady_clock::now()) {}
  ~StageTimer() { slot_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_).count(); }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  double& slot_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace cellguard::runtime
