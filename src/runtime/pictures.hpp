#pragma once
// Pictures of a run, because people would rather look than read:
//  - a Fig. 1-style sensor view: the sensor's intensity image with each robot's danger zone
//    (red), warning zone (orange) and the people's safety zones (green) projected into it,
//    and the zones' intersections circled;
//  - a top-down map: static background, robots, observed and unobserved foreground, zones;
//  - a timeline: each robot's command and separation distance over the run.
#include <filesystem>
#include <vector>

#include "core/image.hpp"
#include "runtime/pipeline.hpp"

namespace cellguard::runtime {

struct TimelineSample {
  double time_s = 0;
  std::vector<int> command;          // per robot: 0 run, 1 slow, 2 halt
  std::vector<double> separation_m;  // per robot, NaN: nobody
};

class Pictures {
 public:
  // sensor: which sensor's view to draw (an index into the workcell's sensors).
  Pictures(const Pipeline& pipeline, int sensor);

  // The Fig. 1-style view of this cycle (frame: that sensor's latest frame, may lack intensity).
  Image<Rgb8> sensor_view(const SafetyCycle& cycle, const DepthFrame* frame, const CycleReport& report);
  // Top-down map of this cycle.
  Image<Rgb8> top_view(const SafetyCycle& cycle, const CycleReport& report);
  void write_cycle(const std::filesystem::path& dir, const std::string& stem, const SafetyCycle& cycle,
                   const DepthFrame* frame, const CycleReport& report);
  static void write_timeline(const std::filesystem::path& file, const WorkcellConfig& cfg,
                             const std::vector<TimelineSample>& samples, double warning_distance_m);

 private:
  void splat(const BitGrid& zone, Image<uint8_t>& mask) const;
  bool project(const Vec3d& p_world, Vec2d& uv, double& depth_m) const;

  const Pipeline& p_;
  int sensor_;
  BitGrid safety_;
  BitGrid hidden_in_danger_;  // top view scratch
};

}  // namespace cellguard::runtime
