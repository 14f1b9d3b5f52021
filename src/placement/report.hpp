#pragma once
// The placement report: statistics, single-fault view, pictures, CSV and a markdown summary.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "placement/coverage.hpp"
#include "placement/evaluate.hpp"

namespace cellguard::placement {

struct PlacementReport {
  std::string name;                       // workcell / scenario name
  std::vector<SensorView> sensors;
  std::vector<double> sample_times_s;     // robot pose samples
  LayoutObservations observations;
  CoverageStats stats;
  std::vector<SensorContribution> faults;  // one per sensor
  Grid<uint8_t> min_count;                 // per voxel, kNotInDomain where robots always are
};

PlacementReport make_report(std::string name, const SceneAtSample& scene_at, const StaticAnalysis& statics,
                            std::span<const SensorView> sensors, std::span<const RobotSample> samples,
                            std::vector<double> sample_times_s, const EvaluateOptions& options = {});

// Markdown: the statistics table and the single-fault table.
std::string summary_markdown(const PlacementReport& report);
// metric,value rows, then per-sensor fault rows (sensor,metric,value).
void write_stats_csv(const std::filesystem::path& file, const PlacementReport& report);

// The heights of the default slices.
inline constexpr double kSliceHeights_m[] = {0.1, 0.5, 1.0, 1.5};

// Writes slice_<h>m.png for each height, top_worst.png (the slice at worst_height_m) and
// top_lowest.png (per column the lowest count over 0.1-1.8 m); returns the files written.
// dir must exist.
std::vector<std::filesystem::path> write_pictures(const std::filesystem::path& dir, const PlacementReport& report,
                                                  std::span<const double> heights_m = kSliceHeights_m);

// The height (voxel layer centre) whose layer holds the most unobserved accessible volume.
double worst_height_m(const PlacementReport& report);

}  // namespace cellguard::placement
