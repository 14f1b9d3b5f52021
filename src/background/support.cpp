#include "background/support.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <tuple>
#include <utility>

#include "background/accessibility.hpp"
#include "background/dilation.hpp"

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

}  // namespace

int first_foot_layer(const PeopleConfig& people, const GridGeometry& geometry) {
  return foot_range(people, geometry).first;
}

// Possible feet: possible voxels of the foot layers; with the legs rule only those in a
// 2 x 2 block (in one layer) of possible voxels, since a leg's cross-section overlaps such
// a block and none of the voxels it overlaps is known empty.
void select_feet(const BitGrid& possible, int first, int end, bool legs_rule, BitGrid& feet) {
  const GridGeometry& g = possible.geometry();
  feet.clear();
  for (int z = first; z < end; ++z) {
    if (!legs_rule) {
      for (int y = 0; y < g.ny(); ++y) {
        const uint64_t* s = possible.row(y, z);
        uint64_t* d = feet.row(y, z);
        for (int w = 0; w < feet.words_per_row(); ++w) d[w] = s[w];
      }
      continue;
    }
    for (int y = 0; y + 1 < g.ny(); ++y)
      for (int x = 0; x + 1 < g.nx(); ++x)
        if (possible.test(x, y, z) && possible.test(x + 1, y, z) && possible.test(x, y + 1, z) &&
            possible.test(x + 1, y + 1, z)) {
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
      foot_(size_t(geometry.nx()) * size_t(geometry.ny())),
      reach_(foot_.size()),
      outside_feet_(outside_feet(access_faces, geometry.nx(), geometry.ny())),
      passable_(geometry), reached_(geometry), frontier_(geometry), next_(geometry), tmp_(geometry),
      feet_(geometry),
      face_layers_(geometry) {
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
}

void SupportFilter::apply(const BitGrid& possible_foot, BitGrid& unobserved) {
  const int nx = geometry_.nx(), ny = geometry_.ny(), nz = geometry_.nz();
  select_feet(possible_foot, first_foot_layer_, foot_layers_, legs_rule_, feet_);
  std::copy(outside_feet_.begin(), outside_feet_.end(), foot_.begin());
  for (int z = first_foot_layer_; z < foot_layers_; ++z)
    for (int y = 0; y < ny; ++y) {
      const uint64_t* row = feet_.row(y, z);
      for (int w = 0; w < feet_.words_per_row(); ++w) {
        uint64_t bits = row[w];
        while (bits) {
          const int x = w * 64 + std::countr_zero(bits);
          foot_[size_t(y) * nx + x] = 1;
          bits &= bits - 1;
        }
      }
    }
  // Dilate the 2-D foot map by the reach disc (row by row: an interval per disc row).
  std::fill(reach_.begin(), reach_.end(), 0);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      if (!foot_[size_t(y) * nx + x]) continue;
      for (const auto& [dy, half] : disc_rows_) {
        const int yy = y + dy;
        if (yy < 0 || yy >= ny) continue;
        uint8_t* r = &reach_[size_t(yy) * nx];
        std::fill(r + std::max(0, x - half), r + std::min(nx, x + half + 1), uint8_t(1));
      }
    }
  // Body voxels: possibly a person, in a column within reach of a possible foot.
  passable_.copy_from(possible_foot);
  passable_ |= unobserved;
  for (int y = 0; y < ny; ++y) {
    const uint8_t* r = &reach_[size_t(y) * nx];
    for (int w = 0; w < passable_.words_per_row(); ++w) {
      uint64_t keep = 0;
      for (int b = 0; b < 64 && w * 64 + b < nx; ++b) keep |= uint64_t(r[w * 64 + b]) << b;
      for (int z = 0; z < nz; ++z) passable_.row(y, z)[w] &= keep;
    }
  }
  // Grow from the possible feet, and from wherever an arm of someone outside can come in
  // (the access-face layers), through body voxels, one 26-step per round.
  reached_.copy_from(face_layers_);
  reached_ &= passable_;
  reached_ |= feet_;
  frontier_.copy_from(reached_);
  for (int k = 1; k < steps_ && frontier_.any(); ++k) {
    dilate_cube(frontier_, 1, tmp_, next_);
    next_ &= passable_;
    next_.and_not(reached_);
    reached_ |= next_;
    std::swap(frontier_, next_);  // no copy: next_ is overwritten by the next dilation
  }
  unobserved &= reached_;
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
