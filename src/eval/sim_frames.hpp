#pragma once
// Rendering the frames a cycle at an arbitrary time would see, without stepping the
// simulator through every cycle in between (experiments that sample a few instants).
#include <vector>

#include "sensors/depth_frame.hpp"
#include "sim/simulator.hpp"

namespace cellguard::eval {

// Index of sensor's latest frame captured at or before t_s (-1: none yet).
int64_t latest_frame_index(const sim::Simulator& simulator, int sensor, double t_s);

// For every sensor, renders its latest frame at or before t_s (as the simulator's FrameSource
// would deliver it, 16-bit millimetre quantised like a real driver's); frames[i] gets sensor
// i's frame and present[i] whether there was one.
void render_cycle_frames(sim::Simulator& simulator, double t_s, std::vector<DepthFrame>& frames,
                         std::vector<char>& present);

}  // namespace cellguard::eval
