#include <gtest/gtest.h>

#include <random>

#include "eval/missed_pixels.hpp"

namespace cellguard::eval {
namespace {

const sim::Label kPerson = sim::make_label(sim::LabelKind::person, 0, 2);
const sim::Label kWall = sim::make_label(sim::LabelKind::static_object, 1);

TEST(ChessboardDistance, MatchesBruteForce) {
  std::mt19937 rng(3);
  for (int rep = 0; rep < 200; ++rep) {
    const int w = 1 + int(rng() % 24), h = 1 + int(rng() % 18);
    Image<uint8_t> seeds(w, h, 0);
    const int n = int(rng() % 6);
    for (int i = 0; i < n; ++i) seeds.at(int(rng() % w), int(rng() % h)) = 1;
    Image<int32_t> fast, ref;
    chessboard_distance(seeds, fast);
    chessboard_distance_reference(seeds, ref);
    ASSERT_TRUE(fast == ref) << "rep " << rep;
  }
}

// A 20 x 30 person rectangle on a wall: a 3x3 interior hole 8 px from the outline, a
// one-pixel hole on the outline, and a wrong range.
TEST(MissedPixels, PerimeterInteriorAndHoles) {
  const int w = 40, h = 50;
  Image<sim::Label> labels(w, h, kWall);
  Image<float> measured(w, h, 3.0f), truth(w, h, 3.0f);
  for (int v = 10; v < 40; ++v)
    for (int u = 10; u < 30; ++u) labels.at(u, v) = kPerson;
  for (int v = 20; v < 23; ++v)
    for (int u = 18; u < 21; ++u) measured.at(u, v) = 0.0f;  // interior hole
  measured.at(10, 25) = std::nanf("");                        // on the left outline
  measured.at(15, 15) = 3.5f;                                 // valid but 0.5 m off
  measured.at(2, 2) = 0.0f;                                   // not the person: ignored
  MissedPixelBuffers b;
  MissedPixels r;
  analyze_missed_pixels(labels, measured, truth, 0.1, b, r);
  EXPECT_EQ(r.person, 20 * 30);
  EXPECT_EQ(r.perimeter, 2 * 20 + 2 * 28);
  EXPECT_EQ(r.interior, r.person - r.perimeter);
  EXPECT_EQ(r.missed, 10);
  EXPECT_EQ(r.missed_perimeter, 1);
  EXPECT_EQ(r.missed_interior, 9);
  EXPECT_EQ(r.wrong, 1);
  ASSERT_EQ(r.holes.size(), 2u);
  // Holes come in scan order: the interior one (row 20) first.
  EXPECT_EQ(r.holes[0].pixels, 9);
  EXPECT_FALSE(r.holes[0].touches_perimeter);
  EXPECT_EQ(r.holes[0].distance_px, 8);  // u = 18 is 8 columns from the outline at u = 10
  EXPECT_EQ(r.holes[1].pixels, 1);
  EXPECT_TRUE(r.holes[1].touches_perimeter);
  EXPECT_EQ(r.holes[1].distance_px, 0);
  EXPECT_NEAR(r.share_all(), 10.0 / 600.0, 1e-12);
}

// A person cut by the image border: border pixels are perimeter pixels.
TEST(MissedPixels, ImageBorderIsPerimeter) {
  Image<sim::Label> labels(5, 5, kPerson);
  Image<float> measured(5, 5, 2.0f);
  MissedPixelBuffers b;
  MissedPixels r;
  analyze_missed_pixels(labels, measured, Image<float>(), 0.1, b, r);
  EXPECT_EQ(r.perimeter, 16);
  EXPECT_EQ(r.interior, 9);
  EXPECT_EQ(r.missed, 0);
  EXPECT_TRUE(r.holes.empty());
}

}  // namespace
}  // namespace cellguard::eval
