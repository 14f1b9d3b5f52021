#include "core/lens.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace cellguard::lens {

Vec2d distort(const Coefficients& d, const Vec2d& xy) {
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  return {x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x),
          y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y};
}

Eigen::Matrix2d distort_jacobian(const Coefficients& d, const Vec2d& xy) {
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  const double g = d[0] + r2 * (2.0 * d[1] + 3.0 * r2 * d[4]);  // d radial / d r2
  const double off = 2.0 * x * y * g + 2.0 * d[2] * x + 2.0 * d[3] * y;
  Eigen::Matrix2d J;
  J << radial + 2.0 * x * x * g + 2.0 * d[2] * y + 6.0 * d[3] * x, off,
      off, radial + 2.0 * y * y * g + 6.0 * d[2] * y + 2.0 * d[3] * x;
  return J;
}

namespace {

// One damped Newton step on f(x) = distort(x) - target: the full step, halved until the
// residual shrinks (near strong distortion a full step can overshoot into a region where
// the polynomial grows without bound). False when no step helps.
bool newton_step(const Coefficients& d, const Vec2d& target, Vec2d& x, Vec2d& f) {
  const Eigen::Matrix2d J = distort_jacobian(d, x);
  const double det = J.determinant();
  if (!std::isfinite(det) || det == 0.0) return false;
  const Vec2d step = J.inverse() * f;
  double s = 1.0;
  for (int halving = 0; halving < 30; ++halving, s *= 0.5) {
    const Vec2d xn = x - s * step;
    const Vec2d fn = distort(d, xn) - target;
    if (fn.allFinite() && fn.norm() < f.norm()) {
      x = xn;
      f = fn;
      return true;
    }
  }
  return false;
}

// A root of distort(x) = target by Newton from the target itself, or nothing.
std::optional<Vec2d> newton_root(const Coefficients& d, const Vec2d& target) {
  // Newton, not the plain fixed-point iteration x <- x - (distort(x) - target): that one
  // diverges wherever the distortion's slope departs from 1 by more than 1 (strong
  // pincushion near the corners), although the lens is one-to-one there.
  const double tol = 1e-12 * std::max(1.0, target.norm());
  Vec2d x = target;
  Vec2d f = distort(d, x) - target;
  for (int it = 0; it < 50; ++it) {
    if (!f.allFinite()) return std::nullopt;
    if (f.norm() <= tol) return x;
    if (!newton_step(d, target, x, f)) return std::nullopt;
  }
  if (f.allFinite() && f.norm() <= tol) return x;
  return std::nullopt;
}

// Whether a real lens could image xy there: the radial factor is positive (a lens never
// moves a point across the optical axis) and the Jacobian determinant too (it does not
// mirror or flatten the neighbourhood). Elsewhere the polynomial has folded: a root there
// is a ray that looks away from its pixel.
bool on_lens_branch(const Coefficients& d, const Vec2d& xy) {
  const double r2 = xy.squaredNorm();
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  return radial > 0.0 && distort_jacobian(d, xy).determinant() > 0.0;
}

}  // namespace

std::optional<Vec2d> undistort(const Coefficients& d, const Vec2d& xy_distorted) {
  if (std::all_of(d.begin(), d.end(), [](double c) { return c == 0.0; })) return xy_distorted;
  const std::optional<Vec2d> x = newton_root(d, xy_distorted);
  if (x && on_lens_branch(d, *x)) return x;
  return std::nullopt;
}

std::string no_ray_message(const Coefficients& d, double u, double v) {
  return fmt::format("intrinsics.distortion [{}, {}, {}, {}, {}]: the lens model folds back or does not converge at "
                     "pixel ({:g}, {:g})",
                     d[0], d[1], d[2], d[3], d[4], u, v);
}

namespace {

// Walks lines of pixel positions, undistorting each and checking the properties that
// lens_problem() promises; stops at the first failure and says why.
class LensCheck {
 public:
  explicit LensCheck(const Intrinsics& k) : k_(k) {}

  // n + 1 positions from (u0, v0) in steps (du, dv), one of them zero. Along a row (du > 0)
  // the undistorted x must increase, along a column the undistorted y. The undistorted
  // points are kept (ends()) for spokes().
  bool line(double u0, double v0, double du, double dv, int n) {
    const int axis = du > 0 ? 0 : 1;
    std::optional<Vec2d> prev;
    for (int i = 0; i <= n; ++i) {
      const double u = u0 + i * du, v = v0 + i * dv;
      const std::optional<Vec2d> xy = ray_at(u, v);
      if (!xy) return false;
      if (prev && !((*xy)[axis] > (*prev)[axis])) return fail("folds back", u, v);
      prev = xy;
      ends_.push_back(*xy);
    }
    return true;
  }

  // Straight lines in undistorted coordinates from the optical axis to the undistorted
  // points kept so far (every `every`-th): along each the distorted point must move steadily
  // outwards, with a Jacobian determinant > 0. This catches a band of radii where the
  // lens turns back although every pixel has a ray: undistortion then lands beyond the
  // band, and points inside the band project onto pixels whose ray looks elsewhere.
  bool spokes(size_t every) {
    constexpr int kSteps = 128;
    for (size_t e = 0; e < ends_.size(); e += every) {
      const Vec2d end = ends_[e];
      Vec2d prev = Vec2d::Zero();  // distort(0) = 0
      for (int i = 1; i <= kSteps; ++i) {
        const Vec2d p = end * (double(i) / kSteps);
        const Vec2d q = distort(k_.distortion, p);
        if (!((q - prev).dot(end) > 0.0) || !(distort_jacobian(k_.distortion, p).determinant() > 0.0))
          return fail("folds back", k_.fx * q.x() + k_.cx, k_.fy * q.y() + k_.cy);
        prev = q;
      }
    }
    return true;
  }

  size_t kept() const { return ends_.size(); }
  std::optional<std::string> problem;

 private:
  std::optional<Vec2d> ray_at(double u, double v) {
    const Vec2d target((u - k_.cx) / k_.fx, (v - k_.cy) / k_.fy);
    const std::optional<Vec2d> xy = newton_root(k_.distortion, target);
    // The round trip in pixels: where a point on this ray projects back to.
    const auto off_px = [&](const Vec2d& e) { return std::max(std::abs(e.x() * k_.fx), std::abs(e.y() * k_.fy)); };
    if (!xy || !(off_px(distort(k_.distortion, *xy) - target) <= 1e-6)) {
      fail("does not converge", u, v);
      return std::nullopt;
    }
    // A root off the lens branch: the pixel's ray would look elsewhere (undistort() refuses it).
    if (!on_lens_branch(k_.distortion, *xy)) {
      fail("folds back", u, v);
      return std::nullopt;
    }
    return xy;
  }

  bool fail(std::string_view what, double u, double v) {
    problem = fmt::format("the lens model {} at pixel ({:.6g}, {:.6g})", what, u, v);
    return false;
  }

  const Intrinsics& k_;
  std::vector<Vec2d> ends_;
};

}  // namespace

std::optional<std::string> lens_problem(const Intrinsics& k, int width_px, int height_px) {
  if (!k.has_distortion()) return std::nullopt;
  LensCheck c(k);
  const double w = width_px, h = height_px;
  const double u0 = -0.5, v0 = -0.5, u1 = w - 0.5, v1 = h - 0.5;  // outer pixel corners
  // The border every half pixel (corners and centres), where distortion is strongest.
  const bool border = c.line(u0, v0, 0.5, 0.0, 2 * width_px) && c.line(u0, v1, 0.5, 0.0, 2 * width_px) &&
                      c.line(u0, v0, 0.0, 0.5, 2 * height_px) && c.line(u1, v0, 0.0, 0.5, 2 * height_px);
  // About 1000 spokes out to the border cover every direction of the image.
  if (!border || !c.spokes(std::max<size_t>(1, c.kept() / 1000))) return c.problem;
  // Inside, a coarse grid of rows and columns.
  constexpr int kGrid = 16;
  for (int j = 1; j < kGrid; ++j) {
    const bool row = c.line(u0, v0 + j * h / kGrid, w / kGrid, 0.0, kGrid);
    if (!row || !c.line(u0 + j * w / kGrid, v0, 0.0, h / kGrid, kGrid)) return c.problem;
  }
  return std::nullopt;
}

}  // namespace cellguard::lens
