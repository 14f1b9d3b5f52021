// Damaged or out-of-scale meshes of a real robot (the UR10e, copied to a temp folder) must
// be rejected at load time with a message naming the URDF, the link, the mesh file and the
// problem: never a crash, a hang, a huge allocation or a misleading message.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <random>

#include "core/config_error.hpp"
#include "robot/voxel_model.hpp"
#include "robot_test_util.hpp"

namespace cellguard {
namespace {

namespace fs = std::filesystem;

const char* kUpperarm = "meshes/ur10e/collision/upperarm.stl";

// A writable copy of the ur10e folder (the shared data is read-only).
fs::path copy_ur10e(const test::TempDir& dir) {
  const fs::path to = dir.path / "ur10e";
  fs::copy(test::robots_dir() / "ur10e", to, fs::copy_options::recursive);
  fs::permissions(to, fs::perms::owner_all, fs::perm_options::add);
  for (const auto& e : fs::recursive_directory_iterator(to))
    fs::permissions(e.path(), fs::perms::owner_read | fs::perms::owner_write | fs::perms::owner_exec,
                    fs::perm_options::add);
  return to;
}

std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void write_bytes(const fs::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
}

// Binary STL: 80-byte header, uint32 count, then 50 bytes per triangle (normal, three
// vertices of three floats, 2 attribute bytes). Calls `edit(vertex_index, xyz)` on each vertex.
void edit_stl(const fs::path& file, const std::function<void(size_t, float*)>& edit) {
  std::string b = read_bytes(file);
  uint32_t n = 0;
  std::memcpy(&n, b.data() + 80, 4);
  ASSERT_EQ(b.size(), 84 + 50 * size_t(n)) << "not a binary STL: " << file;
  for (size_t t = 0; t < n; ++t)
    for (size_t v = 0; v < 3; ++v) {
      float xyz[3];
      char* at = b.data() + 84 + 50 * t + 12 + 12 * v;
      std::memcpy(xyz, at, 12);
      edit(3 * t + v, xyz);
      std::memcpy(at, xyz, 12);
    }
  write_bytes(file, b);
}

// Loads the robot and returns the ConfigError message ("" if it loaded).
std::string load_error(const fs::path& urdf, double voxel_m = 0.05) {
  try {
    RobotModel::load(robot_config_for(urdf, 6.0, "ur10e"), test::test_grid(voxel_m));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void expect_mentions(const std::string& msg, std::initializer_list<const char*> words) {
  ASSERT_FALSE(msg.empty()) << "loaded without an error";
  for (const char* w : words) EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
}

// Sets one coordinate of the vertices of triangle 100 (every copy of that point).
void set_one_vertex(const fs::path& stl, float x) {
  edit_stl(stl, [x](size_t v, float* p) {
    if (v == 300) p[0] = x;
  });
}

TEST(MeshInput, NanVertexIsReportedAsNotFinite) {
  test::TempDir dir;
  const fs::path robot = copy_ur10e(dir);
  set_one_vertex(robot / kUpperarm, std::numeric_limits<float>::quiet_NaN());
  const std::string msg = load_error(robot / "robot.urdf");
  expect_mentions(msg, {"robot.urdf", "link 'upper_arm_link'", "upperarm.stl", "triangle 100", "not finite"});
  EXPECT_EQ(msg.find("no triangles"), std::string::npos) << msg;
}

TEST(MeshInput, InfiniteVertexIsReportedAsNotFinite) {
  test::TempDir dir;
  const fs::path robot = copy_ur10e(dir);
  set_one_vertex(robot / kUpperarm, std::numeric_limits<float>::infinity());
  expect_mentions(load_error(robot / "robot.urdf"), {"upper_arm_link", "upperarm.stl", "not finite"});
}

// 1000 m used to hang the voxelizer, 1e6 and 1e30 m to overflow its grid size.
TEST(MeshInput, FarVertexIsRejectedWithTheLinkBound) {
  for (const float x : {1000.f, 1e6f, 1e30f}) {
    test::TempDir dir;
    const fs::path robot = copy_ur10e(dir);
    set_one_vertex(robot / kUpperarm, x);
    const std::string msg = load_error(robot / "robot.urdf");
    expect_mentions(msg, {"robot.urdf", "link 'upper_arm_link'", "upperarm.stl", "within 20 m of the link origin"});
    // One stray vertex is no unit mistake: no millimetre hint.
    EXPECT_EQ(msg.find("millimetres"), std::string::npos) << msg;
  }
}

TEST(MeshInput, MeshInMillimetresGetsAScaleHint) {
  test::TempDir dir;
  const fs::path robot = copy_ur10e(dir);
  edit_stl(robot / kUpperarm, [](size_t, float* p) {
    for (int c = 0; c < 3; ++c) p[c] *= 1000.f;
  });
  expect_mentions(load_error(robot / "robot.urdf"),
                  {"link 'upper_arm_link'", "upperarm.stl", "within 20 m", "scale=\"0.001 0.001 0.001\""});
}

// Gives the upper arm's <mesh> in the copied URDF a scale attribute.
void set_upperarm_scale(const fs::path& robot, const std::string& scale) {
  std::string urdf = read_bytes(robot / "robot.urdf");
  const std::string from = std::string("<mesh filename=\"") + kUpperarm + "\"/>";
  const auto at = urdf.find(from);
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, from.size(), std::string("<mesh filename=\"") + kUpperarm + "\" scale=\"" + scale + "\"/>");
  write_bytes(robot / "robot.urdf", urdf);
}

TEST(MeshInput, UrdfScaleOfAThousandGetsAScaleHint) {
  test::TempDir dir;
  const fs::path robot = copy_ur10e(dir);
  set_upperarm_scale(robot, "1000 1000 1000");
  expect_mentions(load_error(robot / "robot.urdf"),
                  {"link 'upper_arm_link'", "scale=\"1000 1000 1000\"", "within 20 m", "scale=\"0.001 0.001 0.001\""});
}

TEST(MeshInput, ZeroScaleIsRejected) {
  test::TempDir dir;
  const fs::path robot = copy_ur10e(dir);
  set_upperarm_scale(robot, "1 0 1");
  expect_mentions(load_error(robot / "robot.urdf"), {"upper_arm_link", "upperarm.stl", "scale", "non-zero"});
}

// Every 7th byte after the triangle count randomised (QA's garbled mesh): NaNs, huge and
// tiny floats. Whatever comes out, it is a ConfigError naming the mesh, never a crash.
TEST(MeshInput, GarbledTriangleDataIsAnError) {
  for (const uint32_t seed : {1u, 2u, 3u}) {
    test::TempDir dir;
    const fs::path robot = copy_ur10e(dir);
    std::string b = read_bytes(robot / kUpperarm);
    std::mt19937 rng(seed);
    for (size_t i = 84; i < b.size(); i += 7) b[i] = char(rng() & 0xff);
    write_bytes(robot / kUpperarm, b);
    expect_mentions(load_error(robot / "robot.urdf"), {"upper_arm_link", "upperarm.stl"});
  }
}

// A tool mesh is bounded like a link mesh.
TEST(MeshInput, ToolMeshInMillimetresIsRejected) {
  RobotConfig c = test::test_config("ur10e");
  ToolConfig t;
  t.id = "gripper";
  t.link = "tool0";
  t.mesh = test::robots_dir() / "ur10e" / "meshes/ur10e/collision/wrist3.stl";
  t.mesh_scale = 1000.0;
  c.tools.push_back(t);
  try {
    RobotModel::load(c, test::test_grid(0.05));
    FAIL() << "loaded";
  } catch (const ConfigError& e) {
    expect_mentions(e.what(), {"tool 'gripper'", "wrist3.stl", "within 20 m of the tool origin"});
  }
}

// The voxelizer guards itself too (a library caller can hand it any mesh and cell).
TEST(MeshInput, VoxelizeRefusesAGridTooLargeForTheCell) {
  try {
    voxelize(make_box({1.0, 1.0, 1.0}), 1e-4);  // 1e12 cells
    FAIL() << "voxelized";
  } catch (const ConfigError& e) {
    expect_mentions(e.what(), {"cells", "expected at most"});
  }
}

TEST(MeshInput, VoxelizeRefusesTooMuchSubdivisionWork) {
  // A sliver 1 m long and 10 um wide: a small grid, but 4^14 sub-triangles at 0.1 mm.
  TriangleMesh sliver;
  sliver.vertices_m = {{0.f, 0.f, 0.f}, {1.f, 0.f, 0.f}, {0.f, 1e-5f, 0.f}};
  sliver.triangles = {{0, 1, 2}};
  try {
    voxelize(sliver, 1e-4);
    FAIL() << "voxelized";
  } catch (const ConfigError& e) {
    expect_mentions(e.what(), {"too large", "sub-triangles"});
  }
}

// Joint origins a kilometre away (every mesh small) would size RobotData's sweep grids
// beyond any memory.
TEST(MeshInput, FarJointOriginIsRejectedBeforeTheSweepGrids) {
  test::TempDir dir;
  const auto urdf = dir.write("far.urdf", R"(<robot name="far">
    <link name="base"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
    <link name="arm"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
    <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="1000 0 0"/>
      <limit lower="-1" upper="1" velocity="1" effort="1"/></joint></robot>)");
  expect_mentions(load_error(urdf), {"far.urdf", "sweep grid", "expected at most"});
}

TEST(JointLimits, PositionOutsideTheUrdfLimitNamesTheJoint) {
  const RobotModel& m = test::cached_model("ur10e");
  std::vector<double> q(6, 0.0);
  EXPECT_NO_THROW(check_joint_limits(m, q, "--q"));
  q[0] = 1e9;
  try {
    check_joint_limits(m, q, "--q");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    expect_mentions(e.what(), {"--q[0]", "shoulder_pan_joint", "robot.urdf", "[-6.2832, 6.2832] rad", "1e+09"});
  }
  q[0] = 0.0;
  q[2] = -3.2;  // the UR10e elbow is limited to +-pi
  EXPECT_THROW(check_joint_limits(m, q, "--q"), ConfigError);
  EXPECT_THROW(check_joint_limits(m, std::vector<double>(5, 0.0), "--q"), ConfigError);
}

}  // namespace
}  // namespace cellguard
