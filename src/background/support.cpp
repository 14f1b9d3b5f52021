#include "background/support.hpp"

#include <algorithm>
#include <cmath>

namespace cellguard::background {

namespace {

// Voxel columns whose centres are within reach: a foot anywhere in column (fx, fy) and a body
// point anywhere in column (x, y) are at most reach apart when the columns' nearest points
// are; using the cube gap (|d| - 1 voxels per axis) keeps the test conservative.
int reach_vox(double reach_m, double voxel_m) { return int(std::floor(reach_m / voxel_m)) + 1; }

bool within(int dx, int dy, double reach_m, double voxel_m) {
  const double gx = std::max(std::abs(dx) - 1, 0) * voxel_m, gy = std::max(std::abs(dy) - 1, 0) * voxel_m;
  return gx * gx + gy * gy <= reach_m * reach_m;
}

}  // namespace

SupportFilter::SupportFilter(const GridGeometry& geometry, const PeopleConfig& people)
    : geometry_(geometry),
      foot_(size_t(geometry.nx()) * size_t(geometry.ny())),
      reach_(foot_.size()) {
  const double s = geometry.voxel_size_m();
  foot_layers_ = std::clamp(int(std::ceil(people.foot_height_m / s)), 1, geometry.nz());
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
  std::fill(foot_.begin(), foot_.end(), 0);
  for (int z = 0; z < foot_layers_; ++z)
    for (int y = 0; y < ny; ++y) {
      const uint64_t* row = possible_foot.row(y, z);
      for (int w = 0; w < possible_foot.words_per_row(); ++w) {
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
  // Clear unobserved voxels in unreachable columns, word by word.
  for (int y = 0; y < ny; ++y) {
    const uint8_t* r = &reach_[size_t(y) * nx];
    for (int w = 0; w < unobserved.words_per_row(); ++w) {
      uint64_t keep = 0;
      for (int b = 0; b < 64 && w * 64 + b < nx; ++b) keep |= uint64_t(r[w * 64 + b]) << b;
      for (int z = 0; z < nz; ++z) unobserved.row(y, z)[w] &= keep;
    }
  }
}

void support_filter_reference(const BitGrid& possible_foot, const PeopleConfig& people, BitGrid& unobserved) {
  const GridGeometry& g = unobserved.geometry();
  const double s = g.voxel_size_m();
  const int layers = std::clamp(int(std::ceil(people.foot_height_m / s)), 1, g.nz());
  const int r = reach_vox(people.max_reach_m, s);
  BitGrid out = unobserved;
  unobserved.for_each_set([&](int x, int y, int z) {
    bool ok = false;
    for (int dy = -r; dy <= r && !ok; ++dy)
      for (int dx = -r; dx <= r && !ok; ++dx) {
        if (!within(dx, dy, people.max_reach_m, s) || !g.contains(x + dx, y + dy, 0)) continue;
        for (int fz = 0; fz < layers && !ok; ++fz) ok = possible_foot.test(x + dx, y + dy, fz);
      }
    if (!ok) out.reset(x, y, z);
  });
  unobserved = out;
}

}  // namespace cellguard::background
