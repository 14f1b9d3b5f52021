#pragma once
// `cellguard eval zones`: the long runs of the two containment properties the safety
// argument rests on, with escapes counted.
//   danger zone  (robot/zone_property.hpp, the robot module's checker): for random admissible
//                states and acceleration profiles of every robot in data/robots, the posed
//                occupancy over the danger horizon stays inside the swept danger zone
//   safety zone  (paper §III-F): a person's points moving for the danger horizon at up to
//                people.max_speed_m_s stay inside the safety zone computed from the voxels at
//                the start; checked two ways:
//                  points  random voxel bodies, random points of their voxel cubes (faces,
//                          edges and corners included) moved along random 1-6-leg paths of
//                          length up to v·Δt
//                  human   the articulated human model in random actions, positions, facings
//                          and walking speeds up to v: its voxelization at t + τ (τ in [0, Δt])
//                          against the safety zone of its voxelization at t. Limbs can move
//                          faster than the body (arms swing, jumping jacks): an escape here
//                          measures that, it is reported, not hidden
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace cellguard::eval {

struct ZonesEvalOptions {
  bool quick = false;
  uint64_t seed = 1;
  int64_t danger_cases = 0;   // per robot; 0: 100,000 full, 320 quick
  int profiles_per_state = 32; // acceleration profiles per random state (a case = state + profile)
  int time_samples = 8;        // posed occupancy checks per case over the horizon
  int safety_point_cases = 0; // 0: 100,000 full, 300 quick
  int safety_human_cases = 0; // 0: 2,000 full, 40 quick
  double voxel_size_m = 0.05;
  double intrusion_allowance_m = -1;  // people.intrusion_allowance_m (C); < 0: the default workcell's
  std::vector<std::string> robots;  // empty: every robot in data/robots
};

struct DangerZoneRow {
  std::string robot;
  int64_t states = 0;
  int64_t cases = 0, checks = 0, escaped_voxels = 0, escaping_cases = 0;
  double coverage = 0;  // zone voxels touched by some sampled posed occupancy
  double seconds = 0;
};

struct SafetyZoneRow {
  std::string kind;  // "points", "human", or "human <action>" (per-action breakdown)
  int64_t cases = 0, checks = 0, escapes = 0, escaping_cases = 0;
  double max_escape_m = 0;  // human: farthest escaping voxel beyond the zone (centre distance)
  double seconds = 0;
};

struct ZonesEvalResult {
  std::vector<DangerZoneRow> danger;
  std::vector<SafetyZoneRow> safety;
  std::vector<SafetyZoneRow> human_by_action;
  double horizon_s = 0, safety_radius_m = 0, voxel_size_m = 0, max_speed_m_s = 0;
};

ZonesEvalResult run_zones_eval(const ZonesEvalOptions& options);
std::string write_zones_eval(const ZonesEvalResult& result, const ZonesEvalOptions& options,
                             const std::filesystem::path& dir);

}  // namespace cellguard::eval
