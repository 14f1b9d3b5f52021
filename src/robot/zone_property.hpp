#pragma once
// The danger-zone safety property, as a reusable check (unit tests run ~1,000 cases,
// `cellguard robot --property-cases N` runs as many as asked): for random admissible
// states (q within limits, |qd| <= v_max) and random admissible acceleration profiles
// over [0, horizon] (bang-bang and random piecewise-constant, |qdd| <= a_max, velocity
// saturating at v_max, never running through a position limit), the posed occupancy at finely
// sampled times must lie inside the swept zone. An escape is a posed voxel outside.
#include <cstdint>
#include <span>
#include <vector>

#include "robot/kinematics.hpp"

namespace cellguard {

struct ZonePropertyOptions {
  int states = 10;               // random (q, qd) states; each gets its own zone
  int profiles_per_state = 8;    // acceleration profiles per state (a case = state + profile)
  int time_samples = 16;         // posed occupancy checked at this many times in [0, horizon]
  double horizon_s = 0.4;
  double max_speed_fraction = 0.3;  // share of states with every joint at +-v_max
  uint32_t seed = 1;
};

struct ZonePropertyResult {
  int64_t cases = 0;             // (state, profile) pairs
  int64_t checks = 0;            // posed grids compared (cases x time samples)
  int64_t escaped_voxels = 0;    // posed voxels outside the zone, summed; must be 0
  int64_t escaping_cases = 0;
  int64_t zone_voxels = 0;       // summed over states
  int64_t covered_voxels = 0;    // zone voxels touched by some sampled posed occupancy
};

// One joint trajectory: piecewise-constant acceleration, integrated exactly with the
// velocity saturating at v_max. Admissible when it also stays within the limits.
struct JointProfile {
  double q0 = 0, qd0 = 0, v_max = 0, a_max = 0, lower = 0, upper = 0;
  std::vector<double> switch_s;  // segment start times (first is 0)
  std::vector<double> accel;     // per segment, |a| <= a_max
  // Position at time t (t in [0, horizon], evaluated exactly).
  double position(double t) const;
  // Within the limits at steps + 1 evenly spread times of [0, horizon_s].
  bool admissible(double horizon_s, int steps) const;
};

ZonePropertyResult check_zone_property(const RobotModel& model, const ZonePropertyOptions& options);

}  // namespace cellguard
