// The real-sensor path: real Kinect-class frames from /work/shared/data/depth load with
// their documented depth scale and intrinsics, and back-project onto PCL's own cloud.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/config_error.hpp"
#include "io/depth_image.hpp"
#include "io/image_read.hpp"
#include "io/image_write.hpp"
#include "io/pcl_files.hpp"
#include "io_test_util.hpp"

namespace cellguard::io {
namespace {

namespace fs = std::filesystem;

fs::path depth_dir() { return test::shared_depth_dir(); }
fs::path pcl_dir() { return depth_dir() / "pcl_openni_grabber"; }
fs::path tum_dir() { return depth_dir() / "tum_rgbd_kinect"; }
const char* k_frame = "frame_20121214T142255.814212";

fs::path temp_dir(const std::string& name) { return test::fresh_temp_dir(name); }

TEST(DepthImage, PclTiffBackProjectsOntoPclCloud) {
  const DepthCameraModel cam = read_openni_depth_xml(pcl_dir() / (std::string(k_frame) + ".xml"));
  EXPECT_EQ(cam.intrinsics.fx, 525.0);
  EXPECT_EQ(cam.intrinsics.cx, 320.0);
  EXPECT_EQ(cam.intrinsics.cy, 240.0);
  EXPECT_NEAR(cam.units_per_m, 1000.0, 1e-9);

  const Image<float> depth = read_depth_image(pcl_dir() / (std::string(k_frame) + "_depth.tiff"), cam.units_per_m);
  const PointCloudXyz cloud = read_pcd_xyz(pcl_dir() / (std::string(k_frame) + ".pcd"));
  ASSERT_EQ(depth.width(), 640);
  ASSERT_EQ(depth.height(), 480);
  ASSERT_EQ(cloud.width, 640);
  ASSERT_EQ(cloud.height, 480);

  double max_err_m = 0;
  int64_t valid = 0, mask_mismatch = 0;
  for (int v = 0; v < depth.height(); ++v)
    for (int u = 0; u < depth.width(); ++u) {
      const double z = depth.at(u, v);
      const Vec3f& p = cloud.at(u, v);
      if ((z == 0) != std::isnan(p.z())) ++mask_mismatch;
      if (z == 0) continue;
      ++valid;
      const Vec3d q((u - cam.intrinsics.cx) * z / cam.intrinsics.fx, (v - cam.intrinsics.cy) * z / cam.intrinsics.fy, z);
      max_err_m = std::max(max_err_m, (q - p.cast<double>()).cwiseAbs().maxCoeff());
    }
  EXPECT_EQ(mask_mismatch, 0);
  EXPECT_EQ(valid, 271575);  // SOURCE.md reference value
  EXPECT_LT(max_err_m, 2e-7);
  // A half-pixel principal-point slip would be ~1.6 mm: this pair detects it.
  EXPECT_NEAR(depth.at(320, 240), 0.854f, 1e-7);
  EXPECT_NEAR(depth.at(100, 100), 1.268f, 1e-7);
  EXPECT_EQ(depth.at(0, 0), 0.0f);
}

TEST(DepthImage, TiffAndPgmTwinsAgreeExactly) {
  for (const char* f : {"frame_20121214T142255.814212", "frame_20121214T142256.068683"}) {
    const auto tiff = read_u16_image(pcl_dir() / (std::string(f) + "_depth.tiff"));
    const auto pgm = read_u16_image(pcl_dir() / (std::string(f) + "_depth.pgm"));
    EXPECT_TRUE(tiff == pgm) << f;
  }
  const auto second = read_u16_image(pcl_dir() / "frame_20121214T142256.068683_depth.tiff");
  EXPECT_EQ(second.at(320, 240), 860);
  EXPECT_EQ(second.at(500, 400), 789);
}

TEST(DepthImage, TumPngMatchesPgmTwinAndReferenceValues) {
  const auto png = read_u16_image(tum_dir() / "TUM_depth.png");
  const auto pgm = read_u16_image(tum_dir() / "TUM_depth.pgm");
  ASSERT_TRUE(png == pgm);
  int64_t valid = 0, sum = 0;
  uint16_t lo = 65535, hi = 0;
  for (int64_t i = 0; i < png.size(); ++i) {
    sum += png[i];
    if (png[i] == 0) continue;
    ++valid;
    lo = std::min(lo, png[i]);
    hi = std::max(hi, png[i]);
  }
  EXPECT_EQ(valid, 248250);
  EXPECT_EQ(sum, 3074716315);
  EXPECT_EQ(lo, 7320);
  EXPECT_EQ(hi, 46655);

  const Image<float> d = read_depth_image(tum_dir() / "TUM_depth.png", k_units_per_m_tum);
  EXPECT_FLOAT_EQ(d.at(320, 240), 2.184f);
  EXPECT_FLOAT_EQ(d.at(100, 100), 2.241f);
  EXPECT_FLOAT_EQ(d.at(500, 400), 2.333f);
  EXPECT_EQ(d.at(0, 0), 0.0f);
  float dmin = 1e9f, dmax = 0;
  for (int64_t i = 0; i < d.size(); ++i)
    if (d[i] > 0) dmin = std::min(dmin, d[i]), dmax = std::max(dmax, d[i]);
  EXPECT_NEAR(dmin, 1.464, 1e-6);
  EXPECT_NEAR(dmax, 9.331, 1e-6);
  // Kinect intrinsics of TUM (525, 319.5, 239.5): the centre pixel lands where SOURCE.md says.
  EXPECT_NEAR((320 - 319.5) * d.at(320, 240) / 525.0, 0.002080, 1e-6);
  EXPECT_NEAR((100 - 319.5) * d.at(100, 100) / 525.0, -0.936951, 1e-6);
}

TEST(DepthImage, MillimetrePngRoundTripIsOneMillimetreQuantisation) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> z(0.0f, 70.0f);
  Image<float> d(97, 61);
  for (int64_t i = 0; i < d.size(); ++i) d[i] = z(rng);
  d.at(0, 0) = std::nanf("");
  d.at(1, 0) = -1.0f;
  d.at(2, 0) = INFINITY;
  d.at(3, 0) = 65.535f;
  d.at(4, 0) = 65.5364f;  // rounds to 65536 mm: does not fit, invalid
  d.at(5, 0) = 0.0004f;   // rounds to 0 mm: invalid
  const fs::path dir = temp_dir("mm");
  write_depth_png_mm(dir / "d.png", d);
  const auto hdr = read_png_header(dir / "d.png");
  ASSERT_TRUE(hdr);
  EXPECT_EQ(hdr->bit_depth, 16);
  EXPECT_EQ(hdr->color_type, 0);
  const Image<float> back = read_depth_image(dir / "d.png", k_units_per_m_mm);
  ASSERT_EQ(back.width(), 97);
  for (int64_t i = 0; i < d.size(); ++i) {
    const float in = d[i];
    const bool fits = std::isfinite(in) && in > 0.0005f && in < 65.5355f;
    if (!fits) {
      EXPECT_EQ(back[i], 0.0f) << i << " " << in;
    } else {
      EXPECT_LE(std::abs(back[i] - in), 0.0005f + 1e-6f) << i;
    }
  }
  EXPECT_FLOAT_EQ(back.at(3, 0), 65.535f);
  fs::remove_all(dir);
}

TEST(DepthImage, BadFilesAreConfigErrorsNamingTheFile) {
  const fs::path dir = temp_dir("bad");
  try {
    read_depth_image(dir / "missing.png", 1000);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.png"), std::string::npos);
  }
  Image<uint8_t> gray(4, 3, 7);
  write_png(dir / "gray8.png", gray);
  try {
    read_depth_image(dir / "gray8.png", 1000);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("expected a 16-bit single-channel image, got a 8-bit 1-channel"),
              std::string::npos)
        << e.what();
  }
  { std::ofstream(dir / "junk.png") << "not a png at all"; }
  EXPECT_THROW(read_depth_image(dir / "junk.png", 1000), ConfigError);
  EXPECT_FALSE(read_png_header(dir / "junk.png"));
  EXPECT_THROW(read_depth_image(tum_dir() / "TUM_depth.png", 0.0), ConfigError);
  fs::remove_all(dir);
}

TEST(Pcd, AsciiAndBinaryMatchCompressed) {
  // Rewrite a patch of the real compressed cloud as ascii and binary PCDs; all three agree.
  const PointCloudXyz ref = read_pcd_xyz(pcl_dir() / (std::string(k_frame) + ".pcd"));
  const int w = 8, h = 3;
  const fs::path dir = temp_dir("pcd");
  std::string header = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z i\nSIZE 4 4 4 2\nTYPE F F F U\nCOUNT 1 1 1 1\n";
  header += "WIDTH " + std::to_string(w) + "\nHEIGHT " + std::to_string(h) + "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
            std::to_string(w * h) + "\n";
  std::ofstream ascii(dir / "a.pcd"), binary(dir / "b.pcd", std::ios::binary);
  ascii << header << "DATA ascii\n";
  binary << header << "DATA binary\n";
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Vec3f& p = ref.at(u * 37, v * 91);
      char buf[128];
      std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g 5\n", p.x(), p.y(), p.z());
      ascii << buf;
      binary.write(reinterpret_cast<const char*>(p.data()), 12);
      const uint16_t i = 5;
      binary.write(reinterpret_cast<const char*>(&i), 2);
    }
  ascii.close();
  binary.close();
  const auto a = read_pcd_xyz(dir / "a.pcd");
  const auto b = read_pcd_xyz(dir / "b.pcd");
  int nan_count = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Vec3f& p = ref.at(u * 37, v * 91);
      for (int k = 0; k < 3; ++k) {
        if (std::isnan(p[k])) {
          ++nan_count;
          EXPECT_TRUE(std::isnan(a.at(u, v)[k]) && std::isnan(b.at(u, v)[k]));
        } else {
          EXPECT_EQ(a.at(u, v)[k], p[k]);
          EXPECT_EQ(b.at(u, v)[k], p[k]);
        }
      }
    }
  EXPECT_GT(nan_count, 0);  // the patch includes the invalid corner (0,0)
  fs::remove_all(dir);
}

TEST(Pcd, CorruptFilesAreConfigErrors) {
  const fs::path dir = temp_dir("pcdbad");
  { std::ofstream(dir / "nodata.pcd") << "VERSION 0.7\nFIELDS x y z\nWIDTH 1\nHEIGHT 1\n"; }
  EXPECT_THROW(read_pcd_xyz(dir / "nodata.pcd"), ConfigError);
  { std::ofstream(dir / "short.pcd") << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 4\nHEIGHT 1\nDATA binary\nabc"; }
  EXPECT_THROW(read_pcd_xyz(dir / "short.pcd"), ConfigError);
  {
    std::ofstream f(dir / "lzf.pcd", std::ios::binary);
    f << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nDATA binary_compressed\n";
    const uint32_t sizes[2] = {4, 24};
    f.write(reinterpret_cast<const char*>(sizes), 8);
    f << "\xff\xff\xff\xff";  // back reference before the start
  }
  EXPECT_THROW(read_pcd_xyz(dir / "lzf.pcd"), ConfigError);
  EXPECT_THROW(read_pcd_xyz(dir / "absent.pcd"), ConfigError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cellguard::io
