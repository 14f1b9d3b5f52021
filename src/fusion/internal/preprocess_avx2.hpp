#pragma once
// preprocess's per-pixel loops for 8 pixels at a time (AVX2), twins of the scalar loops in
// preprocess.cpp: the same compares and float operations in lanes (no FMA), so the same
// bits (test FastKernels.PreprocessAvx2MatchesTheScalarLoops). Only call them when
// cpu_has_avx2() (core/cpu_features.hpp).
#include <cstdint>

#include "fusion/fusion_model.hpp"

namespace cellguard::fusion::internal {

// out[i] = map[i] >= 0 ? in[map[i]] : 0 (out and in must not overlap).
void rectify_avx2(const int32_t* map, const float* in, float* out, int64_t n);

// Per pixel: depth = d if the sensor's range admits d, else 0; free0 / occ0 = d -+ band(d)
// (0 without a return); with fr, fr = free0 where there is a return, else +inf. in may be
// depth. Returns the pixels with a return.
int64_t pixel_limits_avx2(const SensorFusionModel& s, const float* in, float* depth, float* free0, float* occ0,
                          float* fr, int64_t n);

}  // namespace cellguard::fusion::internal
