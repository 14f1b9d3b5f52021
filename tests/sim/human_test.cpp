// The articulated body: proportions, every action keeps the feet on the floor (except jumps
// and the flight phase of running), voxelization is conservative and matches its reference.
#include <gtest/gtest.h>

#include <random>

#include "sim/human.hpp"
#include "sim/person_script.hpp"

namespace cellguard::sim {
namespace {

double lowest(const BodyPose& pose) {
  double z = 1e9;
  for (const auto& p : pose.parts) z = std::min(z, primitive_bounds(p).min_m.z());
  return z;
}
double highest(const BodyPose& pose) {
  double z = -1e9;
  for (const auto& p : pose.parts) z = std::max(z, primitive_bounds(p).max_m.z());
  return z;
}

TEST(Human, StandingBodyHasItsHeightAndStandsOnTheFloor) {
  for (double h : {1.55, 1.75, 1.95}) {
    PersonState st;
    st.present = true;
    BodyPose pose;
    pose_body(HumanDims(h), st, pose);
    EXPECT_NEAR(lowest(pose), 0.0, 1e-9);
    EXPECT_NEAR(highest(pose), h, 0.03 * h);
  }
}

TEST(Human, ActionsKeepFeetOnTheFloorAndMoveTheBody) {
  for (size_t a = 0; a < kActionNames.size(); ++a) {
    PersonState st;
    st.present = true;
    st.action = Action(a);
    st.speed_m_s = st.action == Action::run ? 3.0 : 1.2;
    double max_lift = 0, min_top = 1e9, max_top = 0;
    for (double t = 0; t < 5.0; t += 0.05) {
      st.action_time_s = t;
      st.distance_m = t * st.speed_m_s;
      BodyPose pose;
      pose_body(HumanDims(1.75), st, pose);
      max_lift = std::max(max_lift, lowest(pose));
      min_top = std::min(min_top, highest(pose));
      max_top = std::max(max_top, highest(pose));
      EXPECT_GE(lowest(pose), -1e-9) << to_string(st.action);
    }
    const bool jumps = st.action == Action::jumping_jacks || st.action == Action::run || st.action == Action::walk;
    EXPECT_LT(max_lift, jumps ? 0.1 : 1e-6) << to_string(st.action);
    if (st.action == Action::crouch || st.action == Action::bend) { EXPECT_LT(min_top, 1.3) << to_string(st.action); }
    if (st.action == Action::jumping_jacks) { EXPECT_GT(max_top, 1.9) << "arms above the head"; }
    if (st.action == Action::lie_down) { EXPECT_LT(max_top, 0.45); }
  }
}

// Brute force over every voxel of the grid: the reference twin of voxelize_body.
BitGrid reference_voxelize(const BodyPose& pose, const GridGeometry& g) {
  BitGrid out(g);
  const double margin = 0.5 * std::sqrt(3.0) * g.voxel_size_m();
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x)
        for (const auto& p : pose.parts)
          if (primitive_contains(p, g.center_of({x, y, z}), margin)) {
            out.set(x, y, z);
            break;
          }
  return out;
}

TEST(Human, VoxelizationMatchesReferenceAndIsConservative) {
  const GridGeometry g(Vec3d(-1.2, -1.2, 0), Vec3d(1.2, 1.2, 2.1), 0.05);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0, 1);
  for (int c = 0; c < 12; ++c) {
    PersonState st;
    st.present = true;
    st.action = Action(c % 8);
    st.action_time_s = 5 * U(rng);
    st.distance_m = 3 * U(rng);
    st.speed_m_s = 1.5;
    st.yaw_rad = 6.28 * U(rng);
    st.position_m = Vec2d(0.4 * U(rng) - 0.2, 0.4 * U(rng) - 0.2);
    BodyPose pose;
    pose_body(HumanDims(1.6 + 0.3 * U(rng)), st, pose);
    BitGrid fast(g);
    voxelize_body(pose, fast);
    EXPECT_TRUE(fast == reference_voxelize(pose, g)) << to_string(st.action);
    // Random points inside every primitive land in set voxels.
    for (const auto& p : pose.parts) {
      const Aabb b = primitive_bounds(p);
      int inside = 0;
      for (int k = 0; k < 4000 && inside < 200; ++k) {
        const Vec3d x = b.min_m + Vec3d(U(rng), U(rng), U(rng)).cwiseProduct(b.size_m());
        if (!primitive_contains(p, x)) continue;
        ++inside;
        const Vec3i v = g.voxel_of(x);
        if (g.contains(v)) { EXPECT_TRUE(fast.test(v)); }
      }
    }
  }
}

TEST(PersonScript, WalksThePathAtItsSpeedFacingAsScripted) {
  PersonScript p;
  p.start_s = 2.0;
  p.start_m = {0, 0};
  ScriptSegment walk;
  walk.action = Action::walk;
  walk.path_m = {{3, 0}, {3, 4}};
  walk.speed_m_s = 1.0;
  ScriptSegment bend;
  bend.action = Action::bend;
  bend.duration_s = 2.0;
  bend.facing = FacingMode::toward;
  bend.toward_m = {3, 10};
  ScriptSegment back;
  back.action = Action::walk;
  back.path_m = {{3, 3}};
  back.speed_m_s = 0.5;
  back.facing = FacingMode::reverse;
  p.segments = {walk, bend, back};
  const PersonTimeline tl(p);
  EXPECT_FALSE(tl.at(1.9).present);
  EXPECT_TRUE(tl.at(2.0).present);
  EXPECT_NEAR(tl.at(3.5).position_m.x(), 1.5, 1e-9);
  EXPECT_NEAR(tl.at(3.5).yaw_rad, 0.0, 1e-9);
  EXPECT_NEAR(tl.at(7.0).position_m.y(), 2.0, 1e-9);
  EXPECT_NEAR(tl.at(7.0).yaw_rad, 1.5707963, 1e-6);
  EXPECT_EQ(tl.at(9.5).action, Action::bend);
  EXPECT_NEAR(tl.at(9.5).action_time_s, 0.5, 1e-9);
  EXPECT_NEAR(tl.at(9.5).yaw_rad, 1.5707963, 1e-6);
  // Stepping back: moves -y while facing +y.
  EXPECT_NEAR(tl.at(12.0).position_m.y(), 3.5, 1e-9);
  EXPECT_NEAR(tl.at(12.0).yaw_rad, 1.5707963, 1e-6);
  EXPECT_NEAR(tl.end_s(), 13.0, 1e-9);
  EXPECT_FALSE(tl.at(13.0).present);
}

}  // namespace
}  // namespace cellguard::sim
