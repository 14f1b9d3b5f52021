// The lens model (core/lens.hpp): the Jacobian is the derivative of distort(), undistort()
// inverts distort() for real lenses, and lens_problem() accepts real lenses while it rejects
// the coefficient sets that crashed the ray caster (QA F2), saying where.
#include <gtest/gtest.h>

#include <random>

#include "core/lens.hpp"

using namespace cellguard;

namespace {

// A Kinect-like calibration (640 x 480, 525 px focal length) and a Kinect-like distortion.
constexpr lens::Coefficients kKinect{0.2, -0.5, 0.001, 0.001, 0.3};
// The testbed's range camera (176 x 144), the sensor QA's crashing inputs were given to.
Intrinsics testbed_range(const lens::Coefficients& d) { return {220.0, 231.0, 87.5, 71.5, d}; }
Intrinsics kinect(const lens::Coefficients& d) { return {525.0, 525.0, 319.5, 239.5, d}; }

}  // namespace

TEST(Lens, JacobianIsTheDerivativeOfDistort) {
  const lens::Coefficients d{-0.12, 0.03, 0.001, -0.0008, -0.002};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> c(-0.8, 0.8);
  constexpr double h = 1e-6;
  for (int i = 0; i < 200; ++i) {
    const Vec2d xy(c(rng), c(rng));
    const Eigen::Matrix2d J = lens::distort_jacobian(d, xy);
    for (int a = 0; a < 2; ++a) {
      const Vec2d e = Vec2d::Unit(a) * h;
      const Vec2d numeric = (lens::distort(d, xy + e) - lens::distort(d, xy - e)) / (2 * h);
      EXPECT_NEAR((J.col(a) - numeric).norm(), 0.0, 1e-8) << "at " << xy.transpose() << " column " << a;
    }
  }
}

TEST(Lens, UndistortInvertsDistortOverAKinectImage) {
  const Intrinsics k = kinect(kKinect);
  for (int v = 0; v < 480; v += 7)
    for (int u = 0; u < 640; u += 7) {
      const Vec2d target((u - k.cx) / k.fx, (v - k.cy) / k.fy);
      const auto xy = lens::undistort(k.distortion, target);
      ASSERT_TRUE(xy) << u << ", " << v;
      EXPECT_NEAR((lens::distort(k.distortion, *xy) - target).norm(), 0.0, 1e-12);
    }
}

// The plain fixed-point iteration x <- x - (distort(x) - target) diverges once the radial
// slope exceeds 2 (3 k1 r^2 > 1); Newton still finds the one-to-one lens's inverse.
TEST(Lens, UndistortConvergesWhereTheFixedPointIterationDiverges) {
  const lens::Coefficients d{1.0, 0, 0, 0, 0};
  const Vec2d truth(0.7, 0.1);  // 3 k1 r^2 = 1.5
  const auto xy = lens::undistort(d, lens::distort(d, truth));
  ASSERT_TRUE(xy);
  EXPECT_NEAR((*xy - truth).norm(), 0.0, 1e-12);
}

TEST(Lens, UndistortWithoutDistortionIsTheIdentity) {
  const Vec2d p(0.3, -0.2);
  EXPECT_EQ(*lens::undistort({0, 0, 0, 0, 0}, p), p);
}

// k1 = -1: the distorted radius r (1 - r^2) never exceeds 2 / (3 sqrt 3) = 0.385 on the
// pixel's side; beyond it the only roots lie across the optical axis (r > 1, where the
// radial factor turns negative), rays that look away from the pixel: undistort() refuses
// them rather than hand out a wrong ray.
TEST(Lens, UndistortRefusesARootAcrossTheAxis) {
  const lens::Coefficients d{-1, 0, 0, 0, 0};
  const Vec2d mirrored = Vec2d(0.4, 0.3).normalized() * -1.2;  // 1.2 (1 - 1.44) = -0.528
  EXPECT_NEAR((lens::distort(d, mirrored) - Vec2d(0.4224, 0.3168)).norm(), 0.0, 1e-12);
  EXPECT_FALSE(lens::undistort(d, Vec2d(0.4224, 0.3168)));
  const auto inside = lens::undistort(d, Vec2d(0.2, 0.1));
  ASSERT_TRUE(inside);
  EXPECT_NEAR((lens::distort(d, *inside) - Vec2d(0.2, 0.1)).norm(), 0.0, 1e-12);
  EXPECT_GT(inside->dot(Vec2d(0.2, 0.1)), 0.0);
}

TEST(Lens, RealLensesHaveNoProblem) {
  EXPECT_EQ(lens::lens_problem(kinect(kKinect), 640, 480), std::nullopt);
  EXPECT_EQ(lens::lens_problem(kinect({0, 0, 0, 0, 0}), 640, 480), std::nullopt);
  // tests/sensors/camera_model_test.cpp's and tests/io/recording_test.cpp's lenses
  EXPECT_EQ(lens::lens_problem({426.0, 386.0, 255.5, 159.5, {-0.12, 0.03, 0.001, -0.0008, -0.002}}, 512, 320),
            std::nullopt);
  EXPECT_EQ(lens::lens_problem({35, 35, 19.5, 9.5, {0.1, -0.05, 0.001, 0.002, 0.0}}, 40, 20), std::nullopt);
  // QA's inputs that ran without a crash: strong but one-to-one over this image
  for (const lens::Coefficients& d : {lens::Coefficients{-0.5, 0, 0, 0, 0}, lens::Coefficients{2, 0, 0, 0, 0},
                                      lens::Coefficients{0.5, 0.5, 0, 0, 0.5}})
    EXPECT_EQ(lens::lens_problem(testbed_range(d), 176, 144), std::nullopt) << d[0];
}

TEST(Lens, CrashingLensesAreRejectedWithThePixel) {
  EXPECT_EQ(lens::lens_problem(testbed_range({-1, 0, 0, 0, 0}), 176, 144),
            "the lens model does not converge at pixel (-0.5, -0.5)");
  EXPECT_EQ(lens::lens_problem(testbed_range({0, 0, 0.5, 0.5, 0}), 176, 144),
            "the lens model does not converge at pixel (-0.5, -0.5)");
  EXPECT_EQ(lens::lens_problem(testbed_range({1e6, -1e6, 1e6, 1e6, 1e6}), 176, 144),
            "the lens model does not converge at pixel (-0.5, -0.5)");
}

// A lens whose radial slope turns negative in a band of radii inside the image: every pixel
// still has a ray (the border's on the branch beyond the band, so rows and columns stay
// monotonic), but the rays in the band project onto pixels that have another ray. The
// spokes from the optical axis find the band; the pixel named is where it folds.
TEST(Lens, ALensThatFoldsInsideTheImageIsRejected) {
  // r (1 - 0.9 r^2 + 0.3 r^4): slope 1 - 2.7 r^2 + 1.5 r^4 < 0 for r^2 in (0.52, 1.28); the
  // border of the 200 x 200 px image at fx 100 lies at a distorted radius >= 1.
  EXPECT_EQ(lens::lens_problem({100, 100, 99.5, 99.5, {-0.9, 0.3, 0, 0, 0}}, 200, 200),
            "the lens model folds back at pixel (68.2449, 68.2449)");
}
