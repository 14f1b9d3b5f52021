#pragma once
// Ground truth of a cycle in the standard's terms, for summary.json: from the simulator's
// true person volumes and each robot's true state (its true danger zone computed by the
// same algorithm the pipeline uses), per robot:
//   violation  a true person dilated by the safety radius meets the true danger zone
//   inside     a true person itself meets the true danger zone
//   collision  a true person touches the robot's true volume while it moves
#include <vector>

#include "people/components.hpp"
#include "runtime/pipeline.hpp"
#include "runtime/summary.hpp"

namespace cellguard::runtime {

class TruthMonitor {
 public:
  explicit TruthMonitor(const Pipeline& pipeline);
  // people: true per-person occupancy (empty grids for absent people); robots: true states.
  void evaluate(const std::vector<BitGrid>& people, const std::vector<RobotSample>& robots,
                std::vector<RobotTruth>& out);

 private:
  const Pipeline& p_;
  std::vector<RobotData> data_;
  std::vector<BitGrid> posed_, danger_;
  BitGrid persons_, none_;
  people::ComponentBuffers components_buffers_;
  std::vector<people::Component> components_;
  safety::CollisionChecker checker_;
  safety::CollisionBuffers buffers_;
  std::vector<safety::RobotZones> zones_;
  std::vector<safety::RobotCheck> checks_;
};

}  // namespace cellguard::runtime
