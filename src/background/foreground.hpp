#pragma once
// Foreground extraction (paper §III-D) and robot removal (§III-E, first part).
//
//   observed   = occupied' ∧ ¬background ∧ ¬robot_mask
//   unobserved = unknown' ∧ accessible ∧ ¬background ∧ ¬robot_mask
// where an occupied reading in the background's surface shell (the voxels next to a static
// surface, BackgroundModel::surface_shell()) counts as unknown: occupied' = occupied ∧ ¬shell,
// unknown' = unknown ∨ (occupied ∧ shell). Such a reading is the surface's own noise as often
// as not; a person there is still unobserved foreground wherever they could have got to
// (ShadowTracker: nobody appears from nowhere), but the noise no longer makes people up.
//   all        = observed ∪ unobserved
// where accessible is recomputed every cycle (people and the moving robot make new
// shadows) through passable = ¬occupied ∧ ¬background from the model's access faces.
// The two parts stay apart so later stages can say why a robot halted.
// This is the paper's foreground, without the temporal reasoning about the robot's own
// shadows; ShadowTracker (shadow_tracker.hpp) refines `unobserved`.
#include "background/accessibility.hpp"
#include "background/background_model.hpp"
#include "background/dilation.hpp"
#include "core/bit_grid.hpp"

namespace cellguard::background {

struct Foreground {
  Foreground() = default;
  explicit Foreground(const GridGeometry& g) : observed(g), unobserved(g), all(g) {}
  BitGrid observed;    // seen occupied, not background, not robot
  BitGrid unobserved;  // unseen but a person could be there
  BitGrid all;         // observed ∪ unobserved
};

// Caller-owned per-cycle scratch, sized once.
struct ForegroundBuffers {
  ForegroundBuffers() = default;
  explicit ForegroundBuffers(const GridGeometry& g)
      : occupied(g), unknown(g), passable(g), accessible(g), access(g) {}
  BitGrid occupied, unknown;  // occupied' and unknown' of the last compute_foreground()
  BitGrid passable;
  BitGrid accessible;
  AccessBuffers access;
};

// All grids share the model's geometry. No allocation. The floor's hit band is part of the
// model's background (BackgroundModel::floor_layers()), so it is never foreground and not passable.
void compute_foreground(const BackgroundModel& model, const BitGrid& occupied, const BitGrid& unknown,
                        const BitGrid& robot_removal_mask, ForegroundBuffers& buffers, Foreground& out);

// Builds the robot removal mask: the union of every robot's posed occupancy (with its
// active tools and payloads, as the robot module writes it) dilated by a Euclidean ball
// of safety.robot_margin_m, which covers calibration and voxelization error.
class RobotRemovalMask {
 public:
  RobotRemovalMask() = default;
  explicit RobotRemovalMask(const WorkcellConfig& cfg) : dilator_(cfg.grid(), cfg.safety.robot_margin_m) {}
  RobotRemovalMask(const GridGeometry& g, double margin_m) : dilator_(g, margin_m) {}
  double margin_m() const { return dilator_.radius_m(); }
  // out = robots_posed ⊕ ball(margin). No allocation.
  void build(const BitGrid& robots_posed, BitGrid& out) { dilator_.apply(robots_posed, out); }

 private:
  BallDilator dilator_;
};

}  // namespace cellguard::background
