#include "eval/sim_frames.hpp"

#include <cmath>

#include "io/depth_image.hpp"

namespace cellguard::eval {

int64_t latest_frame_index(const sim::Simulator& simulator, int sensor, double t_s) {
  const SensorConfig& s = simulator.world().workcell().sensors[size_t(sensor)];
  int64_t k = std::max<int64_t>(0, int64_t(std::floor((t_s - s.phase_s) * s.frame_rate_hz)));
  while (simulator.capture_time_s(sensor, k + 1) <= t_s + 1e-12) ++k;
  while (k >= 0 && simulator.capture_time_s(sensor, k) > t_s + 1e-12) --k;
  return k;
}

void render_cycle_frames(sim::Simulator& simulator, double t_s, std::vector<DepthFrame>& frames,
                         std::vector<char>& present) {
  const size_t n = simulator.world().workcell().sensors.size();
  frames.resize(n);
  present.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const int64_t k = latest_frame_index(simulator, int(i), t_s);
    if (k < 0) continue;
    simulator.render_frame(int(i), simulator.capture_time_s(int(i), k), uint64_t(k), frames[i]);
    frames[i].timestamp_s = simulator.reported_time_s(int(i), k);
    io::quantize_depth_mm(frames[i].depth_m, frames[i].depth_m);
    present[i] = 1;
  }
}

}  // namespace cellguard::eval
