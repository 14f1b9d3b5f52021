#pragma once
// Robot self-occlusion: temporal reasoning about where a person can possibly be.
//
// The moving robot hides space from the sensors; that space is unknown and accessible,
// so the paper's foreground alone would halt the robot because of its own shadow. A
// person cannot teleport, though: in dt seconds every point of a body moves at most
// v_max * dt (people.max_speed_m_s, the same bound the safety zones use). The tracker
// keeps the set P_t of voxels that may hold (part of) a person:
//
//   P_0 = accessible unknown ∪ observed foreground          (first cycle: trust nothing)
//   P_0 = ∅                      (right after background learning, which needs an empty cell)
//   P_t = ( cube(P_{t-1} ∪ access-face layers, k_t)
//           ∪ (observed foreground_t ∧ cube(P_{t-1} ∪ access-face layers, k_t + gate)) )
//         ∧ ¬free_t ∧ ¬background ∧ ¬robot_mask_t,            k_t = ceil(v_max dt / voxel)
//   (the seed gate, gate = ceil(hidden_reach_m / voxel) + 1, is explained at ShadowTrackerOptions)
//   (background holds the floor's hit band: P never lies there, BackgroundModel::floor_layers())
//   unobserved foreground_t = P_t ∧ unknown_t
//
// A voxel observed free now holds nobody. A voxel not within k_t voxels (per axis) of a
// possible person one cycle ago cannot hold a person now: a point moving at most
// v_max dt stays within ceil(v_max dt / voxel) voxel indices along each axis. The outside
// beyond an access face is always possibly a person (anyone may walk in). So a shadow
// the robot casts on space that was seen free, away from every possible person, is not
// foreground; a person who walks into the shadow was observed (or possible) one cycle
// before within reach, so the shadow voxels they can reach stay foreground, and they stay
// in P for as long as those voxels are not seen free. The space behind a screen is never
// seen free, so it stays possible from start-up on.
//
// Two conventions are inherited from robot removal: voxels in the robot removal mask are
// the robot, not a person (as in the paper), so P does not spread through the robot; a
// person whose body reaches into the mask is observed or possible right next to the
// robot, where the safety stage halts the robot anyway.
//
// Optional pruning (on by default): a connected component (26-connectivity) of P that
// touches the robot mask's one-voxel shell, contains no observed foreground voxel and has
// fewer than N_p (people.min_blob_voxels) voxels is dropped. The people stage discards
// such a blob as too small to be a person in this cycle anyway; dropping it also keeps a
// shadow too small to hide a person from following the robot forever. Sound under the
// paper's own assumption that a person is never fewer than N_p voxels.
#include <cstdint>
#include <vector>

#include "background/dilation.hpp"
#include "background/foreground.hpp"

namespace cellguard::background {

// Seed gate (session 8): observed foreground seeds P only within k + gate voxels (per axis)
// of P_{t-1} or an access face, gate = ceil(hidden_reach_m / voxel) + 1. Why: an observed
// voxel far from every possible person cannot be part of a person (they would have had to
// come from somewhere P did not reach); it is sensor noise, or an object that appeared. Left
// ungated, such noise beside a surface no sensor ever sees free (the lower skin of a stand's
// face) seeds P there, and P never leaves it: the robot beside it is slowed or held for ever.
// Sound because every part of a person is within hidden_reach_m of a part of them that P
// holds: a part can be hidden from P only in the robot removal mask (people touching the
// robot, safety.robot_margin_m deep) or in the background's surface layers (a hand against a
// wall, the floor's hit band), and both are thin. kHiddenLayer_m bounds the surface layers:
// the learned halo of static occupancy in front of a surface (hit band plus depth noise) is
// a few centimetres at the default cell's ranges and stays below 0.3 m up to 6 m for the
// stereo model; a person wholly inside such a layer is invisible to the background model
// anyway. The observed foreground itself is reported every cycle, gated or not.
inline constexpr double kHiddenLayer_m = 0.30;

struct ShadowTrackerOptions {
  double max_speed_m_s = 1.6;  // people.max_speed_m_s (ISO 13855)
  int min_person_voxels = 10;  // N_p, people.min_blob_voxels
  bool prune_small_shadows = true;
  // Farthest a hidden part of a person can be from a part of them that P holds (above);
  // <= 0: no gate (every observed voxel seeds P, as before session 8).
  double hidden_reach_m = kHiddenLayer_m + 0.06;
};

class ShadowTracker {
 public:
  ShadowTracker() = default;
  explicit ShadowTracker(const WorkcellConfig& cfg);
  ShadowTracker(const GridGeometry& geometry, ShadowTrackerOptions options);

  // Forget the history: the next update starts again from "every accessible unknown
  // voxel is possibly a person" (after a fault, a gap in the data, or at start-up).
  void reset() { initialized_ = false; }
  // The cell is known to be empty now (the background was just learned, and learning
  // requires an empty cell): P starts empty, and only the access faces (and whatever is
  // observed) feed it from the next update on. Space the robot shaded during learning, which
  // was never seen, is therefore not possibly a person unless P can reach it through space
  // that is not seen free. Without this, a robot held from start-up never sees its own shadow
  // and stays held.
  void assume_empty_cell() {
    possible_.clear();
    initialized_ = true;
  }
  bool initialized() const { return initialized_; }

  // One cycle. dt_s: time since the previous update; a non-finite or negative dt resets.
  // Grids share the tracker's geometry; unknown = ¬occupied ∧ ¬free. No allocation.
  void update(const BackgroundModel& model, const BitGrid& occupied, const BitGrid& free, const BitGrid& unknown,
              const BitGrid& robot_removal_mask, double dt_s, Foreground& out);

  const BitGrid& possible_people() const { return possible_; }
  // The paper's foreground of the last update, without temporal reasoning (diagnostics).
  const Foreground& untracked() const { return raw_; }
  int last_dilation_vox() const { return last_k_; }
  int seed_gate_vox() const { return gate_vox_; }
  int64_t last_pruned_voxels() const { return last_pruned_; }

 private:
  void prune(const BitGrid& robot_removal_mask, const BitGrid& observed);

  GridGeometry geometry_;
  ShadowTrackerOptions options_;
  bool initialized_ = false;
  int last_k_ = 0;
  int gate_vox_ = -1;  // < 0: no seed gate
  int64_t last_pruned_ = 0;
  BitGrid possible_, scratch_a_, scratch_b_, seen_, gate_;
  Foreground raw_;
  ForegroundBuffers fg_buffers_;
  BallDilator shell_dilator_;
  std::vector<int64_t> component_;  // BFS list, capacity N_p
};

}  // namespace cellguard::background
