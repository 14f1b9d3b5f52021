#pragma once
// The stages of fuse(), each a free function over the model and the caller's buffers.
// `active` lists the sensors integrated this cycle (frames present and well-formed).
#include <span>

#include "fusion/fused_grid.hpp"
#include "sensors/depth_frame.hpp"

namespace cellguard::fusion::internal {

// Mixed-pixel filter (range cameras), rectification (distorted lenses), per-pixel free /
// occupied limits d -+ band(d) and their min / max pyramids.
// avx2: the per-pixel loops in AVX2 where the CPU has it (same bits; false runs their twins).
void preprocess(const SensorFusionModel& sensor, const DepthFrame& frame, SensorBuffers& buf, bool avx2 = true);

// The static per-sensor tables of the projective integrator (built by FusionModel).
ProjectiveView projective_view(const FusionModel& model, int sensor);

struct ProjectiveOptions {
  // Classify whole blocks when their footprint decides them (the fast path); false runs
  // the per-voxel rule everywhere (the simple twin the tests compare against).
  bool block_shortcuts = true;
  // The fast kernels (static per-sensor view, rows of voxels, branch-free footprint rule);
  // false runs their simple twins, which give the same bits (tests compare them).
  bool fast_kernels = true;
  // With the fast kernels, the AVX2 per-voxel pass where the CPU has AVX2 (same bits; false
  // runs the SSE pass, which every x86-64-v2 CPU has).
  bool avx2 = true;
};
void integrate_projective(const FusionModel& model, std::span<const int> active, FusionBuffers& buffers,
                          const ProjectiveOptions& options = {});

// The paper's method and the reference: a 3D DDA along every valid pixel's ray.
void integrate_raycast(const FusionModel& model, std::span<const int> active, FusionBuffers& buffers);

// Sums the active sensors' evidence grids in a pairwise tree, clamps, counts observers.
void combine(const FusionModel& model, std::span<const int> active, const FusionBuffers& buffers,
             FusedGrid& out);

// The voxel traversal of integrate_raycast, exposed for tests: visits every voxel the
// segment o + t * dir, t in [t0, t1] (grid units: voxel (i,j,k) spans [i, i+1) ...) passes
// through, in order, as visit(x, y, z, t_in, t_out) with the segment's natural entry and
// exit parameters (t_out may exceed t1 for the last voxel).
template <class F>
void traverse_voxels(const Vec3i& dims, const Vec3d& o, const Vec3d& dir, double t0, double t1, F&& visit);

}  // namespace cellguard::fusion::internal

#include "fusion/internal/traverse.inl"
