#pragma once
// CPU features the fast kernels dispatch on. The build targets x86-64-v2 (SSE4.2), so AVX2
// kernels are compiled per function with CELLGUARD_AVX2 and called only where
// cpu_has_avx2() says the CPU runs them; each keeps an SSE or scalar twin with the same bits.

// Marks a function for the AVX2 target only (no FMA: products and sums round as in the
// twins, so the kernels give the same bits).
#define CELLGUARD_AVX2 __attribute__((target("avx2")))

namespace cellguard {

// True when this CPU runs AVX2 (checked once).
bool cpu_has_avx2();

}  // namespace cellguard
