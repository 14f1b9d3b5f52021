#pragma once
// Pictures of a run, because people would rather look than read:
//  - a Fig. 1-style sensor view: the sensor's intensity image with each robot's danger zone
//    (red), warning zone (orange), the safety zones around the people seen (green) and the
//    unseen space inside a danger zone (purple) projected into it, and contacts circled;
//  - a top-down map: unobserved space, zones, static scene, robots, people seen, a legend;
//  - a timeline: each robot's command and separation distance over the run.
#include <filesystem>
#include <memory>
#include <vector>

#include "background/dilation.hpp"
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
  const BitGrid& unseen_in_danger(const SafetyCycle& cycle);  // into hidden_in_danger_
  bool project(const Vec3d& p_world, Vec2d& uv, double& depth_m) const;

  const Pipeline& p_;
  int sensor_;
  BitGrid safety_;
  BitGrid hidden_in_danger_, seen_people_;  // scratch
  std::unique_ptr<background::BallDilator> safety_dilator_;  // safety radius, made on first use
};

}  // namespace cellguard::runtime
