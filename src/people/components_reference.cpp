// The obviously-correct twin of find_components(): voxel-by-voxel breadth-first search.
#include <stdexcept>

#include "people/components.hpp"

namespace cellguard::people {
namespace {

std::vector<Vec3i> neighbour_offsets(int connectivity) {
  std::vector<Vec3i> offsets;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nonzero = (dx != 0) + (dy != 0) + (dz != 0);
        if (nonzero == 0) continue;
        if (connectivity == 6 && nonzero > 1) continue;
        if (connectivity == 18 && nonzero > 2) continue;
        offsets.emplace_back(dx, dy, dz);
      }
  return offsets;
}

}  // namespace

void find_components_reference(const BitGrid& foreground, const BitGrid& observed, int connectivity,
                               int min_blob_voxels, Grid<int32_t>& labels, std::vector<Component>& out) {
  if (connectivity != 6 && connectivity != 18 && connectivity != 26)
    throw std::invalid_argument("find_components_reference: connectivity must be 6, 18 or 26");
  const GridGeometry& g = foreground.geometry();
  const std::vector<Vec3i> offsets = neighbour_offsets(connectivity);
  labels = Grid<int32_t>(g, kNoLabel);
  std::vector<uint8_t> visited(size_t(g.voxel_count()), 0);
  std::vector<Vec3i> queue;
  out.clear();
  for (int64_t start = 0; start < g.voxel_count(); ++start) {
    const Vec3i s = g.coords(start);
    if (visited[size_t(start)] || !foreground.test(s)) continue;
    queue.assign(1, s);
    visited[size_t(start)] = 1;
    for (size_t head = 0; head < queue.size(); ++head) {
      for (const Vec3i& d : offsets) {
        const Vec3i n = queue[head] + d;
        if (!g.contains(n) || visited[size_t(g.index(n))] || !foreground.test(n)) continue;
        visited[size_t(g.index(n))] = 1;
        queue.push_back(n);
      }
    }
    if (int64_t(queue.size()) < min_blob_voxels) continue;
    Component c;
    c.id = int(out.size());
    c.bbox_min = c.bbox_max = s;
    Vec3d sum = Vec3d::Zero();
    for (const Vec3i& v : queue) {
      labels.at(v) = c.id;
      ++c.voxel_count;
      if (observed.test(v)) ++c.observed_voxels;
      c.bbox_min = c.bbox_min.cwiseMin(v);
      c.bbox_max = c.bbox_max.cwiseMax(v);
      sum += v.cast<double>();
    }
    c.unobserved_voxels = c.voxel_count - c.observed_voxels;
    c.centroid_m = g.origin_m() + (sum / double(c.voxel_count) + Vec3d::Constant(0.5)) * g.voxel_size_m();
    out.push_back(c);
  }
}

}  // namespace cellguard::people
