#pragma once
// preprocess's per-pixel loops for 8 pixels at a time (AVX2), twins of the scalar loops in
// preprocess.cpp: the same compares and float operations in lanes (no FMA), so the same
// bits (test FastKernels.PreprocessAvx2MatchesTheScalarLoops). Only call them when
// cpu_has_avx2() (core/cpu_features.hpp).
#include <cstdint>

#include "fusion/fusion_model.hpp"

namespace cellguard::fusion::internal {

// Both run over whole groups of 8 pixels only and return how many they did (n rounded down
// to a multiple of 8); the caller runs the scalar twin over the rest.

// out[i] = map[i] >= 0 ? in[map[i]] : 0 (out and in must not overlap).
int64_t rectify_avx2(const int32_t* map, const float* in, float* out, int64_t n);

// Per pixel: depth = d if the sensor's range admits d, else 0; free0 / occ0 = d -+ band(d)
// (0 without a return); with fr, fr = free0 where there is a return, else +inf. in may be
// depth. Adds the pixels with a return to valid.
int64_t pixel_limits_avx2(const SensorFusionModel& s, const float* in, float* depth, float* free0, float* occ0,
                          float* fr, int64_t n, int64_t& valid);

}  // namespace cellguard::fusion::internal
