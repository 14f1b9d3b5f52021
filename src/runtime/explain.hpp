#pragma once
// `--explain`: why unobserved space holds a robot. A HALT or SLOW caused by unobserved space
// says "a person could be hiding here"; the question a user then asks is "how would they have
// got there unseen?". From an empty start, possibly-a-person space only enters through the
// access faces and spreads through space that is not seen free (background::ShadowTracker), so
// there is a path through the foreground from an access face to the contact. The shortest such
// path (26-connected, through this cycle's foreground) shows which unobserved corridor to cover
// with a sensor. It is this cycle's foreground, not the set's history: a person who got in
// earlier through a corridor that has since been seen free shows no path (found = false).
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "core/bit_grid.hpp"
#include "core/workcell_config.hpp"
#include "runtime/report.hpp"

namespace cellguard::runtime {

struct HidingPath {
  bool found = false;
  int voxels = 0;                  // path length in voxels, contact and face voxel included
  double length_m = 0.0;           // sum of the steps between voxel centres
  Vec3d entry_m = Vec3d::Zero();   // the face voxel where the path starts
  AccessFace face = AccessFace::x_min;
  std::vector<Vec3d> waypoints_m;  // from the face to the contact, one voxel centre every ~0.25 m
};

// Breadth-first search from the voxel of contact_m through `foreground` (26-connectivity) to
// the first voxel on an access-face layer. The contact's own voxel need not be foreground.
// Allocates (diagnostics on state changes only, never in the cycle).
HidingPath hiding_path(const BitGrid& foreground, std::span<const AccessFace> faces, const Vec3d& contact_m);

class SafetyCycle;

// When to explain (cellguard run --explain): once per episode of SLOW/HALT caused by
// unobserved space (when it starts, or when a robot held for another reason becomes held by
// hidden space), again when the command changes within it, and once a second while no path
// has been found yet; always from the nearest unobserved contact.
class Explainer {
 public:
  explicit Explainer(double cycle_period_s);
  // out: one entry per robot, set where this cycle explains something.
  void update(int cycle, const CycleReport& report, const SafetyCycle& state, std::vector<std::optional<HidingPath>>& out);

 private:
  struct Robot {
    Command explained = Command::run;  // RUN: not in an explained episode
    bool found = false;
    int cycle = 0;
  };
  int retry_cycles_;
  std::vector<Robot> robots_;
};

}  // namespace cellguard::runtime
