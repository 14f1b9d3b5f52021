#include "background/foreground.hpp"

#include <cassert>

namespace cellguard::background {

void compute_foreground(const BackgroundModel& model, const BitGrid& occupied, const BitGrid& unknown,
                        const BitGrid& robot_removal_mask, ForegroundBuffers& buffers, Foreground& out) {
  const BitGrid& bg = model.background();
  assert(occupied.geometry() == bg.geometry() && unknown.geometry() == bg.geometry() &&
         robot_removal_mask.geometry() == bg.geometry());
  // An occupied reading next to a static surface is as likely its noise: unknown.
  buffers.occupied.copy_from(occupied);
  buffers.occupied.and_not(model.surface_shell());
  buffers.unknown.copy_from(occupied);
  buffers.unknown &= model.surface_shell();
  buffers.unknown |= unknown;
  // Passable: neither occupied now nor background. Occupied voxels (people, the robot,
  // new objects) block: a person cannot walk through them.
  buffers.passable.copy_from(buffers.occupied);
  buffers.passable |= bg;
  buffers.passable.invert();
  accessible_space(buffers.passable, model.access_faces(), buffers.access, buffers.accessible);

  out.observed.copy_from(buffers.occupied);
  out.observed.and_not(bg);
  out.observed.and_not(robot_removal_mask);

  out.unobserved.copy_from(buffers.unknown);
  out.unobserved &= buffers.accessible;  // accessible ⊆ ¬background
  out.unobserved.and_not(robot_removal_mask);

  out.all.copy_from(out.observed);
  out.all |= out.unobserved;
}

}  // namespace cellguard::background
