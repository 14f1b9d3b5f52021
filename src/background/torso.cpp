#include "background/torso.hpp"

#include <cmath>
#include <cstdlib>
#include <deque>
#include <vector>

#include "background/accessibility.hpp"
#include "background/dilation.hpp"

namespace cellguard::background {

namespace {

// A path of length L joins voxels at most floor(L / voxel) + 1 26-connected steps apart
// (each step advances the Chebyshev distance by at most one voxel); the first is the core.
int torso_steps(double reach_m, double voxel_m) { return int(std::floor(reach_m / voxel_m + 1e-9)) + 1; }

// The highest layer a torso centre may lie in: its lower face at most max_torso_height_m
// above the floor (the volume's bottom face).
int torso_top_layer(double height_m, double voxel_m) { return int(std::floor(height_m / voxel_m + 1e-9)); }

}  // namespace

int torso_core_half_size(double min_torso_diameter_m, double voxel_m) {
  if (!(min_torso_diameter_m > 0) || !(voxel_m > 0)) return 0;
  return int(std::floor(min_torso_diameter_m / (2.0 * std::sqrt(3.0) * voxel_m) + 1e-9));
}

TorsoFilter::TorsoFilter(const GridGeometry& geometry, const PeopleConfig& people,
                         std::span<const AccessFace> access_faces)
    : geometry_(geometry),
      m_(torso_core_half_size(people.min_torso_diameter_m, geometry.voxel_size_m())),
      steps_(torso_steps(people.max_torso_reach_m, geometry.voxel_size_m())),
      top_core_layer_(torso_top_layer(people.max_torso_height_m, geometry.voxel_size_m())),
      possible_(geometry), not_possible_(geometry), tmp_(geometry), cores_(geometry), remaining_(geometry),
      face_layers_(geometry),
      growth_(geometry) {
  mark_face_layers(access_faces, face_layers_);
}

void TorsoFilter::apply(const BitGrid& observed, const BitGrid& feet, BitGrid& unobserved) {
  if (m_ == 0) return;  // every possible voxel is a core
  possible_.copy_from(observed);
  possible_ |= unobserved;
  // Cores: possible voxels whose whole (2m + 1)^3 block is possible, i.e. not within m
  // (Chebyshev) of a voxel that is not (erosion = complement of the dilated complement).
  not_possible_.copy_from(possible_);
  not_possible_.invert();
  dilate_cube(not_possible_, m_, tmp_, cores_);
  cores_.invert();
  cores_.clear_layers(top_core_layer_ + 1, geometry_.nz());  // no torso centre higher up
  // Grounded: a torso centre is joined to one of its feet by a path through the body no
  // longer than the reach bound, so it lies that close to a possible foot.
  tmp_.copy_from(feet);
  tmp_ &= possible_;
  remaining_.copy_from(possible_);
  remaining_.and_not(tmp_);
  growth_.grow(tmp_, remaining_, steps_ - 1);
  not_possible_.copy_from(possible_);  // reused: the voxels within reach of a foot
  not_possible_.and_not(remaining_);
  cores_ &= not_possible_;
  // Seeds: the cores and, for people standing outside, the possible access-face layers.
  tmp_.copy_from(face_layers_);
  tmp_ &= possible_;
  cores_ |= tmp_;
  remaining_.copy_from(possible_);
  remaining_.and_not(cores_);
  static const double arm = std::getenv("CG_ARM") ? std::atof(std::getenv("CG_ARM")) : 0.0;
  if (arm > 0) {
    const int arm_steps = torso_steps(arm, geometry_.voxel_size_m());
    growth_.grow(cores_, remaining_, arm_steps - 1);
    tmp_.copy_from(possible_);  // reached within the arm's reach: kept at every height
    tmp_.and_not(remaining_);
    not_possible_.copy_from(tmp_);
    growth_.grow(not_possible_, remaining_, steps_ - arm_steps);
    possible_.and_not(remaining_);
    const int low = int(std::floor(0.75 / geometry_.voxel_size_m()));
    possible_.clear_layers(low + 1, geometry_.nz());
    possible_ |= tmp_;
    unobserved &= possible_;
    return;
  }
  growth_.grow(cores_, remaining_, steps_ - 1);
  // Kept: seeds, and the possible voxels the growth reached (taken out of remaining_).
  possible_.and_not(remaining_);
  unobserved &= possible_;
}

void torso_filter_reference(const BitGrid& observed, const PeopleConfig& people,
                            std::span<const AccessFace> access_faces, BitGrid& unobserved) {
  const GridGeometry& g = unobserved.geometry();
  const int m = torso_core_half_size(people.min_torso_diameter_m, g.voxel_size_m());
  if (m == 0) return;
  const int steps = torso_steps(people.max_torso_reach_m, g.voxel_size_m());
  auto possible = [&](int x, int y, int z) {
    if (!g.contains(x, y, z)) return true;  // outside the grid: conservative
    return observed.test(x, y, z) || unobserved.test(x, y, z);
  };
  const int top = torso_top_layer(people.max_torso_height_m, g.voxel_size_m());
  auto is_core = [&](int x, int y, int z) {
    if (z > top) return false;
    for (int dz = -m; dz <= m; ++dz)
      for (int dy = -m; dy <= m; ++dy)
        for (int dx = -m; dx <= m; ++dx)
          if (!possible(x + dx, y + dy, z + dz)) return false;
    return true;
  };
  BitGrid faces(g);
  mark_face_layers(access_faces, faces);
  std::vector<int> dist(size_t(g.voxel_count()), -1);
  std::deque<Vec3i> queue;
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x)
        if (possible(x, y, z) && (is_core(x, y, z) || faces.test(x, y, z))) {
          dist[size_t(g.index(x, y, z))] = 1;
          queue.push_back(Vec3i(x, y, z));
        }
  BitGrid out(g);
  while (!queue.empty()) {
    const Vec3i v = queue.front();
    queue.pop_front();
    if (unobserved.test(v)) out.set(v);
    const int d = dist[size_t(g.index(v))];
    if (d >= steps) continue;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Vec3i n = v + Vec3i(dx, dy, dz);
          if (!g.contains(n) || !possible(n.x(), n.y(), n.z()) || dist[size_t(g.index(n))] >= 0) continue;
          dist[size_t(g.index(n))] = d + 1;
          queue.push_back(n);
        }
  }
  unobserved = out;
}

}  // namespace cellguard::background
