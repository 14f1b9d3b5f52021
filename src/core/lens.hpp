#pragma once
// Brown-Conrady lens distortion (OpenCV order k1 k2 p1 p2 k3) on normalised image
// coordinates (x/z, y/z). The one copy of the formula: the camera model (sensors), the
// simulator's pixel rays (sim) and the config check (workcell_config.cpp) all call it, so
// the check at load time is a check of exactly the maths that runs later.
#include <array>
#include <optional>
#include <string>

#include "core/geometry.hpp"
#include "core/workcell_config.hpp"

namespace cellguard::lens {

using Coefficients = std::array<double, 5>;  // k1 k2 p1 p2 k3

// Undistorted normalised coordinates -> distorted normalised coordinates.
Vec2d distort(const Coefficients& d, const Vec2d& xy);
// d distort / d xy at xy (rows: distorted x, y).
Eigen::Matrix2d distort_jacobian(const Coefficients& d, const Vec2d& xy);

// The point that distort() maps to xy_distorted, by damped Newton iteration from
// xy_distorted itself. Nullopt when no finite solution is found within a residual of 1e-12
// (relative) in 50 steps, or when the solution lies where the polynomial has folded (radial
// factor or Jacobian determinant <= 0: a ray across the axis or mirrored, looking away from
// its pixel).
std::optional<Vec2d> undistort(const Coefficients& d, const Vec2d& xy_distorted);
// "intrinsics.distortion [k1, ...]: the lens model folds back or does not converge at pixel
// (u, v)": the error when undistort() has no ray for a pixel.
std::string no_ray_message(const Coefficients& d, double u, double v);

// Why this lens cannot serve a width x height image, or nothing. Over the whole image, from
// pixel corner (-0.5, -0.5) to (w - 0.5, h - 0.5) (every half pixel along the border, where
// distortion is strongest, and a 17 x 17 grid inside): undistortion must converge to a
// finite point that distorts back to the pixel within 1e-6 px, the map must preserve
// orientation there (Jacobian determinant > 0), and it must be monotonic along image rows
// and columns. And on straight lines from the optical axis out to the border's rays the
// lens must not turn back. A lens that fails gives NaN or crossing pixel rays (which crash
// the ray caster) or puts points at the wrong pixel. The text reads "the lens model folds
// back at pixel (u, v)" or "the lens model does not converge at pixel (u, v)".
std::optional<std::string> lens_problem(const Intrinsics& k, int width_px, int height_px);

}  // namespace cellguard::lens
