#include "people/components.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>

#include "people/row_bits.hpp"

namespace cellguard::people {
namespace {

void check_inputs(const BitGrid& foreground, const BitGrid& observed, int connectivity) {
  if (connectivity != 6 && connectivity != 18 && connectivity != 26)
    throw std::invalid_argument("find_components: connectivity must be 6, 18 or 26");
  if (foreground.geometry() != observed.geometry())
    throw std::invalid_argument("find_components: foreground and observed grids differ in geometry");
}

// Appends the maximal runs of set bits of one row; a run may span several words.
void append_row_runs(const uint64_t* row, int words, int y, int z, std::vector<VoxelRun>& runs) {
  int open_x0 = -1;  // start of a run still open at the end of the previous word
  for (int w = 0; w < words; ++w) {
    uint64_t bits = row[w];
    const int base = w * 64;
    if (open_x0 >= 0) {
      const int ones = std::countr_one(bits);
      if (ones == 64) continue;
      runs.push_back({open_x0, base + ones - 1, y, z});
      open_x0 = -1;
      bits &= ~((1ull << ones) - 1);
    }
    while (bits) {
      const int s = std::countr_zero(bits);
      const int ones = std::countr_one(bits >> s);
      if (s + ones == 64) {
        open_x0 = base + s;
        break;
      }
      runs.push_back({base + s, base + s + ones - 1, y, z});
      bits &= ~(((1ull << ones) - 1) << s);
    }
  }
  if (open_x0 >= 0) runs.push_back({open_x0, words * 64 - 1, y, z});
}

int32_t find_root(std::vector<int32_t>& parent, int32_t i) {
  while (parent[size_t(i)] != i) {
    parent[size_t(i)] = parent[size_t(parent[size_t(i)])];  // path halving
    i = parent[size_t(i)];
  }
  return i;
}

// Links the larger root under the smaller, so every parent index is <= its child's and
// a component's root is its first run in memory order.
void unite(std::vector<int32_t>& parent, int32_t a, int32_t b) {
  a = find_root(parent, a);
  b = find_root(parent, b);
  if (a == b) return;
  if (a < b) parent[size_t(b)] = a;
  else parent[size_t(a)] = b;
}

// Unites the runs of the current row with those of a neighbour row that touch them;
// `reach` is 1 when x-diagonal neighbours count, else 0.
void merge_rows(const std::vector<VoxelRun>& runs, std::vector<int32_t>& parent, int32_t c0, int32_t c1,
                int32_t n0, int32_t n1, int reach) {
  int32_t i = c0, j = n0;
  while (i < c1 && j < n1) {
    const VoxelRun& a = runs[size_t(i)];
    const VoxelRun& b = runs[size_t(j)];
    if (a.x1 + reach < b.x0) {
      ++i;
    } else if (b.x1 + reach < a.x0) {
      ++j;
    } else {
      unite(parent, i, j);
      if (a.x1 < b.x1) ++i;
      else ++j;
    }
  }
}

struct NeighbourRow {
  int dy, dz, reach;
};

// Previously scanned rows adjacent to row (y, z) for each connectivity.
int neighbour_rows(int connectivity, NeighbourRow (&rows)[4]) {
  if (connectivity == 6) {
    rows[0] = {-1, 0, 0};
    rows[1] = {0, -1, 0};
    return 2;
  }
  const int diag = connectivity == 26 ? 1 : 0;  // 18: no x offset when both y and z differ
  rows[0] = {-1, 0, 1};
  rows[1] = {0, -1, 1};
  rows[2] = {-1, -1, diag};
  rows[3] = {1, -1, diag};
  return 4;
}

void extract_runs(const BitGrid& fg, ComponentBuffers& b) {
  const GridGeometry& g = fg.geometry();
  const int ny = g.ny(), nz = g.nz();
  b.runs.clear();
  b.row_first_run.resize(size_t(ny) * nz + 1);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y) {
      b.row_first_run[size_t(y) + size_t(ny) * z] = int32_t(b.runs.size());
      append_row_runs(fg.row(y, z), fg.words_per_row(), y, z, b.runs);
    }
  b.row_first_run.back() = int32_t(b.runs.size());
}

void link_runs(const GridGeometry& g, int connectivity, ComponentBuffers& b) {
  const int ny = g.ny(), nz = g.nz();
  const int32_t n = int32_t(b.runs.size());
  b.parent.resize(size_t(n));
  for (int32_t i = 0; i < n; ++i) b.parent[size_t(i)] = i;
  NeighbourRow nb[4];
  const int nb_count = neighbour_rows(connectivity, nb);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y) {
      const size_t r = size_t(y) + size_t(ny) * z;
      const int32_t c0 = b.row_first_run[r], c1 = b.row_first_run[r + 1];
      if (c0 == c1) continue;
      for (int k = 0; k < nb_count; ++k) {
        const int yy = y + nb[k].dy, zz = z + nb[k].dz;
        if (yy < 0 || yy >= ny || zz < 0) continue;
        const size_t rr = size_t(yy) + size_t(ny) * zz;
        merge_rows(b.runs, b.parent, c0, c1, b.row_first_run[rr], b.row_first_run[rr + 1], nb[k].reach);
      }
    }
}

// Resolves roots and accumulates per-component statistics (before the N_p filter).
void gather_stats(const BitGrid& observed, ComponentBuffers& b) {
  const int32_t n = int32_t(b.runs.size());
  b.root_component.resize(size_t(n));
  b.run_label.resize(size_t(n));
  b.all_components.clear();
  b.coord_sums.clear();  // x, y, z sums per component
  for (int32_t i = 0; i < n; ++i) {
    int32_t& p = b.parent[size_t(i)];
    if (p != i) p = b.parent[size_t(p)];  // parent < i is already resolved to its root
    const VoxelRun& run = b.runs[size_t(i)];
    if (p == i) {
      b.root_component[size_t(i)] = int32_t(b.all_components.size());
      Component c;
      c.bbox_min = {run.x0, run.y, run.z};
      c.bbox_max = {run.x1, run.y, run.z};
      b.all_components.push_back(c);
      b.coord_sums.insert(b.coord_sums.end(), {0, 0, 0});
    }
    const int32_t k = b.root_component[size_t(p)];
    b.run_label[size_t(i)] = k;
    Component& c = b.all_components[size_t(k)];
    const int64_t len = run.length();
    c.voxel_count += len;
    c.observed_voxels += count_bits(observed.row(run.y, run.z), run.x0, run.x1);
    c.bbox_min = c.bbox_min.cwiseMin(Vec3i(run.x0, run.y, run.z));
    c.bbox_max = c.bbox_max.cwiseMax(Vec3i(run.x1, run.y, run.z));
    int64_t* sum = &b.coord_sums[size_t(k) * 3];
    sum[0] += (int64_t(run.x0) + run.x1) * len / 2;
    sum[1] += int64_t(run.y) * len;
    sum[2] += int64_t(run.z) * len;
  }
}

void filter_and_number(const GridGeometry& g, int min_blob_voxels, ComponentBuffers& b,
                       std::vector<Component>& out) {
  out.clear();
  // Reuse root_component as the map from pre-filter index to final id.
  std::vector<int32_t>& remap = b.root_component;
  for (size_t k = 0; k < b.all_components.size(); ++k) {
    Component& c = b.all_components[k];
    if (c.voxel_count < min_blob_voxels) {
      remap[k] = kNoLabel;
      continue;
    }
    c.id = int(out.size());
    c.unobserved_voxels = c.voxel_count - c.observed_voxels;
    const int64_t* sum = &b.coord_sums[k * 3];
    const Vec3d mean_vox = Vec3d(double(sum[0]), double(sum[1]), double(sum[2])) / double(c.voxel_count);
    c.centroid_m = g.origin_m() + (mean_vox + Vec3d::Constant(0.5)) * g.voxel_size_m();
    remap[k] = c.id;
    out.push_back(c);
  }
  for (int32_t& label : b.run_label) label = remap[size_t(label)];
}

void group_runs(ComponentBuffers& b, size_t component_count) {
  b.component_run_begin.assign(component_count + 1, 0);
  for (int32_t label : b.run_label)
    if (label != kNoLabel) ++b.component_run_begin[size_t(label) + 1];
  for (size_t c = 0; c < component_count; ++c) b.component_run_begin[c + 1] += b.component_run_begin[c];
  b.component_runs.resize(size_t(b.component_run_begin.back()));
  b.cursor.assign(b.component_run_begin.begin(), b.component_run_begin.end() - 1);
  for (size_t i = 0; i < b.run_label.size(); ++i) {
    const int32_t label = b.run_label[i];
    if (label != kNoLabel) b.component_runs[size_t(b.cursor[size_t(label)]++)] = int32_t(i);
  }
}

// Writes each labelled run's id into the dense grid, or kNoLabel when `erase`.
void paint_labels(ComponentBuffers& b, bool erase) {
  const GridGeometry& g = b.labels.geometry();
  for (size_t i = 0; i < b.runs.size(); ++i) {
    if (b.run_label[i] == kNoLabel) continue;
    const VoxelRun& r = b.runs[i];
    int32_t* dst = b.labels.data() + g.index(r.x0, r.y, r.z);
    std::fill(dst, dst + r.length(), erase ? kNoLabel : b.run_label[i]);
  }
}

}  // namespace

void find_components(const BitGrid& foreground, const BitGrid& observed, int connectivity,
                     int min_blob_voxels, ComponentBuffers& buffers, std::vector<Component>& out) {
  check_inputs(foreground, observed, connectivity);
  const GridGeometry& g = foreground.geometry();
  if (buffers.labels.geometry() != g || buffers.labels.size() != g.voxel_count()) {
    buffers.labels = Grid<int32_t>(g, kNoLabel);
    buffers.runs.clear();
    buffers.run_label.clear();
  } else {
    paint_labels(buffers, true);  // erase last cycle's labels only
  }
  extract_runs(foreground, buffers);
  link_runs(g, connectivity, buffers);
  gather_stats(observed, buffers);
  filter_and_number(g, min_blob_voxels, buffers, out);
  group_runs(buffers, out.size());
  paint_labels(buffers, false);
}

}  // namespace cellguard::people
