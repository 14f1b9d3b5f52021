#pragma once
// The pipeline's only view of the world: per cycle, the latest frame of every sensor and
// the latest joint state of every robot, each with its timestamp. The simulator and the
// recording reader both implement FrameSource; the pipeline cannot tell them apart.
#include <string>
#include <vector>

#include "sensors/depth_frame.hpp"

namespace cellguard {

struct SensorSample {
  bool present = false;   // false: the sensor delivered nothing (yet)
  DepthFrame frame;
  std::string error;      // with !present: why the source could not deliver (bad input), else empty
};

struct RobotSample {
  bool present = false;
  double timestamp_s = 0.0;
  std::vector<double> q;   // joint positions, in the robot model's actuated-joint order
  std::vector<double> qd;  // joint velocities
};

struct CycleInput {
  int cycle = 0;
  double time_s = 0.0;                  // cycle time
  std::vector<SensorSample> sensors;    // one per WorkcellConfig::sensors entry
  std::vector<RobotSample> robots;      // one per WorkcellConfig::robots entry
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Fills the next cycle's input, reusing its buffers; false when the source has ended.
  virtual bool next(CycleInput& in) = 0;
  virtual double period_s() const = 0;
};

}  // namespace cellguard
