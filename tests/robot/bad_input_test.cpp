#include <gtest/gtest.h>

#include <cmath>

#include "core/config_error.hpp"
#include "robot_test_util.hpp"

namespace cellguard {
namespace {

// Loads the URDF text from a temp file and returns the ConfigError message ("" if none).
std::string load_error(const test::TempDir& dir, const std::string& urdf_text) {
  const auto file = dir.write("bad.urdf", urdf_text);
  try {
    RobotModel::load(robot_config_for(file, 5.0), test::test_grid(0.1));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const char* kBoxLink = R"(<link name="base"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>)";

std::string robot(const std::string& body) { return "<robot name=\"bad\">" + body + "</robot>"; }

void expect_mentions(const std::string& msg, std::initializer_list<const char*> words) {
  EXPECT_FALSE(msg.empty()) << "no error";
  for (const char* w : words) EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
}

TEST(BadInput, MissingUrdfFile) {
  try {
    RobotModel::load(robot_config_for("/nonexistent/robot.urdf", 5.0), test::test_grid(0.1));
    FAIL();
  } catch (const ConfigError& e) {
    expect_mentions(e.what(), {"/nonexistent/robot.urdf", "not found"});
  }
}

TEST(BadInput, MalformedUrdf) {
  test::TempDir dir;
  expect_mentions(load_error(dir, "<robot name=\"x\"><link name=\"a\"></robot"), {"bad.urdf", "malformed URDF"});
  expect_mentions(load_error(dir, "<notarobot/>"), {"bad.urdf", "malformed URDF"});
}

TEST(BadInput, MissingMeshNamesFileLinkAndMesh) {
  test::TempDir dir;
  const std::string msg = load_error(dir, robot(R"(<link name="arm"><collision><geometry><mesh filename="meshes/gone.stl"/></geometry></collision></link>)"));
  expect_mentions(msg, {"bad.urdf", "link 'arm'", "meshes/gone.stl", "not found"});
}

TEST(BadInput, MeshWithoutTriangles) {
  test::TempDir dir;
  // A valid ASCII STL with no facets, and an OBJ with only points.
  dir.write("empty.stl", "solid empty\nendsolid empty\n");
  dir.write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1 2 3\n");
  for (const char* mesh : {"empty.stl", "points.obj"}) {
    const std::string msg = load_error(
        dir, robot(std::string(R"(<link name="arm"><collision><geometry><mesh filename=")") + mesh +
                   R"("/></geometry></collision></link>)"));
    expect_mentions(msg, {"bad.urdf", "link 'arm'", mesh});
  }
}

TEST(BadInput, KinematicCycle) {
  test::TempDir dir;
  const std::string links = std::string(kBoxLink) + R"(<link name="a"/><link name="b"/>)";
  const std::string joints = R"(
    <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    <joint name="j2" type="revolute"><parent link="a"/><child link="b"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    <joint name="j3" type="revolute"><parent link="b"/><child link="a"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>)";
  const std::string msg = load_error(dir, robot(links + joints));
  expect_mentions(msg, {"bad.urdf", "link 'a'", "cycle"});
  // (A pure loop without any root is rejected by urdfdom itself: "No root link found";
  // not tested here because urdfdom leaks that half-built model.)
}

TEST(BadInput, JointWithoutLimits) {
  test::TempDir dir;
  const std::string links = std::string(kBoxLink) + R"(<link name="a"/>)";
  // Revolute without <limit>: urdfdom rejects it and says which joint.
  expect_mentions(load_error(dir, robot(links + R"(<joint name="elbow" type="revolute"><parent link="base"/><child link="a"/></joint>)")),
                  {"bad.urdf", "elbow"});
  // Continuous without <limit>: no velocity bound, so no danger zone.
  expect_mentions(load_error(dir, robot(links + R"(<joint name="spin" type="continuous"><parent link="base"/><child link="a"/></joint>)")),
                  {"bad.urdf", "joint 'spin'", "<limit"});
  // Zero velocity limit.
  expect_mentions(load_error(dir, robot(links + R"(<joint name="slow" type="prismatic"><parent link="base"/><child link="a"/><limit lower="0" upper="1" velocity="0" effort="1"/></joint>)")),
                  {"bad.urdf", "joint 'slow'", "velocity", "expected > 0"});
}

TEST(BadInput, UnknownToolLink) {
  RobotConfig c = test::test_config("ur5");
  ToolConfig t;
  t.id = "gripper";
  t.link = "wrist_9_link";
  t.box_size_m = Vec3d(0.1, 0.1, 0.1);
  c.tools.push_back(t);
  try {
    RobotModel::load(c, test::test_grid(0.1));
    FAIL();
  } catch (const ConfigError& e) {
    expect_mentions(e.what(), {"gripper", "wrist_9_link"});
  }
}

TEST(BadInput, PrimitivesAndContinuousJointLoad) {
  test::TempDir dir;
  const std::string text = robot(std::string(kBoxLink) + R"(
    <link name="a"><collision><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision></link>
    <link name="b"><collision><origin xyz="0 0 0.1"/><geometry><sphere radius="0.04"/></geometry></collision></link>
    <joint name="j1" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/><limit velocity="2" effort="1"/></joint>
    <joint name="j2" type="prismatic"><parent link="a"/><child link="b"/><origin xyz="0 0 0.2"/><axis xyz="1 0 0"/><limit lower="0" upper="0.2" velocity="0.5" effort="1"/></joint>)");
  const auto file = dir.write("ok.urdf", text);
  const RobotModel m = RobotModel::load(robot_config_for(file, 5.0), test::test_grid(0.05));
  EXPECT_EQ(m.dof(), 2);
  EXPECT_EQ(m.joints()[0].type, JointType::continuous);
  EXPECT_FALSE(m.joints()[0].bounded());
  for (const Link& l : m.links()) EXPECT_TRUE(l.voxels.watertight) << l.name;
}

}  // namespace
}  // namespace cellguard

namespace cellguard {
namespace {

// The one joint-limit rule checks a mimic joint at the value it follows: a driver inside its
// own limits can put a mimic (multiplier 2) outside its limits; the reason names the mimic,
// its driver and the q index, slack widens the limits, and within_limits agrees at every q.
TEST(JointLimits, MimicJointIsCheckedAtTheValueItFollows) {
  test::TempDir dir;
  const auto file = dir.write("mimic.urdf", R"(<robot name="mimic">
    <link name="base"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
    <link name="a"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
    <link name="b"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
    <joint name="drive" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    <joint name="follow" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
      <origin xyz="0.2 0 0"/><mimic joint="drive" multiplier="2" offset="0"/>
      <limit lower="-1.5" upper="1.5" velocity="2" effort="1"/></joint></robot>)");
  const RobotModel m = RobotModel::load(robot_config_for(file, 5.0), test::test_grid(0.1));
  ASSERT_EQ(m.dof(), 1);
  for (int k = 0; k < 240; ++k) {
    const double q = -1.195 + 0.01 * k;  // never on a limit (0.75, 0.76, 1, 1.02)
    const std::vector<double> qs{q};
    const bool inside = std::abs(q) <= 0.75;  // the mimic's limit 1.5 / 2 binds first
    const auto p = joint_limit_problem(m, qs);
    EXPECT_EQ(!p, inside) << q;
    EXPECT_EQ(m.within_limits(qs, 0.0), inside) << q;
    if (p && std::abs(q) <= 1.0) {
      EXPECT_NE(p->reason.find("'follow' (mimic of 'drive')"), std::string::npos) << p->reason;
      EXPECT_EQ(p->q_index, 0);
    }
    EXPECT_EQ(!joint_limit_problem(m, qs, 0.02), std::abs(2 * q) <= 1.52 && std::abs(q) <= 1.02) << q;
  }
}

}  // namespace
}  // namespace cellguard
