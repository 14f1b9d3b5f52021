#include "safety/voxel_set_index.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>

#include "people/row_bits.hpp"
#include "safety/safety_zone.hpp"

namespace cellguard::safety {
namespace {

constexpr int kCellShift = 3;  // 8×8×8 voxel cells

// Cube gap along one axis between voxel intervals [a0, a1] and [b0, b1].
inline int32_t interval_gap(int32_t a0, int32_t a1, int32_t b0, int32_t b1) {
  const int32_t d = std::max({b0 - a1, a0 - b1, int32_t(0)});
  return d > 1 ? d - 1 : 0;
}

inline int64_t box_gap2(const int32_t* amin, const int32_t* amax, const int32_t* bmin, const int32_t* bmax) {
  int64_t s = 0;
  for (int k = 0; k < 3; ++k) {
    const int64_t g = interval_gap(amin[k], amax[k], bmin[k], bmax[k]);
    s += g * g;
  }
  return s;
}

// Every voxel of cell `ca` of a against every voxel of cell `cb` of b.
void eval_cell_pair(const VoxelSetIndex& a, const VoxelSetIndex::Cell& ca, const VoxelSetIndex& b,
                    const VoxelSetIndex::Cell& cb, int64_t stop_at_gap2, GapQueryResult& r) {
  const int32_t* bx = b.xs();
  const int32_t* by = b.ys();
  const int32_t* bz = b.zs();
  for (int32_t i = ca.begin; i < ca.end; ++i) {
    const int32_t p[3] = {a.xs()[i], a.ys()[i], a.zs()[i]};
    if (box_gap2(p, p, cb.min, cb.max) >= r.gap2) continue;
    int32_t m = std::numeric_limits<int32_t>::max();
    for (int32_t j = cb.begin; j < cb.end; ++j) {  // vectorises: no branches, int32 lanes
      const int32_t gx = std::max(std::abs(p[0] - bx[j]) - 1, 0);
      const int32_t gy = std::max(std::abs(p[1] - by[j]) - 1, 0);
      const int32_t gz = std::max(std::abs(p[2] - bz[j]) - 1, 0);
      m = std::min(m, gx * gx + gy * gy + gz * gz);
    }
    if (m >= r.gap2) continue;
    for (int32_t j = cb.begin; j < cb.end; ++j)
      if (cube_gap2(p[0] - bx[j], p[1] - by[j], p[2] - bz[j]) == m) {
        r.gap2 = m;
        r.a = {p[0], p[1], p[2]};
        r.b = {bx[j], by[j], bz[j]};
        break;
      }
    if (r.gap2 <= stop_at_gap2) return;
  }
}

void bounding_box(const VoxelSetIndex& s, int32_t* mn, int32_t* mx) {
  for (int k = 0; k < 3; ++k) {
    mn[k] = std::numeric_limits<int32_t>::max();
    mx[k] = std::numeric_limits<int32_t>::min();
  }
  for (const VoxelSetIndex::Cell& c : s.cells())
    for (int k = 0; k < 3; ++k) {
      mn[k] = std::min(mn[k], c.min[k]);
      mx[k] = std::max(mx[k], c.max[k]);
    }
}

}  // namespace

void boundary_of(const BitGrid& in, BitGrid& out) {
  const GridGeometry& g = in.geometry();
  if (out.geometry() != g) throw std::invalid_argument("boundary_of: grids differ in geometry");
  const int words = in.words_per_row();
  const int ny = g.ny(), nz = g.nz();
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y) {
      const uint64_t* c = in.row(y, z);
      uint64_t* o = out.row(y, z);
      const uint64_t* ym = y > 0 ? in.row(y - 1, z) : nullptr;
      const uint64_t* yp = y + 1 < ny ? in.row(y + 1, z) : nullptr;
      const uint64_t* zm = z > 0 ? in.row(y, z - 1) : nullptr;
      const uint64_t* zp = z + 1 < nz ? in.row(y, z + 1) : nullptr;
      for (int w = 0; w < words; ++w) {
        const uint64_t cw = c[w];
        if (!cw) {
          o[w] = 0;
          continue;
        }
        const uint64_t left = (cw << 1) | (w > 0 ? c[w - 1] >> 63 : 0);            // voxel x-1 set
        const uint64_t right = (cw >> 1) | (w + 1 < words ? c[w + 1] << 63 : 0);   // voxel x+1 set
        uint64_t interior = cw & left & right;
        interior &= ym ? ym[w] : 0;
        interior &= yp ? yp[w] : 0;
        interior &= zm ? zm[w] : 0;
        interior &= zp ? zp[w] : 0;
        o[w] = cw & ~interior;
      }
    }
}

void VoxelSetIndex::clear() {
  in_x_.clear();
  in_y_.clear();
  in_z_.clear();
  xs_.clear();
  ys_.clear();
  zs_.clear();
  cells_.clear();
}

void VoxelSetIndex::build_from_grid(const BitGrid& boundary) {
  clear();
  boundary.for_each_set([&](int x, int y, int z) { add(x, y, z); });
  bucket();
}

void VoxelSetIndex::build_from_component(const people::ComponentBuffers& components, int component_id,
                                         const BitGrid& foreground_boundary) {
  clear();
  const int32_t begin = components.component_run_begin[size_t(component_id)];
  const int32_t end = components.component_run_begin[size_t(component_id) + 1];
  for (int32_t k = begin; k < end; ++k) {
    const people::VoxelRun& r = components.runs[size_t(components.component_runs[size_t(k)])];
    const uint64_t* row = foreground_boundary.row(r.y, r.z);
    for (int w = r.x0 >> 6; w <= r.x1 >> 6; ++w) {
      uint64_t bits = row[w];
      if (w == r.x0 >> 6) bits &= people::bit_span_mask(r.x0 & 63, 63);
      if (w == r.x1 >> 6) bits &= people::bit_span_mask(0, r.x1 & 63);
      while (bits) {
        add(w * 64 + std::countr_zero(bits), r.y, r.z);
        bits &= bits - 1;
      }
    }
  }
  bucket();
}

void VoxelSetIndex::bucket() {
  const size_t n = in_x_.size();
  xs_.resize(n);
  ys_.resize(n);
  zs_.resize(n);
  cells_.clear();
  if (n == 0) return;
  int32_t cmin[3] = {in_x_[0] >> kCellShift, in_y_[0] >> kCellShift, in_z_[0] >> kCellShift};
  int32_t cmax[3] = {cmin[0], cmin[1], cmin[2]};
  for (size_t i = 0; i < n; ++i) {
    const int32_t c[3] = {in_x_[i] >> kCellShift, in_y_[i] >> kCellShift, in_z_[i] >> kCellShift};
    for (int k = 0; k < 3; ++k) {
      cmin[k] = std::min(cmin[k], c[k]);
      cmax[k] = std::max(cmax[k], c[k]);
    }
  }
  const int64_t dx = cmax[0] - cmin[0] + 1, dy = cmax[1] - cmin[1] + 1, dz = cmax[2] - cmin[2] + 1;
  const size_t ncells = size_t(dx * dy * dz);
  cell_of_.resize(n);
  cell_start_.assign(ncells + 1, 0);
  for (size_t i = 0; i < n; ++i) {
    const int64_t c = ((in_x_[i] >> kCellShift) - cmin[0]) +
                      dx * (((in_y_[i] >> kCellShift) - cmin[1]) + dy * ((in_z_[i] >> kCellShift) - cmin[2]));
    cell_of_[i] = int32_t(c);
    ++cell_start_[size_t(c) + 1];
  }
  for (size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  for (size_t c = 0; c < ncells; ++c) {
    if (cell_start_[c] == cell_start_[c + 1]) continue;
    cells_.push_back({{0, 0, 0}, {0, 0, 0}, cell_start_[c], cell_start_[c + 1]});
  }
  // Scatter (cell_start_ becomes each cell's write cursor, ending at the next cell's start).
  for (size_t i = 0; i < n; ++i) {
    const int32_t dst = cell_start_[size_t(cell_of_[i])]++;
    xs_[size_t(dst)] = in_x_[i];
    ys_[size_t(dst)] = in_y_[i];
    zs_[size_t(dst)] = in_z_[i];
  }
  for (Cell& c : cells_) {
    c.min[0] = c.max[0] = xs_[size_t(c.begin)];
    c.min[1] = c.max[1] = ys_[size_t(c.begin)];
    c.min[2] = c.max[2] = zs_[size_t(c.begin)];
    for (int32_t i = c.begin + 1; i < c.end; ++i) {
      const int32_t v[3] = {xs_[size_t(i)], ys_[size_t(i)], zs_[size_t(i)]};
      for (int k = 0; k < 3; ++k) {
        c.min[k] = std::min(c.min[k], v[k]);
        c.max[k] = std::max(c.max[k], v[k]);
      }
    }
  }
}

GapQueryResult min_cube_gap(const VoxelSetIndex& a, const VoxelSetIndex& b, GapQueryScratch& scratch,
                            int64_t stop_at_gap2) {
  GapQueryResult r;
  if (a.empty() || b.empty()) return r;
  int32_t amin[3], amax[3];
  bounding_box(a, amin, amax);
  // b's cells by their bound to a's whole box, closest first: the first ones give a
  // tight upper bound quickly, and the loop ends at the first cell that cannot beat it.
  scratch.pairs.clear();
  for (size_t ib = 0; ib < b.cells().size(); ++ib) {
    const VoxelSetIndex::Cell& cb = b.cells()[ib];
    scratch.pairs.push_back({box_gap2(amin, amax, cb.min, cb.max), -1, int32_t(ib)});
  }
  std::sort(scratch.pairs.begin(), scratch.pairs.end(),
            [](const GapQueryScratch::CellPair& p, const GapQueryScratch::CellPair& q) {
              return p.bound2 != q.bound2 ? p.bound2 < q.bound2 : p.b < q.b;
            });
  for (const GapQueryScratch::CellPair& p : scratch.pairs) {
    if (p.bound2 >= r.gap2) break;
    const VoxelSetIndex::Cell& cb = b.cells()[size_t(p.b)];
    for (const VoxelSetIndex::Cell& ca : a.cells()) {
      if (box_gap2(ca.min, ca.max, cb.min, cb.max) >= r.gap2) continue;
      eval_cell_pair(a, ca, b, cb, stop_at_gap2, r);
      if (r.gap2 <= stop_at_gap2) return r;
    }
  }
  return r;
}

GapQueryResult min_cube_gap_reference(const std::vector<Vec3i>& a, const std::vector<Vec3i>& b) {
  GapQueryResult r;
  for (const Vec3i& p : a)
    for (const Vec3i& q : b) {
      const int64_t d2 = cube_gap2(p.x() - q.x(), p.y() - q.y(), p.z() - q.z());
      if (d2 < r.gap2) {
        r.gap2 = d2;
        r.a = p;
        r.b = q;
      }
    }
  return r;
}

}  // namespace cellguard::safety
