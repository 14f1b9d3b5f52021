// The simulator as a FrameSource: determinism, frame timing, ground truth consistent with
// the rendered depth, and the testbed scenario's hidden space.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include "robot/kinematics.hpp"
#include "sim/simulator.hpp"
#include "sim_test_util.hpp"

namespace cellguard::sim {
namespace {

TEST(Simulator, SameSeedGivesBitIdenticalFramesWhateverTheThreadCount) {
  std::vector<DepthFrame> a(4), b(4), c(4);
  {
    Simulator sim(testbed_scenario());
    for (int s = 0; s < 4; ++s) sim.render_frame(s, 12.3, 369, a[size_t(s)]);
  }
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    Simulator sim(testbed_scenario());
    for (int s = 0; s < 4; ++s) sim.render_frame(s, 12.3, 369, b[size_t(s)]);
  }
  {
    Scenario sc = testbed_scenario();
    sc.seed = 2;
    Simulator sim(std::move(sc));
    for (int s = 0; s < 4; ++s) sim.render_frame(s, 12.3, 369, c[size_t(s)]);
  }
  for (int s = 0; s < 4; ++s) {
    EXPECT_TRUE(a[size_t(s)].depth_m == b[size_t(s)].depth_m) << s;
    EXPECT_TRUE(a[size_t(s)].intensity == b[size_t(s)].intensity) << s;
    EXPECT_FALSE(a[size_t(s)].depth_m == c[size_t(s)].depth_m) << "another seed, other noise: " << s;
  }
}

TEST(Simulator, DeliversTheLatestFrameCapturedAtOrBeforeTheCycle) {
  Scenario sc = testbed_scenario();
  sc.duration_s = 0.5;
  sc.people.clear();
  sc.clocks[1].clock_offset_s = 0.004;
  sc.clocks[2].jitter_s = 0.003;
  Simulator sim(std::move(sc), SimulatorOptions{false, false});
  CycleInput in;
  int cycles = 0;
  std::vector<uint64_t> last_seq(4, 0);
  while (sim.next(in)) {
    EXPECT_NEAR(in.time_s, cycles * 0.05, 1e-12);
    ASSERT_EQ(in.sensors.size(), 4u);
    ASSERT_EQ(in.robots.size(), 1u);
    EXPECT_EQ(in.robots[0].q.size(), 6u);
    for (int s = 0; s < 4; ++s) {
      const SensorSample& smp = in.sensors[size_t(s)];
      const SensorConfig& cfg = sim.world().workcell().sensors[size_t(s)];
      if (sim.capture_time_s(s, 0) > in.time_s) {
        EXPECT_FALSE(smp.present);
        continue;
      }
      ASSERT_TRUE(smp.present) << s << " at " << in.time_s;
      const int64_t k = int64_t(smp.frame.sequence);
      EXPECT_LE(sim.capture_time_s(s, k), in.time_s + 1e-12);
      EXPECT_GT(sim.capture_time_s(s, k + 1), in.time_s);
      EXPECT_DOUBLE_EQ(smp.frame.timestamp_s, sim.reported_time_s(s, k));
      EXPECT_GE(smp.frame.sequence, last_seq[size_t(s)]);
      last_seq[size_t(s)] = smp.frame.sequence;
      EXPECT_EQ(smp.frame.depth_m.width(), cfg.width_px);
    }
    ++cycles;
  }
  EXPECT_EQ(cycles, 11);
  EXPECT_NEAR(sim.reported_time_s(1, 3) - sim.capture_time_s(1, 3), 0.004, 1e-12);
  // 30 Hz sensors sampled by 20 Hz cycles: 0.5 s holds 15 or 16 frames; some are skipped.
  EXPECT_GE(last_seq[0], 14u);
}

TEST(Simulator, GroundTruthLabelsAgreeWithDepth) {
  Scenario sc = testbed_scenario();
  sc.artifacts = test::no_artifacts();
  Simulator sim(std::move(sc));
  const World& world = sim.world();
  for (double t : {9.0, 14.5}) {
    // The worker's pose and the robot's links at the frame time.
    const PersonState ps = world.person_state(0, t);
    ASSERT_TRUE(ps.present);
    BodyPose pose;
    pose_body(world.person_dims(0), ps, pose);
    const RobotModel& model = world.robots()[0];
    RobotData data(model);
    std::vector<double> q(6), qd(6);
    world.robot_state(0, t, q, qd);
    forward_kinematics(model, q, data);
    int person_px = 0, robot_px = 0;
    for (int s = 0; s < 4; ++s) {
      const SensorConfig& cfg = world.workcell().sensors[size_t(s)];
      const CameraRays rays(cfg);
      DepthFrame f;
      FrameTruth truth;
      sim.render_frame(s, t, 1, f, &truth);
      for (int64_t i = 0; i < f.depth_m.size(); ++i) {
        const Label l = truth.label[i];
        EXPECT_EQ(l == kNoLabel, truth.depth_m[i] == 0.0f);
        if (f.depth_m[i] > 0) { EXPECT_NEAR(f.depth_m[i], truth.depth_m[i], 1e-4); }
        if (l == kNoLabel) continue;
        const Vec3d p = cfg.T_world_sensor * (rays.centre(int(i)).cast<double>() * (truth.depth_m[i] / rays.centre(int(i)).z()));
        if (is_person(l)) {
          ++person_px;
          EXPECT_TRUE(primitive_contains(pose.parts[size_t(label_part(l))], p, 0.01));
          EXPECT_FALSE(primitive_contains(pose.parts[size_t(label_part(l))], p, -0.01));
        } else if (is_robot(l)) {
          ++robot_px;
          const Vec3d p_link = data.T_world_link[size_t(label_part(l))].inverse() * p;
          const Aabb b = model.links()[size_t(label_part(l))].mesh.bounds();
          EXPECT_TRUE(((p_link.array() >= b.min_m.array() - 0.01) && (p_link.array() <= b.max_m.array() + 0.01)).all());
        } else if (world.object_names()[size_t(label_object(l))] == "floor") {
          EXPECT_NEAR(p.z(), 0.0, 2e-3);
        } else {
          continue;
        }
      }
    }
    EXPECT_GT(person_px, 500) << "t = " << t;
    EXPECT_GT(robot_px, 500) << "t = " << t;
  }
}

}  // namespace
}  // namespace cellguard::sim

namespace cellguard::sim {
namespace {

TEST(TestbedScenario, APersonBehindTheScreenIsInvisibleToEverySensor) {
  Scenario sc = testbed_scenario();
  sc.people.clear();
  // People standing all over the booth behind the U-shaped screen, one crouching in it.
  int id = 0;
  for (double x : {-1.85, -1.62})
    for (double y : {0.12, 0.5, 0.88}) {
      sc.people.push_back(test::standing_person("hidden" + std::to_string(id), {x, y}, 0.9 * id, Action::stand,
                                                "camouflage"));
      ++id;
    }
  sc.people.push_back(test::standing_person("crouching", {-1.7, 0.5}, 1.5708, Action::crouch, "camouflage"));
  Simulator sim(std::move(sc));
  int seen = 0, other = 0;
  for (int s = 0; s < 4; ++s) {
    DepthFrame f;
    FrameTruth truth;
    sim.render_frame(s, 1.4, 1, f, &truth);
    std::vector<int> per_person(sim.scenario().people.size(), 0);
    for (int64_t i = 0; i < truth.label.size(); ++i) {
      seen += is_person(truth.label[i]);
      other += !is_person(truth.label[i]);
      if (is_person(truth.label[i])) ++per_person[size_t(label_object(truth.label[i]))];
    }
    for (size_t p = 0; p < per_person.size(); ++p)
      EXPECT_EQ(per_person[p], 0) << sim.world().workcell().sensors[size_t(s)].id << " sees " << sim.scenario().people[p].id;
  }
  EXPECT_EQ(seen, 0);
  EXPECT_GT(other, 0);
}

TEST(DefaultScenario, RobotProgramStaysWithinTheModelLimits) {
  Simulator sim(testbed_scenario(), SimulatorOptions{false, false});
  const RobotModel& model = sim.world().robots()[0];
  std::vector<double> q(6), qd(6);
  for (double t = 0; t < 30; t += 0.01) {
    sim.world().robot_state(0, t, q, qd);
    EXPECT_TRUE(model.within_limits(q));
    for (int j = 0; j < 6; ++j)
      EXPECT_LE(std::abs(qd[size_t(j)]), model.joints()[size_t(model.dof_joints()[size_t(j)])].max_velocity * 0.5 + 1e-9);
  }
}

}  // namespace
}  // namespace cellguard::sim
