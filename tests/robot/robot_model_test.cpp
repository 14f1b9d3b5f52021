#include <gtest/gtest.h>

#include "core/config_error.hpp"
#include "robot/kinematics.hpp"
#include "robot_test_util.hpp"

namespace cellguard {
namespace {

using test::cached_model;

Vec3d frame_in_base(const RobotModel& m, const std::vector<double>& q, const std::string& frame,
                    const std::string& base_frame) {
  RobotData d(m);
  forward_kinematics(m, q, d);
  const Pose3d T_world_frame = frame_pose(m, d, m.frame_index(frame));
  const Pose3d T_world_base = frame_pose(m, d, m.frame_index(base_frame));
  return (T_world_base.inverse() * T_world_frame).translation();
}

TEST(RobotModel, AllSixRobotsLoadWithTheirStructure) {
  struct Expect { const char* name; int dof; int joints; int links; };
  const Expect ex[] = {{"ur5", 6, 6, 7}, {"ur10", 6, 6, 7}, {"ur5e", 6, 6, 7}, {"ur10e", 6, 6, 7},
                       {"franka_panda", 8, 9, 10}, {"abb_irb2400", 6, 6, 7}};
  for (const auto& e : ex) {
    const RobotModel& m = cached_model(e.name);
    EXPECT_EQ(m.dof(), e.dof) << e.name;
    EXPECT_EQ(int(m.joints().size()), e.joints) << e.name;
    EXPECT_EQ(int(m.links().size()), e.links) << e.name;
    for (size_t k = 1; k < m.links().size(); ++k) EXPECT_LT(m.links()[k].parent, int(k)) << "parents first";
    for (const Link& l : m.links()) {
      if (l.mesh.empty()) continue;
      EXPECT_GT(l.voxels.points_m.size(), 0u) << e.name << " " << l.name;
    }
    EXPECT_GT(m.reach_bound_m(), 0.5) << e.name;
  }
}

// Reference values from each robot's SOURCE.md.
TEST(RobotModel, ForwardKinematicsMatchesSourceReferenceValues) {
  const double h = M_PI / 2;
  struct Case { const char* robot; std::vector<double> q; const char* frame; const char* base; Vec3d p; };
  const std::vector<Case> cases = {
      {"ur5", {0, 0, 0, 0, 0, 0}, "tool0", "base_link", {0.81725, 0.19145, -0.005491}},
      {"ur5", {0, -h, 0, -h, 0, 0}, "tool0", "base_link", {0.0, 0.19145, 1.001059}},
      {"ur10", {0, 0, 0, 0, 0, 0}, "tool0", "base_link", {1.1843, 0.256141, 0.0116}},
      {"ur10", {0, -h, 0, -h, 0, 0}, "tool0", "base_link", {0.0, 0.256141, 1.4273}},
      {"ur5e", {0, 0, 0, 0, 0, 0}, "tool0", "base_link", {0.8172, 0.2329, 0.0628}},
      {"ur5e", {0, -h, 0, -h, 0, 0}, "tool0", "base_link", {0.0, 0.2329, 1.0794}},
      {"ur10e", {0, 0, 0, 0, 0, 0}, "tool0", "base_link", {1.18425, 0.2907, 0.06085}},
      {"ur10e", {0, -h, 0, -h, 0, 0}, "tool0", "base_link", {0.0, 0.2907, 1.4848}},
      {"abb_irb2400", {0, 0, 0, 0, 0, 0}, "tool0", "base_link", {0.94, 0, 1.455}},
      {"abb_irb2400", {0, 0, 0, 0, 0, 0}, "link_5", "base_link", {0.855, 0, 1.455}},
      {"abb_irb2400", {0, 0, 0, 0, h, 0}, "tool0", "base_link", {0.855, 0, 1.37}},
      {"abb_irb2400", {h, 0.5, -0.3, 0, 0, 0}, "tool0", "base_link", {0.0, 1.288071, 1.199122}},
      {"franka_panda", {0, 0, 0, 0, 0, 0, 0, 0}, "fer_link8", "base", {0.088, 0, 0.926}},
      {"franka_panda", {0, 0, 0, 0, 0, 0, 0, 0}, "fer_hand_tcp", "base", {0.088, 0, 0.8226}},
      {"franka_panda", {0, -M_PI / 4, 0, -3 * M_PI / 4, 0, h, M_PI / 4, 0.02}, "fer_hand_tcp", "base",
       {0.306891, 0.0, 0.486882}},
  };
  for (const auto& c : cases) {
    const Vec3d p = frame_in_base(cached_model(c.robot), c.q, c.frame, c.base);
    EXPECT_LT((p - c.p).norm(), 1e-5) << c.robot << " " << c.frame << ": " << p.transpose();
  }
  // Orientation checks for the ABB: tool0 z axis is +x of the base at q = 0, -z at q5 = pi/2.
  const RobotModel& abb = cached_model("abb_irb2400");
  RobotData d(abb);
  forward_kinematics(abb, std::vector<double>{0, 0, 0, 0, 0, 0}, d);
  const Mat3d R0 = (frame_pose(abb, d, abb.frame_index("base_link")).inverse() * frame_pose(abb, d, abb.frame_index("tool0"))).linear();
  EXPECT_LT((R0.col(2) - Vec3d::UnitX()).norm(), 1e-6);
  forward_kinematics(abb, std::vector<double>{0, 0, 0, 0, h, 0}, d);
  const Mat3d R1 = (frame_pose(abb, d, abb.frame_index("base_link")).inverse() * frame_pose(abb, d, abb.frame_index("tool0"))).linear();
  EXPECT_LT((R1.col(2) + Vec3d::UnitZ()).norm(), 1e-6);
}

TEST(RobotModel, BasePoseIsApplied) {
  const RobotModel& m = cached_model("ur10e");
  RobotData d(m);
  forward_kinematics(m, std::vector<double>(6, 0.0), d);
  EXPECT_TRUE(d.T_world_link[0].isApprox(m.T_world_base()));
  EXPECT_NEAR(m.T_world_base().translation().z(), 0.2, 1e-12);
}

TEST(RobotModel, PandaMimicFingerFollowsItsDriver) {
  const RobotModel& m = cached_model("franka_panda");
  const int j1 = m.joint_index("fer_finger_joint1"), j2 = m.joint_index("fer_finger_joint2");
  ASSERT_GE(j1, 0);
  ASSERT_GE(j2, 0);
  EXPECT_FALSE(m.joints()[size_t(j1)].is_mimic);
  EXPECT_TRUE(m.joints()[size_t(j2)].is_mimic);
  EXPECT_EQ(m.joints()[size_t(j1)].q_index, m.joints()[size_t(j2)].q_index);
  EXPECT_EQ(m.joints()[size_t(j2)].type, JointType::prismatic);
  RobotData d(m);
  std::vector<double> q = {0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4, 0.03};
  forward_kinematics(m, q, d);
  EXPECT_DOUBLE_EQ(d.joint_q[size_t(j2)], 0.03);
  // The fingers open symmetrically: 2 * 0.03 apart along the hand's y axis.
  const Vec3d l = d.T_world_link[size_t(m.link_index("fer_leftfinger"))].translation();
  const Vec3d r = d.T_world_link[size_t(m.link_index("fer_rightfinger"))].translation();
  EXPECT_NEAR((l - r).norm(), 0.06, 1e-9);
  // Finger geometry comes from box primitives.
  EXPECT_EQ(m.links()[size_t(m.link_index("fer_leftfinger"))].mesh.triangle_count(), 4u * 12u);
}

TEST(RobotModel, FixedChildrenAreMergedIntoTheirParent) {
  const RobotModel& m = cached_model("ur10e");
  const Link& root = m.links()[0];
  EXPECT_EQ(root.name, "world");
  EXPECT_NE(std::find(root.merged.begin(), root.merged.end(), "base_link_inertia"), root.merged.end());
  const int f = m.frame_index("tool0");
  ASSERT_GE(f, 0);
  EXPECT_EQ(m.links()[size_t(m.frames()[size_t(f)].link)].name, "wrist_3_link");
}

TEST(RobotModel, AccelerationLimitsComeFromConfig) {
  RobotConfig c = test::test_config("ur5");
  c.max_accel_rad_s2 = {1, 2, 3, 4, 5, 6};
  const RobotModel m = RobotModel::load(c, test::test_grid(0.1));
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(m.joints()[size_t(i)].max_accel, i + 1.0);
  EXPECT_NEAR(m.joints()[0].max_velocity, 3.141593, 1e-6);
  c.max_accel_rad_s2 = {1, 2};
  try {
    RobotModel::load(c, test::test_grid(0.1));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("max_accel_rad_s2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected 1 or 6"), std::string::npos) << e.what();
  }
}

TEST(RobotModel, VisualGeometryLoadsTheUr5eDaeMeshesInMetres) {
  RobotConfig c = test::test_config("ur5e");
  c.geometry = GeometrySource::visual;
  const RobotModel vis = RobotModel::load(c, test::test_grid(0.1));
  const RobotModel& col = cached_model("ur5e");
  for (size_t k = 0; k < col.links().size(); ++k) {
    if (col.links()[k].mesh.empty()) continue;
    const Aabb a = vis.links()[k].mesh.bounds(), b = col.links()[k].mesh.bounds();
    // Same link frame, same size within a couple of centimetres (1000x or a rotation would fail).
    EXPECT_LT((a.min_m - b.min_m).cwiseAbs().maxCoeff(), 0.03) << col.links()[k].name;
    EXPECT_LT((a.max_m - b.max_m).cwiseAbs().maxCoeff(), 0.03) << col.links()[k].name;
    EXPECT_GT(vis.links()[k].mesh.triangle_count(), col.links()[k].mesh.triangle_count());
  }
}

}  // namespace
}  // namespace cellguard
