#pragma once
// Declared fixtures (workcell `fixtures:`): closed, solid static structure.
//
// Why: the accessibility analysis can prove the inside of a closed box inaccessible only if
// the sensors saw every face of it. Sensors mounted high see the lower part of a stand's or
// pedestal's vertical faces at grazing angles or not at all, so one unseen face opens the
// box, its inside counts as a place a person could be, and a robot beside it never runs.
// The integrator knows which boxes are closed and solid, the way they know where the
// fences are (access faces); declaring them is the same kind of trust.
//
// What is trusted, and what is checked:
// - Only voxels whose whole cube lies inside a declared box become background. A voxel
//   the box's surface cuts stays ordinary: its outer part is open air a hand can reach.
// - A solid box hides its inside, so no sensor can ever see space there free. If one does,
//   the box is not where the config says (moved, removed, or a typo), and a person could
//   stand in space the background subtracts: FixtureMonitor reports `fixture_missing`,
//   which halts every robot. Only voxels at least one voxel deep are checked, so noise at
//   the surface cannot raise it.
#include <span>
#include <string>
#include <vector>

#include "core/bit_grid.hpp"
#include "core/fault.hpp"
#include "core/workcell_config.hpp"

namespace cellguard::background {

// Voxels whose cube, grown by inset_m on every side, lies inside the fixture's box.
// inset_m = 0: the fixture's trusted inside; inset_m = one voxel: the voxels that are checked.
std::vector<Vec3i> fixture_voxels(const GridGeometry& geometry, const FixtureConfig& fixture, double inset_m);

// The union of fixture_voxels(..., 0) over all fixtures.
BitGrid fixtures_inside(const GridGeometry& geometry, std::span<const FixtureConfig> fixtures);

class FixtureMonitor {
 public:
  FixtureMonitor() = default;
  explicit FixtureMonitor(const WorkcellConfig& cfg);

  // Appends one fixture_missing fault per fixture with checked voxels seen free.
  void check(const BitGrid& free, std::vector<Fault>& faults) const;
  bool empty() const { return fixtures_.empty(); }

 private:
  struct Checked {
    std::string id;
    std::vector<Vec3i> voxels;  // at least one voxel deep inside
  };
  GridGeometry geometry_;
  std::vector<Checked> fixtures_;
};

}  // namespace cellguard::background
