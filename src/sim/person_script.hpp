#pragma once
// A person's script: a sequence of segments, each an action performed either while moving
// along a path at a speed or standing for a duration, with a facing rule. The person enters
// at start_s at the first path point and leaves (disappears) when the script or end_s ends.
#include <limits>
#include <string>
#include <vector>

#include "sim/human.hpp"
#include "sim/material.hpp"

namespace cellguard::sim {

enum class FacingMode : uint8_t {
  path,     // along the direction of motion (stationary: keep the previous facing)
  reverse,  // against it (stepping back)
  fixed,    // a world yaw
  toward,   // towards a floor point
};

struct ScriptSegment {
  Action action = Action::stand;
  std::vector<Vec2d> path_m;      // waypoints walked in order from the current position; empty: stay
  double speed_m_s = 1.2;         // along path_m
  double duration_s = 0.0;        // when path_m is empty
  FacingMode facing = FacingMode::path;
  double facing_yaw_rad = 0.0;    // FacingMode::fixed
  Vec2d toward_m = Vec2d::Zero(); // FacingMode::toward
};

struct PersonScript {
  std::string id;
  Clothing clothing = clothing_preset("navy_uniform");
  double height_m = 1.75;
  double start_s = 0.0;
  double end_s = std::numeric_limits<double>::infinity();
  Vec2d start_m = Vec2d::Zero();  // where the person appears
  double start_yaw_rad = 0.0;     // facing before the first segment sets one
  std::vector<ScriptSegment> segments;
};

// The script flattened into timed pieces; evaluating it allocates nothing.
class PersonTimeline {
 public:
  PersonTimeline() = default;
  explicit PersonTimeline(const PersonScript& script);
  PersonState at(double t_s) const;
  double end_s() const { return end_s_; }
  double max_speed_m_s() const { return max_speed_; }

 private:
  struct Piece {
    double t0_s = 0, t1_s = 0;      // time span
    Vec2d p0_m, p1_m;               // straight move (p0 == p1: stationary)
    double d0_m = 0;                // distance walked before this piece (within its segment)
    double seg_t0_s = 0;            // start time of its segment (action clock)
    double speed_m_s = 0;
    double yaw_rad = 0;
    Action action = Action::stand;
  };
  std::vector<Piece> pieces_;
  double start_s_ = 0, end_s_ = 0, max_speed_ = 0;
};

}  // namespace cellguard::sim
