#pragma once
// One round of GeodesicGrowth (support_kernels.hpp) over a range of layers, shared by the
// scalar kernel (support_kernels.cpp) and the AVX2 one (geodesic_avx2.cpp, which includes
// this header inside a "#pragma GCC target" region). So everything here has internal
// linkage and calls no library function: an inline library function instantiated in the
// AVX2 file could be linked into scalar callers and run on a CPU without AVX2.
// Not part of the module's API.
#include <cstddef>
#include <cstdint>

namespace cellguard::background::internal::geodesic {

// The buffers of one round. front / next: frontier and next frontier, padded with one zero
// row on each side in y and one zero layer on each side in z, so that the 3 x 3 rows around
// every row can be read without bounds checks: row (y, z) is p = (z + 1) * pitch + y + 1,
// pitch = ny + 2, at p * stride words. rem: the passable voxels not reached yet, unpadded,
// row (y, z) at (z * ny + y) * stride words. Flags (1: the row or layer is not empty) use
// the padded numbering: row flags at p, layer flags at z + 1; the padding's flags are 0.
struct Round {
  int ny = 0;
  int stride = 0;  // words per row in front, next and rem
  const uint64_t* front = nullptr;
  uint64_t* next = nullptr;
  uint64_t* rem = nullptr;
  const uint8_t* front_rows = nullptr;
  uint8_t* next_rows = nullptr;
  uint8_t* rem_rows = nullptr;
  const uint8_t* front_layers = nullptr;
  uint8_t* next_layers = nullptr;
  uint8_t* rem_layers = nullptr;
};

// One round over layers [z0, z1) with the AVX2 row kernel (geodesic_avx2.cpp); only where
// the CPU has AVX2 and stride is 4.
void round_layers_avx2(const Round& r, int z0, int z1);

namespace {

inline size_t pitch_of(const Round& r) { return size_t(r.ny) + 2; }

// Zeroes the rows of next layer z that hold something (the frontier of two rounds back).
inline void clear_next_layer(const Round& r, int z) {
  const size_t lz = size_t(z) + 1;
  if (!r.next_layers[lz]) return;
  for (int y = 0; y < r.ny; ++y) {
    const size_t p = lz * pitch_of(r) + size_t(y) + 1;
    if (!r.next_rows[p]) continue;
    uint64_t* n = r.next + p * size_t(r.stride);
    for (int w = 0; w < r.stride; ++w) n[w] = 0;
    r.next_rows[p] = 0;
  }
  r.next_layers[lz] = 0;
}

// Some row of the frontier among the 3 x 3 rows around padded row p is not empty.
inline bool near_frontier(const uint8_t* f, size_t p, size_t pitch) {
  const uint8_t* a = f + p - pitch - 1;
  const uint8_t* b = f + p - 1;
  const uint8_t* c = f + p + pitch - 1;
  return (a[0] | a[1] | a[2] | b[0] | b[1] | b[2] | c[0] | c[1] | c[2]) != 0;
}

// Runs one round over layers [z0, z1). row(front_row, row_step, layer_step, rem_row,
// next_row) computes one output row (next = cube(front, 1) ∧ rem; rem ∖= next) and returns
// bit 0: next is not empty, bit 1: rem is not empty. Rows with nothing remaining or no
// frontier in their 3 x 3 neighbourhood are skipped (their next row cleared), and so are
// layers with nothing remaining or no frontier in the layers around.
template <class RowKernel>
inline void round_layers(const Round& r, int z0, int z1, const RowKernel& row) {
  // Locals, not r's fields: the flag stores are bytes, which may alias anything, so the
  // compiler would reload every field after each of them.
  const int ny = r.ny;
  const size_t pitch = pitch_of(r), S = size_t(r.stride);
  const ptrdiff_t row_step = ptrdiff_t(S), layer_step = ptrdiff_t(pitch * S);
  const uint64_t* const front = r.front;
  uint64_t* const next = r.next;
  const uint8_t* const front_rows = r.front_rows;
  uint8_t* const next_rows = r.next_rows;
  uint8_t* const rem_rows = r.rem_rows;
  for (int z = z0; z < z1; ++z) {
    const size_t lz = size_t(z) + 1;
    if (!r.rem_layers[lz] || !(r.front_layers[lz - 1] | r.front_layers[lz] | r.front_layers[lz + 1])) {
      clear_next_layer(r, z);
      continue;
    }
    uint8_t layer_next = 0, layer_rem = 0;
    uint64_t* rem = r.rem + size_t(z) * size_t(ny) * S;
    for (int y = 0; y < ny; ++y, rem += S) {
      const size_t p = lz * pitch + size_t(y) + 1;
      uint8_t next_flag = next_rows[p], rem_flag = rem_rows[p];
      if (rem_flag && near_frontier(front_rows, p, pitch)) {
        const unsigned bits = row(front + p * S, row_step, layer_step, rem, next + p * S);
        next_flag = uint8_t(bits & 1u);
        rem_flag = uint8_t(bits >> 1);
        rem_rows[p] = rem_flag;
      } else if (next_flag) {
        uint64_t* n = next + p * S;
        for (size_t w = 0; w < S; ++w) n[w] = 0;
        next_flag = 0;
      }
      next_rows[p] = next_flag;
      layer_next |= next_flag;
      layer_rem |= rem_flag;
    }
    r.next_layers[lz] = layer_next;
    r.rem_layers[lz] = layer_rem;
  }
}

}  // namespace
}  // namespace cellguard::background::internal::geodesic
