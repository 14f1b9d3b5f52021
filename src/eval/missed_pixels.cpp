#include "eval/missed_pixels.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdlib>

namespace cellguard::eval {

namespace {

constexpr int32_t kFar = INT32_MAX / 2;
constexpr uint8_t kPerson = 1, kPerimeter = 2, kMissed = 4;

bool valid_depth(float d) { return std::isfinite(d) && d > 0.0f; }

}  // namespace

void chessboard_distance(const Image<uint8_t>& seeds, Image<int32_t>& out) {
  const int w = seeds.width(), h = seeds.height();
  if (out.width() != w || out.height() != h) out = Image<int32_t>(w, h);
  for (int64_t i = 0; i < seeds.size(); ++i) out[i] = seeds[i] ? 0 : kFar;
  // Forward pass: neighbours above and to the left; backward: below and to the right.
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      int32_t d = out.at(u, v);
      if (u > 0) d = std::min(d, out.at(u - 1, v) + 1);
      if (v > 0) {
        d = std::min(d, out.at(u, v - 1) + 1);
        if (u > 0) d = std::min(d, out.at(u - 1, v - 1) + 1);
        if (u + 1 < w) d = std::min(d, out.at(u + 1, v - 1) + 1);
      }
      out.at(u, v) = std::min(d, kFar);
    }
  for (int v = h - 1; v >= 0; --v)
    for (int u = w - 1; u >= 0; --u) {
      int32_t d = out.at(u, v);
      if (u + 1 < w) d = std::min(d, out.at(u + 1, v) + 1);
      if (v + 1 < h) {
        d = std::min(d, out.at(u, v + 1) + 1);
        if (u > 0) d = std::min(d, out.at(u - 1, v + 1) + 1);
        if (u + 1 < w) d = std::min(d, out.at(u + 1, v + 1) + 1);
      }
      out.at(u, v) = std::min(d, kFar);
    }
}

void chessboard_distance_reference(const Image<uint8_t>& seeds, Image<int32_t>& out) {
  const int w = seeds.width(), h = seeds.height();
  out = Image<int32_t>(w, h, kFar);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      for (int sv = 0; sv < h; ++sv)
        for (int su = 0; su < w; ++su)
          if (seeds.at(su, sv)) out.at(u, v) = std::min(out.at(u, v), std::max(std::abs(u - su), std::abs(v - sv)));
}

void analyze_missed_pixels(const Image<sim::Label>& labels, const Image<float>& measured_m,
                           const Image<float>& true_m, double wrong_tolerance_m, MissedPixelBuffers& b,
                           MissedPixels& out) {
  out = MissedPixels{};
  const int w = labels.width(), h = labels.height();
  if (b.mask.width() != w || b.mask.height() != h) {
    b.mask = Image<uint8_t>(w, h);
    b.visited = Image<uint8_t>(w, h);
  }
  const bool has_truth = true_m.width() == w && true_m.height() == h;
  for (int64_t i = 0; i < labels.size(); ++i) b.mask[i] = sim::is_person(labels[i]) ? kPerson : 0;
  Image<uint8_t> perimeter(w, h, 0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      uint8_t& m = b.mask.at(u, v);
      if (!(m & kPerson)) continue;
      bool edge = false;
      for (int dv = -1; dv <= 1 && !edge; ++dv)
        for (int du = -1; du <= 1 && !edge; ++du) {
          if (!du && !dv) continue;
          const int nu = u + du, nv = v + dv;
          edge = !labels.inside(nu, nv) || !(b.mask.at(nu, nv) & kPerson);
        }
      const float d = measured_m.at(u, v);
      const bool missed = !valid_depth(d);
      ++out.person;
      if (edge) {
        m |= kPerimeter;
        perimeter.at(u, v) = 1;
        ++out.perimeter;
      } else {
        ++out.interior;
      }
      if (missed) {
        m |= kMissed;
        ++out.missed;
        ++(edge ? out.missed_perimeter : out.missed_interior);
      } else if (has_truth && true_m.at(u, v) > 0.0f &&
                 std::abs(double(d) - double(true_m.at(u, v))) > wrong_tolerance_m) {
        ++out.wrong;
      }
    }
  if (out.missed == 0) return;
  chessboard_distance(perimeter, b.dist);
  // Holes: 8-connected flood fill over missed person pixels (explicit stack, no recursion).
  b.visited.fill(0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (!(b.mask.at(u, v) & kMissed) || b.visited.at(u, v)) continue;
      Hole hole;
      hole.distance_px = kFar;
      b.stack.clear();
      b.stack.push_back(v * w + u);
      b.visited.at(u, v) = 1;
      while (!b.stack.empty()) {
        const int32_t p = b.stack.back();
        b.stack.pop_back();
        const int pu = p % w, pv = p / w;
        ++hole.pixels;
        hole.touches_perimeter |= (b.mask.at(pu, pv) & kPerimeter) != 0;
        hole.distance_px = std::min(hole.distance_px, b.dist.at(pu, pv));
        for (int dv = -1; dv <= 1; ++dv)
          for (int du = -1; du <= 1; ++du) {
            const int nu = pu + du, nv = pv + dv;
            if (!labels.inside(nu, nv) || b.visited.at(nu, nv) || !(b.mask.at(nu, nv) & kMissed)) continue;
            b.visited.at(nu, nv) = 1;
            b.stack.push_back(nv * w + nu);
          }
      }
      if (hole.touches_perimeter) hole.distance_px = 0;
      out.holes.push_back(hole);
    }
}

}  // namespace cellguard::eval
