#pragma once
// Drawing on Image<Rgb8> (pictures for people: sensor views with zones, maps, plots).
// Coordinates are pixels (u right, v down); shapes are clipped to the image, so drawing
// partly or wholly outside is safe. Lines, outlines and text are antialiased.
#include <cstdint>
#include <string_view>

#include "core/image.hpp"

namespace cellguard::io {

// Every pixel whose centre lies within radius_px of (cu, cv) takes the colour (exact, no
// antialiasing: tests and masks can rely on which pixels change).
void fill_circle(Image<Rgb8>& image, double cu, double cv, double radius_px, Rgb8 color);
void draw_circle(Image<Rgb8>& image, int cu, int cv, int radius_px, Rgb8 color, int thickness_px = 1);
void draw_line(Image<Rgb8>& image, int u0, int v0, int u1, int v1, Rgb8 color, int thickness_px = 1);
// Corners inclusive.
void draw_rect(Image<Rgb8>& image, int u0, int v0, int u1, int v1, Rgb8 color, int thickness_px = 1);
void fill_rect(Image<Rgb8>& image, int u0, int v0, int u1, int v1, Rgb8 color);

// Where mask != 0: pixel = (1 - alpha) * pixel + alpha * color (rounded). mask must have the
// image's size (std::invalid_argument otherwise); alpha in [0, 1].
void blend_mask(Image<Rgb8>& image, const Image<uint8_t>& mask, Rgb8 color, double alpha);
// Colours the mask's boundary pixels (set pixels with an unset 4-neighbour or on the border).
void outline_mask(Image<Rgb8>& image, const Image<uint8_t>& mask, Rgb8 color);

enum class TextAnchor { left, center, right };
struct TextSize {
  int width_px = 0;
  int height_px = 0;    // above the baseline
  int baseline_px = 0;  // below the baseline (descenders)
};
// Text of cap height about height_px, baseline at v; u is its left end, centre or right end.
void draw_text(Image<Rgb8>& image, int u, int v, std::string_view text, Rgb8 color, double height_px = 13.0,
               TextAnchor anchor = TextAnchor::left);
TextSize measure_text(std::string_view text, double height_px = 13.0);

}  // namespace cellguard::io
