#pragma once
// Coverage and redundancy of a sensor layout: per voxel, how many sensors observe it, and
// the statistics of the report (monitored volume, shares seen by >= 1, 2, 3 sensors,
// unobserved but accessible volume, the same inside the robots' warning zones, and the
// single-fault view: what is lost when one sensor fails).
//
// Robots move, so a layout is judged at a set of robot pose samples. A voxel's count is
// the minimum over the samples at which no robot occupies it (a person cannot stand inside
// the robot, but may stand where the arm occludes a sensor half of the time). All counting
// runs on bit planes (count >= k as one BitGrid per k), word-parallel.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/bit_grid.hpp"
#include "core/grid.hpp"
#include "core/workcell_config.hpp"

namespace cellguard::placement {

inline constexpr int kMaxRedundancy = 3;  // the report's >= 1, >= 2, >= 3 shares

// One robot pose sample: what each sensor observes with the robots there, where the robots
// are and their warning zones.
struct PoseSample {
  std::vector<BitGrid> observed;  // per sensor
  BitGrid robots;                 // posed occupancy of every robot
  BitGrid warning;                // union of the robots' warning zones
  BitGrid danger;                 // union of the robots' danger zones (may be empty)
};

// Everything the statistics need; built by evaluate_layout (placement.hpp).
struct LayoutObservations {
  BitGrid static_occupied;       // static scene surfaces (static_occupancy.hpp)
  BitGrid accessible;            // accessibility analysis with passable = !static_occupied
  std::vector<PoseSample> poses; // at least one
  std::optional<PeopleConfig> people;  // set: also the possibly-a-person statistics
  std::vector<AccessFace> access_faces;
  double safety_radius_m = -1.0;       // with people, >= 0: also the halt check
  int sensor_count() const { return poses.empty() ? 0 : int(poses.front().observed.size()); }
  const GridGeometry& grid() const { return static_occupied.geometry(); }
};

// Result of one halt check over the pose samples.
struct HaltStats {
  int samples = -1;             // samples at which the robot halts; -1: not computed
  double separation_m = -1.0;   // smallest separation over all samples (cube gap, 0 = overlap)
  int sample = -1;              // the sample of separation_m
  Vec3d person_m = Vec3d::Zero();  // where: the possibly-a-person voxel ...
  Vec3d danger_m = Vec3d::Zero();  // ... and the danger-zone voxel
};

struct CoverageStats {
  double voxel_m3 = 0.0;
  double monitored_m3 = 0.0;    // the grid box
  double domain_m3 = 0.0;       // where a person can be: not static, not robot at every sample
  double share_ge[kMaxRedundancy + 1] = {1, 0, 0, 0};  // of domain, min count >= k (k = 1..3)
  double unobserved_m3 = 0.0;   // domain, min count 0
  double unobserved_accessible_m3 = 0.0;
  // Warning zones, pooled over the pose samples (each sample's zone minus its robots and
  // the static scene): share seen by >= k at that sample; unobserved accessible volume per
  // sample (mean and worst sample).
  double warning_m3_mean = 0.0;
  double warning_share_ge[kMaxRedundancy + 1] = {1, 0, 0, 0};
  double warning_unobserved_accessible_m3_mean = 0.0;
  double warning_unobserved_accessible_m3_max = 0.0;
  // With LayoutObservations::people: the unobserved accessible space a person standing on
  // the floor could reach (background::SupportFilter), worst over samples, overall and in
  // the warning zones (mean / worst sample). -1: not computed.
  double person_possible_m3 = -1.0;
  double warning_person_possible_m3_mean = -1.0;
  double warning_person_possible_m3_max = -1.0;
  // Halt check (people and safety_radius_m >= 0): the samples at which possibly-a-person
  // space comes within the safety radius of a danger zone, so that the runtime would halt
  // the robot in the empty cell, for the static view (every unobserved accessible pocket).
  HaltStats halt;
  // The same check from an empty start, which is how the runtime starts after learning the
  // background (background::ShadowTracker::assume_empty_cell): possibly-a-person space
  // enters only through the access faces and spreads only through unobserved space, so
  // unobserved pockets that no unobserved path joins to an access face hold nobody. The
  // steady state over the program cycle (the samples repeated until nothing changes, as if
  // people moved infinitely fast), then the support filter; its volume is the union over
  // samples. -1: not computed.
  HaltStats empty_start;
  double empty_start_person_m3 = -1.0;
  // With a safety radius: the smallest distance (gap between voxel boxes) from a danger zone to
  // an access face over all samples, and where. Someone may always stand just outside an access
  // face, so below the safety radius the robot halts whatever the sensors see. -1: not computed
  // (no radius, no access face or no danger zone).
  double face_separation_m = -1.0;
  AccessFace face_nearest = AccessFace::x_min;
  int face_sample = -1;
  int64_t warning_ge2_voxels = 0;  // the --suggest objective: sum over samples
  int64_t warning_voxels = 0;
};

// Statistics of the sensors whose enabled[s] is nonzero (empty span: all sensors).
CoverageStats coverage_stats(const LayoutObservations& obs, std::span<const char> enabled = {});

// The single-fault view: the statistics with each sensor removed in turn.
struct SensorContribution {
  int sensor = -1;
  CoverageStats without;        // the layout with this sensor failed
  double exclusive_m3 = 0.0;    // seen (min count >= 1) only thanks to this sensor
  double warning_ge2_lost = 0.0;  // drop of the warning zones' >= 2 share
};
std::vector<SensorContribution> single_fault_view(const LayoutObservations& obs, const CoverageStats& all);

// Per-voxel minimum count over the samples (255 where a robot occupies the voxel at every
// sample), for pictures. Enabled as for coverage_stats.
void min_count_grid(const LayoutObservations& obs, Grid<uint8_t>& out, std::span<const char> enabled = {});
inline constexpr uint8_t kNotInDomain = 255;

// Word-parallel bit-plane counter: ge[k - 1] = voxels observed by >= k of `observed`
// (k = 1..ge.size()). All grids share one geometry; `ge` is overwritten.
void count_at_least(std::span<const BitGrid* const> observed, std::span<BitGrid> ge);

}  // namespace cellguard::placement
