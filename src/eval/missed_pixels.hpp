#pragma once
// Missed-pixel analysis of one depth frame against its ground-truth labels (paper §IV-A):
// which of a person's pixels have no valid range, split into perimeter and interior pixels,
// and the holes (8-connected clusters of missed person pixels) with their size and distance
// from the body's perimeter.
//
// Definitions (the paper gives none in more detail):
//   person pixel     the centre ray hits the person (sim::is_person label, any person)
//   perimeter pixel  a person pixel one of whose 8 neighbours is not a person pixel or lies
//                    outside the image (a one-pixel outline, 4-connected)
//   missed           the measured depth is 0, NaN or negative (no valid range)
//   hole distance    chessboard distance (pixels) from the hole's nearest pixel to the nearest
//                    perimeter pixel; 0 for a hole touching the perimeter
#include <cstdint>
#include <vector>

#include "core/image.hpp"
#include "sim/labels.hpp"

namespace cellguard::eval {

struct Hole {
  int pixels = 0;
  bool touches_perimeter = false;
  int distance_px = 0;
};

struct MissedPixels {
  int64_t person = 0, perimeter = 0, interior = 0;
  int64_t missed = 0, missed_perimeter = 0, missed_interior = 0;
  // Valid but wrong: |measured - true| above the tolerance given to analyze_missed_pixels.
  int64_t wrong = 0;
  std::vector<Hole> holes;
  double share_all() const { return person ? double(missed) / double(person) : 0.0; }
  double share_perimeter() const { return perimeter ? double(missed_perimeter) / double(perimeter) : 0.0; }
  double share_interior() const { return interior ? double(missed_interior) / double(interior) : 0.0; }
};

// Scratch for analyze_missed_pixels (grows to the image, then reused).
struct MissedPixelBuffers {
  Image<uint8_t> mask;     // bit 0 person, bit 1 perimeter, bit 2 missed
  Image<int32_t> dist;     // chessboard distance to the perimeter
  std::vector<int32_t> stack;
  Image<uint8_t> visited;
};

// measured_m and true_m: z-depth images of the same size as labels (true_m may be empty:
// then `wrong` stays 0). wrong_tolerance_m: how far a valid range may be off.
void analyze_missed_pixels(const Image<sim::Label>& labels, const Image<float>& measured_m,
                           const Image<float>& true_m, double wrong_tolerance_m, MissedPixelBuffers& buffers,
                           MissedPixels& out);

// Chessboard distance of every pixel to the nearest seed (two-pass chamfer, exact for the
// chessboard metric); INT32_MAX / 2 where there is no seed.
void chessboard_distance(const Image<uint8_t>& seeds, Image<int32_t>& out);
// Reference twin: brute force over the seeds.
void chessboard_distance_reference(const Image<uint8_t>& seeds, Image<int32_t>& out);

}  // namespace cellguard::eval
