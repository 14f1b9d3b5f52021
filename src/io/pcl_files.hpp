#pragma once
// Readers for the two PCL / OpenNI side files that come with real Kinect-class frames:
// organized PCD point clouds (to check our back-projection against PCL's) and the
// OpenNI grabber's intrinsics XML. Small on purpose: only what real frames need.
#include <filesystem>
#include <vector>

#include "core/geometry.hpp"
#include "core/workcell_config.hpp"

namespace cellguard::io {

// x, y, z of every point of a PCD v0.7 file (DATA ascii, binary or binary_compressed),
// row-major like the image for organized clouds; invalid points stay NaN.
struct PointCloudXyz {
  int width = 0;
  int height = 0;
  std::vector<Vec3f> points;
  const Vec3f& at(int u, int v) const { return points[size_t(v) * size_t(width) + size_t(u)]; }
};
// ConfigError naming the file for a malformed header, missing x/y/z float fields or
// truncated / corrupt data.
PointCloudXyz read_pcd_xyz(const std::filesystem::path& file);

// The <depth> block of an OpenNI grabber XML: focal lengths, principal point and
// z_multiplication_factor (metres per unit), mapped to Intrinsics and units per metre.
struct DepthCameraModel {
  Intrinsics intrinsics;
  double units_per_m = 1000.0;
};
DepthCameraModel read_openni_depth_xml(const std::filesystem::path& file);

}  // namespace cellguard::io
