#pragma once
// Moving background (paper §V, future work; optional and off by default): an object left
// standing in the workcell for background.absorb_after_s may become background, but only
// when background.allow_absorb is true. A person standing perfectly still for that long
// is indistinguishable from an object and would be absorbed, too: that is why it is off
// by default, and why only observed (never unobserved) voxels are absorbed and only
// voxels that are outside every robot's warning zone should be passed in `eligible`.
#include <cstdint>

#include "background/background_model.hpp"
#include "background/foreground.hpp"
#include "core/grid.hpp"

namespace cellguard::background {

class BackgroundAbsorber {
 public:
  BackgroundAbsorber() = default;
  explicit BackgroundAbsorber(const WorkcellConfig& cfg);

  bool enabled() const { return enabled_; }
  // Counts how long each voxel has been observed foreground without a break (within
  // `eligible`); voxels standing for absorb_after_s move into the model's static
  // background. Returns the number of voxels absorbed this cycle (0 when disabled).
  // No allocation.
  int64_t update(const Foreground& fg, const BitGrid& eligible, double dt_s, BackgroundModel& model);

 private:
  bool enabled_ = false;
  double absorb_after_s_ = 0.0;
  Grid<float> standing_s_;  // allocated only when enabled
  BitGrid standing_, current_, absorbed_;
};

}  // namespace cellguard::background
