#pragma once
// --suggest N: a search for the N-sensor layout that maximises the robots' warning zones
// seen by >= 2 sensors without losing single coverage (LayoutScore), over candidate
// mounts on the frame's top corners and edges, aimed at the robots' workspace. Greedy
// selection, then local improvement (swap one sensor for another candidate while it
// helps), started from the greedy layout and from the current layout; the better wins.
// One sensor per mount.
#include <span>
#include <string>
#include <vector>

#include "placement/evaluate.hpp"

namespace cellguard::placement {

struct SuggestOptions {
  int sensors = 4;              // N
  double spacing_m = 0.5;       // between mounts along a top edge (corners always included)
  double inset_m = 0.05;        // mounts this far inside the frame's vertical faces
  double below_top_m = 0.02;    // and this far below the monitored box's top, unless:
  // Mount height; 0 = the height of the workcell's highest sensor (the frame's top bars,
  // which may lie above the monitored box), or the box top minus below_top_m without sensors.
  double mount_height_m = 0.0;
  int max_passes = 4;           // local improvement passes
  // Search rendering: rays at most one voxel apart (the final layout is re-evaluated with
  // the report's default, half a voxel).
  double search_ray_spacing_voxels = 1.0;
};

// A candidate: a sensor of one of the workcell's models at a mount, looking at a target.
struct Candidate {
  SensorConfig sensor;  // model parameters + pose
  int model = 0;        // index into the distinct models
  Vec3d eye_m = Vec3d::Zero();
  Vec3d target_m = Vec3d::Zero();
};

// The distinct sensor models of a workcell (same modality, resolution, intrinsics, ranges),
// and for each sensor its model index.
std::vector<SensorConfig> sensor_models(std::span<const SensorConfig> sensors, std::vector<int>& model_of_sensor);

// Mounts on the frame's top rectangle (corners + every spacing_m), each aimed
// at four targets around the warning zones' centre (workspace_centre_m).
std::vector<Candidate> candidate_mounts(const WorkcellConfig& workcell, std::span<const SensorConfig> models,
                                        const Vec3d& workspace_centre_m, const SuggestOptions& options);
// Centroid of the union of the samples' warning zones (the grid centre when there is none).
Vec3d workspace_centre(std::span<const RobotSample> samples, const GridGeometry& grid);

// The objective: warning-zone voxels seen by >= 2 plus those seen by >= 1 (each voxel
// counts min(count, 2)), so that redundancy is never bought by leaving warning-zone space
// unseen; ties broken by the free volume seen by >= 1.
struct LayoutScore {
  int64_t warning_ge2 = 0;  // sum over samples of warning-zone voxels seen by >= 2
  int64_t warning_ge1 = 0;  // ... seen by >= 1
  int64_t free_ge1 = 0;     // free voxels seen by >= 1 at every sample
  int64_t warning_total = 0;
  int64_t free_total = 0;
  bool operator<(const LayoutScore& o) const {
    const int64_t a = warning_ge1 + warning_ge2, b = o.warning_ge1 + o.warning_ge2;
    return a != b ? a < b : free_ge1 < o.free_ge1;
  }
  double warning_ge2_share() const { return warning_total ? double(warning_ge2) / double(warning_total) : 0.0; }
  double free_ge1_share() const { return free_total ? double(free_ge1) / double(free_total) : 0.0; }
};

struct SuggestResult {
  std::vector<Candidate> layout;
  LayoutScore score;           // of `layout` (search resolution)
  LayoutScore greedy_score;    // greedy before local improvement
  LayoutScore current_score;   // the workcell's own layout (search resolution)
  bool from_current = false;   // local improvement of the current layout won
  int candidates = 0;
  int evaluations = 0;
};

// slot_models[i]: the model of slot i (the search keeps the mix of modalities). `current`
// (may be empty) is the workcell's layout, added to the candidates and used as a seed.
SuggestResult suggest_layout(const SceneAtSample& scene_at, const StaticAnalysis& statics,
                             std::span<const RobotSample> samples, std::vector<Candidate> candidates,
                             std::span<const int> slot_models, std::span<const Candidate> current,
                             const SuggestOptions& options);

// The layout as a workcell-config `sensors:` fragment (ids <modality>_<k>).
std::string layout_yaml(std::span<const Candidate> layout);

}  // namespace cellguard::placement
