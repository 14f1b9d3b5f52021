#pragma once
// Fast kernels of the grounded-person filter (SupportFilter, support.cpp), each with a simple
// reference twin that tests/background/support_kernels_test.cpp compares it with. Not part
// of the module's API.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/bit_grid.hpp"

namespace cellguard::background::internal {

namespace geodesic {
struct Round;  // geodesic_round.hpp
}

// 2-D reach disc on bit rows. A foot map of ny rows of W words each (bit x of row y: column
// (x, y) holds a possible foot); out[y] = OR over the disc rows (dy, half) of foot[y - dy]
// dilated along x by half (rows outside the map are empty). This is the union of the discs of
// every foot column. No allocation once the scratch is sized (reserve()).
class ReachDisc {
 public:
  ReachDisc() = default;
  // disc_rows: (dy, half-width in x) of the disc, as SupportFilter builds them.
  ReachDisc(int nx, int ny, std::span<const std::pair<int, int>> disc_rows);
  int words_per_row() const { return words_; }
  void apply(const uint64_t* foot_rows, uint64_t* out_rows);

 private:
  int nx_ = 0, ny_ = 0, words_ = 0;
  uint64_t last_mask_ = ~0ull;
  std::vector<std::pair<int, int>> by_half_;  // disc rows sorted by half-width (then dy)
  std::vector<uint64_t> cur_, tmp_;           // foot rows dilated by the current half-width
};

// Reference twin of ReachDisc on a byte map (nx * ny, 1 = foot): per foot column, fill the
// x-interval of every disc row (the kernel SupportFilter used before ReachDisc).
void reach_disc_reference(const std::vector<uint8_t>& foot, int nx, int ny,
                          std::span<const std::pair<int, int>> disc_rows, std::vector<uint8_t>& reach);

// Geodesic growth in 26-connected steps, one step per round, as in
//   frontier = seeds
//   repeat at most max_rounds times while frontier is not empty:
//     next = cube(frontier, 1) ∧ remaining;  remaining ∖= next;  frontier = next
// remaining holds the passable voxels not reached yet (it must not intersect seeds); on
// return the reached voxels are seeds ∪ (remaining_in ∖ remaining_out).
// Word-parallel and bit-identical to grow_geodesic_reference. What makes it fast: one fused
// pass per round over its own copies of the frontiers, padded with zero rows and layers, so
// that the 3 x 3 rows around an output row are read without bounds checks, ORed, dilated
// once along x and masked with the remaining row; with AVX2 (rows up to 256 voxels) a row is
// one register and has no branch (geodesic_avx2.cpp). Rows with nothing remaining or no
// frontier in their 3 x 3 neighbourhood are skipped by per-row flags, and layers farther
// than one from the frontier by per-layer flags; the layers of a round are split into chunks
// run with TBB (every output row depends only on the previous round, so the result does not
// depend on the split). No allocation after construction.
class GeodesicGrowth {
 public:
  GeodesicGrowth() = default;
  // allow_avx2: use the AVX2 kernel where the CPU has it and rows are at most 4 words (the
  // tests turn it off to check the scalar kernel too).
  explicit GeodesicGrowth(const GridGeometry& geometry, bool allow_avx2 = true);
  // Returns the number of rounds run (rounds that started with a non-empty frontier).
  int grow(const BitGrid& seeds, BitGrid& remaining, int max_rounds);
  bool uses_avx2() const { return avx2_; }

 private:
  static constexpr int kMaxChunks = 8;
  size_t padded_row(int y, int z) const { return (size_t(z) + 1) * (size_t(ny_) + 2) + size_t(y) + 1; }
  void load(const BitGrid& seeds, BitGrid& remaining);
  void store(BitGrid& remaining) const;
  geodesic::Round round_view();  // this round's buffers (swapped after every round)
  void run_layers(int z0, int z1);

  int nx_ = 0, ny_ = 0, nz_ = 0, words_ = 0;
  int stride_ = 0;            // words per row of the copies below: 4 with AVX2, else words_
  bool avx2_ = false;
  GridGeometry geometry_;
  std::vector<uint64_t> front_, next_;  // padded (geodesic_round.hpp)
  std::vector<uint64_t> rem_;           // remaining, when stride_ != words_ (else used in place)
  uint64_t* rem_rows_words_ = nullptr;  // the remaining rows of this call
  std::vector<uint8_t> front_rows_, next_rows_, rem_rows_;  // per padded row: non-empty
  std::vector<uint8_t> front_layers_, next_layers_, rem_layers_;  // per padded layer
};

// Reference twin of GeodesicGrowth::grow: the loop above with dilate_cube, whole-grid
// operations (the kernel SupportFilter used before GeodesicGrowth). Allocates; tests only.
int grow_geodesic_reference(const BitGrid& seeds, BitGrid& remaining, int max_rounds);

}  // namespace cellguard::background::internal
