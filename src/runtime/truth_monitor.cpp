#include "runtime/truth_monitor.hpp"

#include <cmath>

#include "robot/danger_zone.hpp"
#include "robot/occupancy.hpp"

namespace cellguard::runtime {

TruthMonitor::TruthMonitor(const Pipeline& pipeline)
    : p_(pipeline), persons_(pipeline.grid()), none_(pipeline.grid()), checker_(pipeline.config()) {
  for (const auto& m : p_.robots()) {
    data_.emplace_back(m);
    posed_.emplace_back(p_.grid());
    danger_.emplace_back(p_.grid());
  }
  zones_.resize(data_.size());
}

void TruthMonitor::evaluate(const std::vector<BitGrid>& people, const std::vector<RobotSample>& robots,
                            std::vector<RobotTruth>& out) {
  const auto& models = p_.robots();
  out.assign(models.size(), RobotTruth{});
  persons_.clear();
  for (const auto& g : people)
    if (g.geometry() == persons_.geometry()) persons_ |= g;
  std::vector<bool> moving(models.size(), false);
  for (size_t r = 0; r < models.size(); ++r) {
    if (r >= robots.size() || !robots[r].present) {
      posed_[r].clear();
      danger_[r].clear();
      continue;
    }
    posed_occupancy(models[r], robots[r].q, data_[r], posed_[r]);
    danger_zone(models[r], p_.config().timing, robots[r].q, robots[r].qd, data_[r], danger_[r]);
    for (double v : robots[r].qd) moving[r] = moving[r] || std::abs(v) > 1e-6;
    zones_[r] = safety::RobotZones{&danger_[r], nullptr, {}};
  }
  if (!persons_.any()) return;
  // Every true person voxel counts, however small the person (min_blob_voxels = 1).
  people::find_components(persons_, persons_, p_.config().people.connectivity, 1, components_buffers_, components_);
  checker_.check(persons_, persons_, components_, components_buffers_, zones_, buffers_, checks_);
  for (size_t r = 0; r < models.size(); ++r) {
    RobotTruth& t = out[r];
    t.violation = checks_[r].level == safety::ZoneLevel::danger;
    t.inside = persons_.intersects(danger_[r]);
    t.collision = moving[r] && persons_.intersects(posed_[r]);
    t.true_separation_m =
        std::isfinite(checks_[r].min_danger_separation_m) ? checks_[r].min_danger_separation_m : -1.0;
  }
}

}  // namespace cellguard::runtime
