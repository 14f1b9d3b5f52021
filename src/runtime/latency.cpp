#include "runtime/latency.hpp"

#include <algorithm>

namespace cellguard::runtime {

std::string_view to_string(Stage s) {
  switch (s) {
    case Stage::check: return "check";
    case Stage::fusion: return "fusion";
    case Stage::robots: return "robots";
    case Stage::background: return "background";
    case Stage::people: return "people";
    case Stage::safety: return "safety";
    case Stage::total: return "total";
    case Stage::count_: break;
  }
  return "?";
}

void LatencyStats::reserve(size_t cycles) {
  for (auto& s : samples_) s.reserve(cycles);
}

void LatencyStats::add(const StageTimes& t) {
  for (int i = 0; i < kStageCount; ++i) samples_[size_t(i)].push_back(t[size_t(i)]);
}

Percentiles LatencyStats::of(Stage s) const {
  std::vector<double> v = samples_[size_t(s)];
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))]; };
  return {at(0.5), at(0.99), v.back()};
}

}  // namespace cellguard::runtime
