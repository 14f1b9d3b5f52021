#include <gtest/gtest.h>

#include <random>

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
