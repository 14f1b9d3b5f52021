#include "background/support.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <tuple>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "background/accessibility.hpp"
#include "background/dilation.hpp"
#include "background/internal/support_kernels.hpp"

namespace cellguard::background {

namespace {

// Voxel columns whose centres are within reach: a foot anywhere in column (fx, fy) and a body
// point anywhere in column (x, y) are at most reach apart when the columns' nearest points
// are; using the cube gap (|d| - 1 voxels per axis) keeps the test conservative.
int reach_vox(double reach_m, double voxel_m) { return int(std::floor(reach_m / voxel_m)) + 1; }

// Two points joined by a path of length L lie in voxels at most floor(L / voxel) + 1
// 26-connected steps apart (each step advances the Chebyshev distance by at most one voxel).
int body_steps(double path_m, double voxel_m) { return int(std::floor(path_m / voxel_m)) + 1; }

// The foot layers [first, end): the layers between floor_clearance_m and foot_height_m (at
// least one). The layers just above the floor hold the floor's own hit band (range noise at
// 5 m spreads floor hits several centimetres up), whose evidence is mixed and so often
// unknown everywhere. The layers above them hold every standing person's legs, and a lying
// person's body, all the same.
std::pair<int, int> foot_range(const PeopleConfig& people, const GridGeometry& g) {
  const double s = g.voxel_size_m();
  const int end = std::clamp(int(std::ceil(people.foot_height_m / s - 1e-9)), 1, g.nz());
  const int first = std::clamp(int(std::ceil(people.floor_clearance_m / s - 1e-9)), 0, end - 1);
  return {first, end};
}

// A disc of diameter >= sqrt(2) voxels contains a grid corner wherever it lies (every point
// is within sqrt(2)/2 voxels of one), so it overlaps the 2 x 2 voxels around that corner.
bool legs_rule_applies(double min_leg_diameter_m, double voxel_m) {
  return min_leg_diameter_m >= std::sqrt(2.0) * voxel_m;
}

// People may stand just outside the volume beyond an access face: every column on such a
// side face holds a possible foot for the reach disc (the foot is farther than the column, so
// this is conservative), and with z_max (people above the volume) every column does.
std::vector<uint8_t> outside_feet(std::span<const AccessFace> faces, int nx, int ny) {
  std::vector<uint8_t> foot(size_t(nx) * size_t(ny), 0);
  auto column = [&](int x) { for (int y = 0; y < ny; ++y) foot[size_t(y) * nx + x] = 1; };
  auto row = [&](int y) { std::fill_n(foot.begin() + ptrdiff_t(y) * nx, nx, uint8_t(1)); };
  for (AccessFace f : faces) switch (f) {
      case AccessFace::x_min: column(0); break;
      case AccessFace::x_max: column(nx - 1); break;
      case AccessFace::y_min: row(0); break;
      case AccessFace::y_max: row(ny - 1); break;
      case AccessFace::z_max: std::fill(foot.begin(), foot.end(), uint8_t(1)); break;
    }
  return foot;
}

// Whole-grid row passes: on the calling thread for small grids, else their layers split
// over TBB tasks (every row is written by one task: the result does not depend on the split).
template <class F>
void for_layers(int nz, int ny, int words_per_row, F&& f) {
  if (int64_t(nz) * ny * words_per_row < 32768) {
    f(0, nz);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<int>(0, nz, 4), [&](const tbb::blocked_range<int>& r) { f(r.begin(), r.end()); });
}

}  // namespace

int first_foot_layer(const PeopleConfig& people, const GridGeometry& geometry) {
  return foot_range(people, geometry).first;
}

// Possible feet: possible voxels of the foot layers; with the legs rule only those in a
// 2 x 2 block (in one layer) of possible voxels, since a leg's cross-section overlaps such
// a block and none of the voxels it overlaps is known empty. Word-parallel: per pair of rows
// (y, y + 1), a = both set, b = a ∧ (a >> 1) marks the blocks' lower-x corners, and the
// block's four voxels are b ∨ (b << 1) in both rows (padding bits are zero, so no block
// starts at the last column).
void select_feet(const BitGrid& possible, int first, int end, bool legs_rule, BitGrid& feet) {
  const GridGeometry& g = possible.geometry();
  const int W = feet.words_per_row(), ny = g.ny();
  first = std::clamp(first, 0, g.nz());
  end = std::clamp(end, first, g.nz());
  feet.clear_layers(0, first);
  feet.clear_layers(end, g.nz());
  for (int z = first; z < end; ++z) {
    if (!legs_rule) {
      for (int y = 0; y < ny; ++y) std::copy_n(possible.row(y, z), W, feet.row(y, z));
      continue;
    }
    for (int y = 0; y < ny; ++y) std::fill_n(feet.row(y, z), W, 0ull);
    for (int y = 0; y + 1 < ny; ++y) {
      const uint64_t *p0 = possible.row(y, z), *p1 = possible.row(y + 1, z);
      uint64_t *f0 = feet.row(y, z), *f1 = feet.row(y + 1, z);
      uint64_t prev_b = 0;
      for (int w = 0; w < W; ++w) {
        const uint64_t a = p0[w] & p1[w];
        const uint64_t a_next = w + 1 < W ? p0[w + 1] & p1[w + 1] : 0;
        const uint64_t b = a & ((a >> 1) | (a_next << 63));
        const uint64_t m = b | (b << 1) | (prev_b >> 63);
        prev_b = b;
        f0[w] |= m;
        f1[w] |= m;
      }
    }
  }
}

void select_feet_reference(const BitGrid& possible, int first, int end, bool legs_rule, BitGrid& feet) {
  const GridGeometry& g = possible.geometry();
  feet.clear();
  for (int z = std::max(first, 0); z < std::min(end, g.nz()); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x) {
        if (!legs_rule) {
          if (possible.test(x, y, z)) feet.set(x, y, z);
          continue;
        }
        if (y + 1 < g.ny() && x + 1 < g.nx() && possible.test(x, y, z) && possible.test(x + 1, y, z) &&
            possible.test(x, y + 1, z) && possible.test(x + 1, y + 1, z)) {
          feet.set(x, y, z);
          feet.set(x + 1, y, z);
          feet.set(x, y + 1, z);
          feet.set(x + 1, y + 1, z);
        }
      }
}

namespace {

bool within(int dx, int dy, double reach_m, double voxel_m) {
  const double gx = std::max(std::abs(dx) - 1, 0) * voxel_m, gy = std::max(std::abs(dy) - 1, 0) * voxel_m;
  return gx * gx + gy * gy <= reach_m * reach_m;
}

}  // namespace

SupportFilter::SupportFilter(const GridGeometry& geometry, const PeopleConfig& people,
                             std::span<const AccessFace> access_faces)
    : geometry_(geometry),
      reach_(size_t(geometry.nx()) * size_t(geometry.ny())),
      foot_rows_(size_t(geometry.ny()) * size_t((geometry.nx() + 63) / 64)),
      outside_rows_(foot_rows_.size()),
      reach_rows_(foot_rows_.size()),
      passable_(geometry), seeds_(geometry), remaining_(geometry), feet_(geometry),
      face_layers_(geometry),
      growth_(geometry) {
  mark_face_layers(access_faces, face_layers_);
  const double s = geometry.voxel_size_m();
  legs_rule_ = legs_rule_applies(people.min_leg_diameter_m, s);
  steps_ = body_steps(people.max_body_path_m, s);
  std::tie(first_foot_layer_, foot_layers_) = foot_range(people, geometry);
  const int r = reach_vox(people.max_reach_m, s);
  for (int dy = -r; dy <= r; ++dy) {
    int half = -1;
    for (int dx = 0; dx <= r; ++dx)
      if (within(dx, dy, people.max_reach_m, s)) half = dx;
    if (half >= 0) disc_rows_.push_back({dy, half});
  }
  reach_disc_ = internal::ReachDisc(geometry.nx(), geometry.ny(), disc_rows_);
  const int nx = geometry.nx(), W = reach_disc_.words_per_row();
  const std::vector<uint8_t> outside = outside_feet(access_faces, nx, geometry.ny());
  for (int y = 0; y < geometry.ny(); ++y)
    for (int x = 0; x < nx; ++x)
      if (outside[size_t(y) * nx + x]) outside_rows_[size_t(y) * W + x / 64] |= 1ull << (x % 64);
}

void SupportFilter::apply(const BitGrid& possible_foot, BitGrid& unobserved) {
  const int nx = geometry_.nx(), ny = geometry_.ny(), nz = geometry_.nz();
  const int W = passable_.words_per_row();
  select_feet(possible_foot, first_foot_layer_, foot_layers_, legs_rule_, feet_);
  // Foot map (bit rows over y): the columns on side access faces, and every column holding a
  // possible foot; dilated by the reach disc.
  std::copy(outside_rows_.begin(), outside_rows_.end(), foot_rows_.begin());
  for (int z = first_foot_layer_; z < foot_layers_; ++z)
    for (int y = 0; y < ny; ++y) {
      const uint64_t* f = feet_.row(y, z);
      uint64_t* d = &foot_rows_[size_t(y) * W];
      for (int w = 0; w < W; ++w) d[w] |= f[w];
    }
  reach_disc_.apply(foot_rows_.data(), reach_rows_.data());
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) reach_[size_t(y) * nx + x] = uint8_t((reach_rows_[size_t(y) * W + x / 64] >> (x % 64)) & 1u);
  // One pass: body voxels (possibly a person, in a column within reach of a possible foot),
  // the seeds (the possible feet, and wherever an arm of someone outside can come in: the
  // access-face layers), and the body voxels not reached yet.
  for_layers(nz, ny, W, [&](int z0, int z1) {
    for (int z = z0; z < z1; ++z)
      for (int y = 0; y < ny; ++y) {
        const uint64_t* keep = &reach_rows_[size_t(y) * W];
        const uint64_t *pf = possible_foot.row(y, z), *un = unobserved.row(y, z), *fl = face_layers_.row(y, z),
                       *ft = feet_.row(y, z);
        uint64_t *p = passable_.row(y, z), *sd = seeds_.row(y, z), *rm = remaining_.row(y, z);
        for (int w = 0; w < W; ++w) {
          p[w] = (pf[w] | un[w]) & keep[w];
          sd[w] = (fl[w] & p[w]) | ft[w];
          rm[w] = p[w] & ~sd[w];
        }
      }
  });
  // Grow through body voxels, one 26-step per round; the seed is the path's first voxel.
  last_rounds_ = growth_.grow(seeds_, remaining_, steps_ - 1);
  // Reached: the seeds and the body voxels the growth took out of remaining_.
  for_layers(nz, ny, W, [&](int z0, int z1) {
    for (int z = z0; z < z1; ++z)
      for (int y = 0; y < ny; ++y) {
        const uint64_t *p = passable_.row(y, z), *sd = seeds_.row(y, z), *rm = remaining_.row(y, z);
        uint64_t* un = unobserved.row(y, z);
        for (int w = 0; w < W; ++w) un[w] &= sd[w] | (p[w] & ~rm[w]);
      }
  });
}

void support_filter_reference(const BitGrid& possible_foot, const PeopleConfig& people,
                              std::span<const AccessFace> access_faces, BitGrid& unobserved) {
  const GridGeometry& g = unobserved.geometry();
  const double s = g.voxel_size_m();
  const auto [first, layers] = foot_range(people, g);
  const bool legs = legs_rule_applies(people.min_leg_diameter_m, s);
  // Feet, voxel by voxel: in some 2 x 2 block of possible voxels of its layer (legs rule).
  auto is_foot = [&](int x, int y, int z) {
    if (z < first || z >= layers || !possible_foot.test(x, y, z)) return false;
    if (!legs) return true;
    for (int oy = -1; oy <= 0; ++oy)
      for (int ox = -1; ox <= 0; ++ox) {
        bool all = true;
        for (int dy = 0; dy <= 1 && all; ++dy)
          for (int dx = 0; dx <= 1 && all; ++dx) {
            const int xx = x + ox + dx, yy = y + oy + dy;
            all = g.contains(xx, yy, z) && possible_foot.test(xx, yy, z);
          }
        if (all) return true;
      }
    return false;
  };
  const int r = reach_vox(people.max_reach_m, s);
  const int steps = body_steps(people.max_body_path_m, s);
  const std::vector<uint8_t> outside = outside_feet(access_faces, g.nx(), g.ny());
  BitGrid faces(g);
  mark_face_layers(access_faces, faces);
  // A column is within reach when some foot-layer possible foot is (search its disc), or a
  // column where someone just outside may stand.
  auto in_reach = [&](int x, int y) {
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        if (!within(dx, dy, people.max_reach_m, s) || !g.contains(x + dx, y + dy, 0)) continue;
        if (outside[size_t(y + dy) * g.nx() + size_t(x + dx)]) return true;
        for (int fz = first; fz < layers; ++fz)
          if (is_foot(x + dx, y + dy, fz)) return true;
      }
    return false;
  };
  // Breadth-first from every possible foot at once through possibly-a-person voxels in
  // columns within reach, at most `steps` voxels long (the foot's own voxel is the first).
  // This joins a body voxel to the union of all feet's discs, a superset of "its own foot's
  // disc": conservative, and what the fast kernel computes too.
  std::vector<int> dist(size_t(g.voxel_count()), -1);
  std::deque<Vec3i> queue;
  auto passable = [&](const Vec3i& v) {
    return g.contains(v) && (possible_foot.test(v) || unobserved.test(v)) && in_reach(v.x(), v.y());
  };
  possible_foot.for_each_set([&](int x, int y, int z) {
    if (!is_foot(x, y, z) || !in_reach(x, y)) return;
    dist[size_t(g.index(x, y, z))] = 1;
    queue.push_back(Vec3i(x, y, z));
  });
  faces.for_each_set([&](int x, int y, int z) {  // an arm from outside comes in here
    if (!passable(Vec3i(x, y, z)) || dist[size_t(g.index(x, y, z))] >= 0) return;
    dist[size_t(g.index(x, y, z))] = 1;
    queue.push_back(Vec3i(x, y, z));
  });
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
          if (!passable(n) || dist[size_t(g.index(n))] >= 0) continue;
          dist[size_t(g.index(n))] = d + 1;
          queue.push_back(n);
        }
  }
  unobserved = out;
}

}  // namespace cellguard::background
