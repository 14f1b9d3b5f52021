#include <gtest/gtest.h>

#include <random>

#include "core/config_error.hpp"
#include "core/lens.hpp"
#include "sensors/camera_model.hpp"
#include "sensors/point_cloud.hpp"

namespace cellguard {
namespace {

Intrinsics intrinsics(bool distorted) {
  Intrinsics k{426.0, 386.0, 255.5, 159.5, {0, 0, 0, 0, 0}};
  if (distorted) k.distortion = {-0.12, 0.03, 0.001, -0.0008, -0.002};
  return k;
}

TEST(CameraModel, ProjectUnprojectRoundTrip) {
  for (bool distorted : {false, true}) {
    const CameraModel cam(intrinsics(distorted), 512, 320);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0, 511), v(0, 319), z(0.3, 6.0);
    for (int i = 0; i < 5000; ++i) {
      const Vec2d px(u(rng), v(rng));
      const Vec3d p = cam.unproject(px) * z(rng);
      Vec2d back;
      ASSERT_TRUE(cam.project(p, back));
      EXPECT_NEAR((back - px).norm(), 0.0, 1e-6) << "distorted " << distorted;
    }
  }
}

TEST(CameraModel, PointsBehindTheCameraDoNotProject) {
  const CameraModel cam(intrinsics(false), 512, 320);
  Vec2d uv;
  EXPECT_FALSE(cam.project({0.1, 0.1, -1.0}, uv));
  EXPECT_FALSE(cam.project({0.1, 0.1, 0.0}, uv));
}

TEST(CameraModel, PrincipalPointIsTheOpticalAxis) {
  const CameraModel cam(intrinsics(true), 512, 320);
  const Vec3d r = cam.unproject({255.5, 159.5});
  EXPECT_NEAR(r.x(), 0.0, 1e-12);
  EXPECT_NEAR(r.y(), 0.0, 1e-12);
  EXPECT_EQ(r.z(), 1.0);
}

TEST(DepthToPoints, InvalidPixelsGiveNoPoint) {
  const CameraModel cam(intrinsics(false), 4, 2);
  const PixelRays rays(cam);
  Image<float> d(4, 2, 2.0f);
  d.at(0, 0) = 0.0f;
  d.at(1, 0) = std::numeric_limits<float>::quiet_NaN();
  d.at(2, 0) = 7.0f;   // beyond max range
  d.at(3, 0) = 0.05f;  // below min range
  d.at(0, 1) = std::numeric_limits<float>::infinity();
  PointCloud pc;
  pc.reserve_for(8);
  const Pose3d T = Pose3d(Eigen::Translation3d(1, 2, 3));
  EXPECT_EQ(depth_to_points(rays, d, {0.1f, 6.0f}, T, pc), 3);
  EXPECT_EQ(pc.pixel, (std::vector<int32_t>{5, 6, 7}));
  // z-depth 2 along pixel (1, 1)'s ray, shifted by T.
  const Vec3d want = cam.unproject({1, 1}) * 2.0 + Vec3d(1, 2, 3);
  EXPECT_NEAR((pc.points_m[0].cast<double>() - want).norm(), 0.0, 1e-5);
}

TEST(DepthToPoints, PointsReprojectToTheirPixels) {
  const CameraModel cam(intrinsics(true), 64, 48);
  const PixelRays rays(cam);
  Image<float> d(64, 48);
  for (int64_t i = 0; i < d.size(); ++i) d[i] = 0.5f + 0.01f * float(i % 97);
  PointCloud pc;
  depth_to_points(rays, d, {0.1f, 6.0f}, Pose3d::Identity(), pc);
  ASSERT_EQ(pc.size(), d.size());
  for (int64_t i = 0; i < pc.size(); ++i) {
    Vec2d uv;
    ASSERT_TRUE(cam.project(pc.points_m[size_t(i)].cast<double>(), uv));
    EXPECT_NEAR(uv.x(), double(pc.pixel[size_t(i)] % 64), 1e-3);
    EXPECT_NEAR(uv.y(), double(pc.pixel[size_t(i)] / 64), 1e-3);
    EXPECT_NEAR(pc.points_m[size_t(i)].z(), d[pc.pixel[size_t(i)]], 1e-6);
  }
}

// One copy of the formula: the camera model is core/lens.hpp's, the one the config check
// verified at load.
TEST(CameraModel, DistortionIsTheLensModel) {
  const CameraModel cam(intrinsics(true), 512, 320);
  for (const Vec2d& xy : {Vec2d(0.3, -0.2), Vec2d(-0.55, 0.4), Vec2d(0, 0)}) {
    EXPECT_EQ(cam.distort(xy), lens::distort(intrinsics(true).distortion, xy));
    EXPECT_EQ(*cam.undistort(xy), *lens::undistort(intrinsics(true).distortion, xy));
  }
}

// A Kinect-like lens (640 x 480, strong k2 and k3): rays and pixels agree over the whole image.
TEST(CameraModel, KinectLikeLensRoundTripsEveryPixel) {
  const CameraModel cam({525.0, 525.0, 319.5, 239.5, {0.2, -0.5, 0.001, 0.001, 0.3}}, 640, 480);
  const PixelRays rays(cam);
  for (int v = 0; v < 480; v += 3)
    for (int u = 0; u < 640; u += 3) {
      Vec2d back;
      ASSERT_TRUE(cam.project(rays.ray(u, v).cast<double>(), back));
      EXPECT_NEAR((back - Vec2d(u, v)).norm(), 0.0, 1e-3) << u << ", " << v;
    }
}

// QA F2: intrinsics built in code (not loaded, so not checked) with a lens that cannot be
// inverted give a ConfigError naming the pixel, not NaN rays that crash the ray caster.
TEST(CameraModel, AnInvertibleLensIsRequiredForRays) {
  const Intrinsics bad{220.0, 231.0, 87.5, 71.5, {-1.0, 0, 0, 0, 0}};
  const CameraModel cam(bad, 176, 144);
  EXPECT_FALSE(cam.undistort(Vec2d((-0.5 - 87.5) / 220.0, (-0.5 - 71.5) / 231.0)));
  try {
    (void)cam.unproject({0, 0});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "intrinsics.distortion [-1, 0, 0, 0, 0]: the lens model folds back or does not converge at pixel (0, 0) "
              "of the 176 x 144 px image (no ray)");
  }
  EXPECT_THROW(PixelRays{cam}, ConfigError);
  // The middle of the image still has its ray.
  const Vec3d r = cam.unproject({87.5, 71.5});
  EXPECT_TRUE(r.allFinite());
}

TEST(Disparity, DepthIsFocalTimesBaselineOverDisparity) {
  Image<float> disp(3, 1);
  disp[0] = 10.0f;
  disp[1] = 0.0f;
  disp[2] = std::numeric_limits<float>::quiet_NaN();
  Image<float> depth;
  depth_from_disparity(disp, 426.0, 0.22, depth);
  EXPECT_FLOAT_EQ(depth[0], float(426.0 * 0.22 / 10.0));
  EXPECT_EQ(depth[1], 0.0f);
  EXPECT_EQ(depth[2], 0.0f);
}

}  // namespace
}  // namespace cellguard
