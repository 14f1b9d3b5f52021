#pragma once
// The simulator as a FrameSource: each cycle (period = workcell timing.sensor_period_s)
// it delivers every sensor's latest frame whose true capture time is at or before the cycle
// time (rendered lazily: frames nobody would read are never rendered) and every robot's true
// joint state. Ground truth for the same cycle (true person voxels, robot states, per-frame
// label and true-depth images) is a separate accessor that only evaluation code uses.
//
// Determinism: every frame's noise comes from a counter-based RNG keyed by (seed, sensor,
// frame index, pixel), so the same seed gives bit-identical frames regardless of threads.
#include <memory>
#include <vector>

#include "core/bit_grid.hpp"
#include "sensors/frame_source.hpp"
#include "sim/frame_truth.hpp"
#include "sim/range_camera.hpp"
#include "sim/scenario.hpp"
#include "sim/stereo_camera.hpp"
#include "sim/world.hpp"

namespace cellguard::sim {

struct SimulatorOptions {
  bool ground_truth = true;   // per cycle: person voxels, robot states
  bool truth_images = true;   // per rendered frame: label and true-depth images
  bool reference_kernels = false;  // render with the cameras' simple reference kernels (tests, benchmarks)
};

struct GroundTruth {
  int cycle = -1;
  double time_s = 0.0;
  std::vector<PersonState> people;        // per scenario person
  std::vector<BitGrid> person_occupancy;  // per person, conservative voxelization (empty when absent)
  std::vector<BitGrid> object_occupancy;  // per scenario object on a track (order of scenario objects with tracks)
  std::vector<int> tracked_objects;       // scenario object index of each object_occupancy entry
  std::vector<RobotSample> robots;        // true q, qd at the cycle time
  std::vector<FrameTruth> frames;         // per sensor, for the frame delivered this cycle
};

class Simulator : public FrameSource {
 public:
  explicit Simulator(Scenario scenario, SimulatorOptions options = {});
  ~Simulator() override;

  bool next(CycleInput& in) override;
  double period_s() const override { return world_->workcell().timing.sensor_period_s; }

  const GroundTruth& truth() const { return truth_; }
  // Closed loop: the safety system's command for robot r, effective from t_s (see World).
  void command_robot(int robot, double t_s, double speed_factor) { world_->command_robot(robot, t_s, speed_factor); }
  const World& world() const { return *world_; }
  const Scenario& scenario() const { return world_->scenario(); }
  int cycle_count() const;  // cycles in the scenario's duration

  // Renders one frame of `sensor` whose exposure is centred on capture_time_s (true cell
  // time), as frame number `sequence` (which keys its noise). Experiments use this directly.
  void render_frame(int sensor, double capture_time_s, uint64_t sequence, DepthFrame& out,
                    FrameTruth* truth = nullptr);

  // The true capture time of frame k of a sensor (schedule + jitter) and the timestamp the
  // sensor reports for it (+ clock offset).
  double capture_time_s(int sensor, int64_t k) const;
  double reported_time_s(int sensor, int64_t k) const;

 private:
  int64_t latest_frame(int sensor, double t_s) const;  // -1: none yet
  double exposure_s(int sensor) const;
  void stray_lights(int sensor, double t_s, uint64_t sequence, std::vector<StrayLight>& out) const;
  void fill_truth(double t_s);

  std::unique_ptr<World> world_;
  SimulatorOptions options_;
  std::vector<std::unique_ptr<RangeCamera>> range_;    // per sensor (null for stereo)
  std::vector<std::unique_ptr<StereoCamera>> stereo_;  // per sensor (null for range)
  std::vector<CameraRays> centre_rays_;
  std::vector<StereoCamera::Scratch> stereo_scratch_;
  std::vector<RangeCamera::Scratch> range_scratch_;
  std::vector<StrayLight> stray_;
  std::vector<DepthFrame> frames_;        // latest rendered frame per sensor
  std::vector<FrameTruth> frame_truth_;   // its truth
  std::vector<int64_t> frame_index_;      // its index (-1: none)
  GroundTruth truth_;
  int cycle_ = 0;
};

}  // namespace cellguard::sim
