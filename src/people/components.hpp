#pragma once
// Potential people (paper §III-F): the connected components of the foreground. Observed
// and unobserved-accessible foreground are labelled together, so a person half hidden
// behind a screen is one component. Components smaller than N_p voxels are noise and
// dropped. The labelling is run-based: x-runs are read straight off the BitGrid words and
// joined with union-find against the (up to four) previously scanned neighbour rows, so
// the work is proportional to the number of runs, not voxels, and nothing is allocated
// once the caller-owned ComponentBuffers have grown to the scene.
#include <cstdint>
#include <vector>

#include "core/bit_grid.hpp"
#include "core/geometry.hpp"
#include "core/grid.hpp"

namespace cellguard::people {

// A maximal x-run of foreground voxels in row (y, z); x0..x1 inclusive.
struct VoxelRun {
  int32_t x0 = 0, x1 = 0, y = 0, z = 0;
  int32_t length() const { return x1 - x0 + 1; }
};

struct Component {
  int id = -1;                    // index in this cycle's list; the value in the labels grid
  int track_id = -1;              // stable across cycles once Tracker::update ran; -1 before
  int64_t voxel_count = 0;
  int64_t observed_voxels = 0;    // voxels also set in `observed`
  int64_t unobserved_voxels = 0;  // the rest (accessible but unseen space)
  Vec3i bbox_min = Vec3i::Zero();  // voxel bounding box, inclusive
  Vec3i bbox_max = Vec3i::Zero();
  Vec3d centroid_m = Vec3d::Zero();  // mean of the voxel centres, world frame

  bool operator==(const Component&) const = default;
};

inline constexpr int32_t kNoLabel = -1;

// Caller-owned per-cycle state of find_components(); grows to the scene, then reused.
struct ComponentBuffers {
  // Every foreground run in memory order (z, y, x) and its component id (kNoLabel when the
  // run belongs to a dropped, too-small component). Together they are the labels in
  // run-length form.
  std::vector<VoxelRun> runs;
  std::vector<int32_t> run_label;
  // Run indices grouped by component: runs of component c are
  // component_runs[component_run_begin[c] .. component_run_begin[c + 1]).
  std::vector<int32_t> component_runs;
  std::vector<int32_t> component_run_begin;
  // Dense labels grid: component id per voxel, kNoLabel elsewhere. Kept up to date
  // incrementally (last cycle's runs are cleared), so its cost follows the foreground size.
  Grid<int32_t> labels;

  // Scratch.
  std::vector<int32_t> row_first_run;  // ny * nz + 1
  std::vector<int32_t> parent;         // union-find over runs
  std::vector<int32_t> root_component; // per root run: pre-filter index; then pre-filter -> id
  std::vector<int64_t> coord_sums;     // x, y, z voxel-coordinate sums per component
  std::vector<int32_t> cursor;
  std::vector<Component> all_components;  // before the N_p filter

  int32_t label_at(const Vec3i& v) const { return labels.at(v); }
};

// Labels the connected components of `foreground` (connectivity 6, 18 or 26) and writes
// those with at least min_blob_voxels voxels into `out`, ordered by their first voxel in
// memory order; ids are 0..out.size()-1. `observed` (same geometry) splits each count
// into observed / unobserved voxels. Throws std::invalid_argument on a bad connectivity
// or mismatched geometries (start-up errors; config validation rules them out).
void find_components(const BitGrid& foreground, const BitGrid& observed, int connectivity,
                     int min_blob_voxels, ComponentBuffers& buffers, std::vector<Component>& out);

// Reference twin: breadth-first flood fill voxel by voxel. Same output contract;
// `labels` receives the dense labels grid. Slow; for tests only.
void find_components_reference(const BitGrid& foreground, const BitGrid& observed, int connectivity,
                               int min_blob_voxels, Grid<int32_t>& labels, std::vector<Component>& out);

}  // namespace cellguard::people
