#pragma once
// `cellguard eval sensors` (paper §IV-A, Fig. 8 and 9): how well each sensor type sees a
// person, by clothing, action and orientation. Each sensor of the default workcell's two
// kinds (its range camera, its stereo camera: same intrinsics, noise and exposure) is put
// on a test bench at 1.2 m height looking at a person 3.5 m away; the simulator renders
// frames at random times in the action with per-frame noise seeds, and its ground-truth
// labels say which pixels are the person (the paper labelled them by hand).
#include <filesystem>
#include <string>
#include <vector>

#include "core/image.hpp"
#include "core/workcell_config.hpp"
#include "eval/missed_pixels.hpp"
#include "eval/output.hpp"
#include "sim/human.hpp"

namespace cellguard::eval {

struct SensorEvalOptions {
  bool quick = false;
  uint64_t seed = 1;
  int repetitions = 0;                   // frames per case; 0: 2 quick, 12 full
  std::vector<sim::Action> actions;      // empty: the paper's seven
  std::vector<std::string> clothing;     // empty: camouflage, navy_uniform, all_black
  bool both_orientations = true;         // false: facing the sensor only
  double distance_m = 3.5;               // sensor to person
};

struct SensorCase {
  Modality modality = Modality::range;
  std::string clothing;
  sim::Action action = sim::Action::stand;
  bool facing = true;  // facing the sensor (walk/run: towards it); else perpendicular (across)
};

// One rendered frame's result.
struct SensorFrameResult {
  int case_index = 0;
  int repetition = 0;
  double time_s = 0;
  MissedPixels pixels;  // holes included
};

struct HoleStats {
  int64_t holes = 0, touching = 0, beyond_5px = 0, beyond_15px = 0, over_third_body = 0;
  int64_t missed_pixels = 0;
  // Size histogram: 1, 2-3, 4-10, 11-30, 31-100, 101-300, > 300 pixels.
  std::vector<int64_t> size_bins = std::vector<int64_t>(7, 0);
  static const std::vector<std::string>& bin_names();
  void add(const MissedPixels& frame);
};

struct SensorEvalResult {
  std::vector<SensorCase> cases;
  std::vector<SensorFrameResult> frames;
  int repetitions = 0;
  double distance_m = 0;
  // Mean and standard deviation over frames of the missed share in a region
  // (0 perimeter, 1 interior, 2 all) for the frames whose case passes the filter.
  template <class F>
  RunningStats share(int region, F&& filter) const {
    RunningStats s;
    for (const auto& f : frames) {
      if (!filter(cases[size_t(f.case_index)])) continue;
      s.add(region == 0 ? f.pixels.share_perimeter() : region == 1 ? f.pixels.share_interior() : f.pixels.share_all());
    }
    return s;
  }
  HoleStats holes(Modality m) const;
  // Fig. 9-style pictures: intensity image with the person's missed pixels in red.
  struct Overlay {
    std::string name;
    Image<Rgb8> image;
  };
  std::vector<Overlay> overlays;
};

// The bench workcell: the default workcell's first range and first stereo camera, both at
// (0, 0, 1.2) looking along +y at a person distance_m away; no robot.
WorkcellConfig sensor_bench_workcell(double distance_m);

SensorEvalResult run_sensor_eval(const SensorEvalOptions& options);
// CSV (cases, frames, holes), Fig. 8a/8b-style bar charts, Fig. 9-style overlays and
// summary.md into dir. Returns the markdown summary.
std::string write_sensor_eval(const SensorEvalResult& result, const SensorEvalOptions& options,
                              const std::filesystem::path& dir);

}  // namespace cellguard::eval
