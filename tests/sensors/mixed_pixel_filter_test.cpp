// The mixed-pixel filter on synthetic time-of-flight edges: supersampled pixels across a
// depth step average foreground and background (phantoms); the filter must remove most of
// them and few real points. Measured shares are printed and recorded in docs/fusion.md.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "../fusion/synthetic_scene.hpp"
#include "sensors/mixed_pixel_filter.hpp"
#include "sensors/noise_model.hpp"

namespace cellguard {
namespace {

SensorConfig range_sensor(const Vec3d& eye, const Vec3d& target) {
  SensorConfig s;
  s.modality = Modality::range;
  s.width_px = 176;
  s.height_px = 144;
  s.intrinsics = {220.0, 231.0, 87.5, 71.5, {0, 0, 0, 0, 0}};
  s.T_world_sensor = look_at(eye, target);
  s.min_range_m = 0.1;
  s.max_range_m = 5.0;
  return s;
}

struct Score {
  int64_t phantoms = 0, phantoms_removed = 0, valid = 0, valid_removed = 0;
};

void score(const synthetic::Rendered& r, const Image<uint8_t>& removed, Score& s) {
  for (int64_t i = 0; i < removed.size(); ++i) {
    if (!(r.frame.depth_m[i] > 0)) continue;
    if (r.phantom[i]) ++s.phantoms, s.phantoms_removed += removed[i];
    else ++s.valid, s.valid_removed += removed[i];
  }
}

TEST(MixedPixelFilter, PlaneWithoutEdgesLosesNothing) {
  const SensorConfig s = range_sensor({0, 0, 2.0}, {0.5, 0, 0});
  synthetic::Scene scene;  // the floor, seen obliquely
  const auto r = synthetic::render(s, 0, scene, {.supersample = 3});
  Image<float> out(s.width_px, s.height_px);
  EXPECT_EQ(filter_mixed_pixels(s, {}, r.frame.depth_m, out), 0);
}

// Person-sized boxes (silhouettes) in front of a wall and over the floor, random poses,
// with the range camera's depth noise.
TEST(MixedPixelFilter, RemovesMostPhantomsOfSilhouettes) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(-0.8, 0.8), size(0.25, 0.5), dist(1.5, 3.5);
  Score total;
  for (int trial = 0; trial < 12; ++trial) {
    const SensorConfig s = range_sensor({0, 0, 1.9}, {3.0, 0, 0.6});
    synthetic::Scene scene;
    scene.boxes.push_back({{4.5, -5, 0}, {4.8, 5, 5}});  // back wall
    for (int b = 0; b < 3; ++b) {
      const double x = dist(rng), y = pos(rng), w = size(rng);
      scene.boxes.push_back({{x, y - w / 2, 0.0}, {x + 0.3, y + w / 2, 1.0 + w * 1.6}});
    }
    auto r = synthetic::render(s, 0, scene, {.supersample = 3});
    std::normal_distribution<double> noise(0.0, 1.0);  // the range camera's own noise model
    for (int64_t i = 0; i < r.frame.depth_m.size(); ++i)
      if (r.frame.depth_m[i] > 0) r.frame.depth_m[i] += float(noise(rng) * depth_sigma_m(s, r.frame.depth_m[i]));
    Image<float> out(s.width_px, s.height_px);
    Image<uint8_t> removed(s.width_px, s.height_px);
    filter_mixed_pixels(s, {}, r.frame.depth_m, out, &removed);
    score(r, removed, total);
    for (int64_t i = 0; i < out.size(); ++i) ASSERT_EQ(out[i], removed[i] ? 0.0f : r.frame.depth_m[i]);
  }
  const double removed_share = double(total.phantoms_removed) / double(total.phantoms);
  const double lost_share = double(total.valid_removed) / double(total.valid);
  std::printf("mixed pixels: %lld phantoms, %.1f%% removed; %lld valid points, %.2f%% lost\n",
              (long long)total.phantoms, 100 * removed_share, (long long)total.valid, 100 * lost_share);
  EXPECT_GT(total.phantoms, 500);
  EXPECT_GE(removed_share, 0.9);
  EXPECT_LE(lost_share, 0.03);
}

}  // namespace
}  // namespace cellguard

namespace cellguard {
namespace {

// The padded-frame filter against the reference on random depth images with steps, veils,
// holes, NaN and out-of-range values, at several sizes (1-pixel images included): the same
// output, mask and count.
TEST(MixedPixelFilter, MatchesItsReference) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<float> base(0.3f, 4.5f), step(-0.6f, 0.6f), unit(0.0f, 1.0f);
  SensorConfig s = range_sensor({0, 0, 2.0}, {0.5, 0, 0});
  for (int trial = 0; trial < 30; ++trial) {
    const int W = trial < 3 ? 1 + trial : 5 + int(unit(rng) * 180), H = trial < 3 ? 1 : 3 + int(unit(rng) * 150);
    s.width_px = W, s.height_px = H;
    Image<float> in(W, H), fast(W, H), ref(W, H);
    Image<uint8_t> fast_mask(W, H), ref_mask(W, H);
    float z = base(rng);
    for (int64_t k = 0; k < in.size(); ++k) {
      const float r = unit(rng);
      if (r < 0.05f) z = base(rng);              // a depth step
      in[k] = r < 0.1f ? z + step(rng) : z + 0.002f * step(rng);  // veils and noise
      if (r > 0.97f) in[k] = 0.0f;
      if (r > 0.985f) in[k] = std::nanf("");
      if (r > 0.993f) in[k] = 7.0f;  // beyond max range
    }
    const MixedPixelFilterParams p{.max_incidence_deg = 60.0 + trial, .noise_sigmas = 3.0, .min_jump_m = 0.02};
    const int64_t a = filter_mixed_pixels(s, p, in, fast, &fast_mask);
    const int64_t b = filter_mixed_pixels_reference(s, p, in, ref, &ref_mask);
    EXPECT_EQ(a, b) << trial;
    if (W * H > 100) {
      EXPECT_GT(b, 0) << trial;
    }
    EXPECT_EQ(0, std::memcmp(fast.data(), ref.data(), size_t(in.size()) * 4)) << trial;
    for (int64_t k = 0; k < in.size(); ++k) ASSERT_EQ(fast_mask[k], ref_mask[k]) << trial << " pixel " << k;
  }
}

}  // namespace
}  // namespace cellguard
