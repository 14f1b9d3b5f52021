#pragma once
// Colour maps for pictures a person reads: heat maps of counts, depth images, labels.
#include <cstdint>

#include "core/image.hpp"

namespace cellguard::io {

// t in [0, 1] (clamped; NaN -> 0). Heat: black -> purple -> red -> orange -> yellow -> white
// (inferno-like, luminance rises monotonically, readable in greyscale print).
Rgb8 heat_color(double t);
// Depth: rainbow-like (turbo-like) from dark blue (t = 0) to dark red (t = 1).
Rgb8 depth_color(double t);
// Ten distinct categorical colours (Tableau 10), cycling.
Rgb8 palette_color(int i);
// A stable colour per label id; 0 (nothing) is black.
Rgb8 label_color(uint32_t label);

// counts / max_count through heat_color; max_count <= 0: the image's own maximum.
// Zero stays black so that "never" stands out from "rarely".
Image<Rgb8> heat_map(const Image<float>& counts, double max_count = 0.0);
// Near (near_m) is red, far (far_m) blue; invalid (0, NaN, negative) is black.
Image<Rgb8> colorize_depth(const Image<float>& depth_m, double near_m, double far_m);
Image<Rgb8> colorize_labels(const Image<uint16_t>& labels);
Image<Rgb8> gray_to_rgb(const Image<uint8_t>& gray);
// Each pixel becomes a factor x factor block (small grids and sensor images made viewable).
Image<Rgb8> upscale_nearest(const Image<Rgb8>& image, int factor);

}  // namespace cellguard::io
