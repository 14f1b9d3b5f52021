#pragma once
// The paper's fused-grid accuracy measure (§IV-B), exactly as written there:
//   Dist(v, G)       = min over v' in G of the Euclidean distance between voxel indices
//   Score(v, G)      = exp(ln(0.95) · Dist(v, G)^4)     (one voxel off scores 0.95)
//   Acc(G1 -> G2)    = Σ_{v in G1} Score(v, G2) / |G1|
//   false positives  = 1 - Acc(G_sensor -> G_model)
//   false negatives  = 1 - Acc(G_model -> G_sensor)
// Conventions for empty sets (the paper does not need them): Acc(∅ -> G) = 1 (no voxel can
// be wrong), Acc(G -> ∅) = 0 for non-empty G (every voxel is infinitely far).
#include <span>
#include <vector>

#include "core/bit_grid.hpp"
#include "core/geometry.hpp"

namespace cellguard::eval {

double paper_score(double dist_vox);

// Exact squared distances (voxel units) from each voxel of `from` to the nearest voxel of
// `to`, through an exact Euclidean distance transform (separable squared-distance passes,
// Felzenszwalb & Huttenlocher) over the bounding box of both sets. Empty `to`: +inf.
std::vector<double> nearest_dist2(std::span<const Vec3i> from, std::span<const Vec3i> to);
// Reference twin: brute force over every pair.
std::vector<double> nearest_dist2_reference(std::span<const Vec3i> from, std::span<const Vec3i> to);

double accuracy(std::span<const Vec3i> from, std::span<const Vec3i> to);
double accuracy_reference(std::span<const Vec3i> from, std::span<const Vec3i> to);

struct FpFn {
  double false_positive = 0.0;  // 1 - Acc(sensor -> model)
  double false_negative = 0.0;  // 1 - Acc(model -> sensor)
  int64_t sensor_voxels = 0;
  int64_t model_voxels = 0;
};
FpFn paper_fp_fn(std::span<const Vec3i> sensor, std::span<const Vec3i> model);

// The voxels of a grid as a list (memory order).
std::vector<Vec3i> voxels_of(const BitGrid& grid);

}  // namespace cellguard::eval
