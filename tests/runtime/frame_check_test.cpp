// The synchronisation / validity stage: only fresh, well-formed, non-repeated frames pass.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "core/workcell_config.hpp"
#include "runtime/frame_check.hpp"

using namespace cellguard;
using namespace cellguard::runtime;

namespace {

struct Fixture {
  WorkcellConfig cfg = testbed_workcell();
  CycleInput in;
  std::mt19937 rng{1};
  Fixture() {
    in.sensors.resize(cfg.sensors.size());
    fill(0.5);
  }
  void fill(double t) {
    in.time_s = t;
    std::uniform_real_distribution<float> d(1.0f, 3.0f);
    for (size_t i = 0; i < cfg.sensors.size(); ++i) {
      auto& s = in.sensors[i];
      s.present = true;
      s.frame.sensor = int(i);
      s.frame.timestamp_s = t - 0.01;
      s.frame.sequence++;
      s.frame.depth_m = Image<float>(cfg.sensors[i].width_px, cfg.sensors[i].height_px);
      for (int64_t k = 0; k < s.frame.depth_m.size(); ++k) s.frame.depth_m[k] = d(rng);
    }
  }
};

int usable_count(const std::vector<char>& u) {
  int n = 0;
  for (char c : u) n += c;
  return n;
}

}  // namespace

TEST(FrameCheck, FreshFramesPass) {
  Fixture f;
  FrameChecker checker(f.cfg);
  std::vector<char> usable;
  std::vector<Fault> faults;
  for (int k = 0; k < 5; ++k) {
    f.fill(0.5 + 0.05 * k);
    faults.clear();
    checker.check(f.in, usable, faults);
    EXPECT_TRUE(faults.empty());
    EXPECT_EQ(usable_count(usable), 4);
  }
}

TEST(FrameCheck, EachKindOfBadFrameIsAFaultOfThatSensorOnly) {
  struct Case {
    const char* name;
    void (*mutate)(CycleInput&);
    FaultKind kind;
  };
  const Case cases[] = {
      {"missing", [](CycleInput& in) { in.sensors[1].present = false; }, FaultKind::missing_frame},
      {"stale", [](CycleInput& in) { in.sensors[1].frame.timestamp_s = in.time_s - 0.2; }, FaultKind::stale_frame},
      {"future", [](CycleInput& in) { in.sensors[1].frame.timestamp_s = in.time_s + 0.2; }, FaultKind::invalid_frame},
      {"nan", [](CycleInput& in) { in.sensors[1].frame.depth_m[17] = NAN; }, FaultKind::invalid_frame},
      {"negative", [](CycleInput& in) { in.sensors[1].frame.depth_m[5] = -1.0f; }, FaultKind::invalid_frame},
      {"wrong_size", [](CycleInput& in) { in.sensors[1].frame.depth_m = Image<float>(10, 10, 1.0f); },
       FaultKind::invalid_frame},
      {"blind", [](CycleInput& in) { in.sensors[1].frame.depth_m.fill(0.0f); }, FaultKind::invalid_frame},
  };
  for (const auto& c : cases) {
    Fixture f;
    FrameChecker checker(f.cfg);
    std::vector<char> usable;
    std::vector<Fault> faults;
    c.mutate(f.in);
    checker.check(f.in, usable, faults);
    ASSERT_EQ(faults.size(), 1u) << c.name;
    EXPECT_EQ(faults[0].kind, c.kind) << c.name;
    EXPECT_EQ(faults[0].source, f.cfg.sensors[1].id) << c.name;
    EXPECT_FALSE(faults[0].reason.empty());
    EXPECT_EQ(usable_count(usable), 3) << c.name;
    EXPECT_FALSE(usable[1]) << c.name;
  }
}

TEST(FrameCheck, FrozenContentWithFreshTimestampIsAFault) {
  Fixture f;
  FrameChecker checker(f.cfg);
  std::vector<char> usable;
  std::vector<Fault> faults;
  checker.check(f.in, usable, faults);
  ASSERT_TRUE(faults.empty());
  // Same image, new sequence number and timestamp: a frozen driver.
  f.in.time_s += 0.05;
  for (auto& s : f.in.sensors) {
    s.frame.timestamp_s += 0.05;
    s.frame.sequence++;
  }
  checker.check(f.in, usable, faults);
  EXPECT_EQ(faults.size(), 4u);
  for (const auto& fault : faults) EXPECT_EQ(fault.kind, FaultKind::frozen_frame);
  // Recovery: fresh content passes again.
  faults.clear();
  f.fill(f.in.time_s + 0.05);
  checker.check(f.in, usable, faults);
  EXPECT_TRUE(faults.empty());
}

TEST(FrameCheck, RobotStateChecks) {
  const WorkcellConfig cfg = testbed_workcell();
  const RobotModel model = RobotModel::load(cfg.robots[0], cfg.grid());
  const auto check = [&](const RobotSample& s) { return check_robot_state(cfg.robots[0], model, s, 1.0, 0.05); };
  RobotSample s;
  EXPECT_TRUE(check(s).has_value());
  s.present = true;
  s.timestamp_s = 0.99;
  s.q.assign(6, 0.0);
  s.qd.assign(6, 0.0);
  EXPECT_FALSE(check(s).has_value());
  s.qd[3] = NAN;
  EXPECT_TRUE(check(s).has_value());
  s.qd[3] = 0;
  s.timestamp_s = 0.5;
  EXPECT_TRUE(check(s).has_value());
  s.timestamp_s = 1.0;
  s.q.resize(5);
  EXPECT_TRUE(check(s).has_value());
}

// States the arm cannot be in (a broken encoder, a corrupt recording) are faults, at every
// joint; states at the limits and at the velocity limit are not.
TEST(FrameCheck, ImpossibleJointStatesAreFaults) {
  const WorkcellConfig cfg = testbed_workcell();
  const RobotModel model = RobotModel::load(cfg.robots[0], cfg.grid());
  RobotSample s;
  s.present = true;
  s.timestamp_s = 1.0;
  for (int k = 0; k < model.dof(); ++k) {
    const Joint& j = model.joints()[size_t(model.dof_joints()[size_t(k)])];
    ASSERT_TRUE(j.bounded());
    s.q.assign(6, 0.0);
    s.qd.assign(6, 0.0);
    s.q[size_t(k)] = j.upper;
    s.qd[size_t(k)] = -j.max_velocity;
    EXPECT_FALSE(check_robot_state(cfg.robots[0], model, s, 1.0, 0.05).has_value()) << "joint " << k;
    s.q[size_t(k)] = j.lower - 0.1;
    auto fault = check_robot_state(cfg.robots[0], model, s, 1.0, 0.05);
    ASSERT_TRUE(fault.has_value()) << "joint " << k;
    EXPECT_EQ(fault->kind, FaultKind::robot_state);
    EXPECT_NE(fault->reason.find("outside its limits"), std::string::npos) << fault->reason;
    s.q[size_t(k)] = 0.0;
    s.qd[size_t(k)] = 1.5 * j.max_velocity;
    fault = check_robot_state(cfg.robots[0], model, s, 1.0, 0.05);
    ASSERT_TRUE(fault.has_value()) << "joint " << k;
    EXPECT_NE(fault->reason.find("velocity limit"), std::string::npos) << fault->reason;
  }
}

// The SSE4.2 scan against its bit-by-bit twin on random images (sizes that are and are not
// multiples of 8 pixels, special values), and the fingerprint tells frames apart: one pixel's
// lowest bit, two pixels swapped, and the same pixels in an image of another size.
TEST(FrameCheck, ScanMatchesItsReference) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> d(0.0f, 8.0f);
  std::uniform_int_distribution<int> kind(0, 19);
  const float special[4] = {0.0f, std::nanf(""), INFINITY, -0.5f};
  for (int trial = 0; trial < 40; ++trial) {
    Image<float> img(1 + trial * 7, 1 + trial % 5);
    for (int64_t k = 0; k < img.size(); ++k) img[k] = kind(rng) < 4 && trial % 3 == 0 ? special[kind(rng) % 4] : d(rng);
    const DepthScan fast = scan_depth(img), ref = scan_depth_reference(img);
    EXPECT_EQ(fast.fingerprint, ref.fingerprint) << trial;
    EXPECT_EQ(fast.corrupt, ref.corrupt) << trial;
    EXPECT_EQ(fast.any_return, ref.any_return) << trial;
    if (img.size() < 2) continue;
    Image<float> other = img;
    uint32_t bits;
    std::memcpy(&bits, &other[0], 4);
    bits ^= 1u;
    std::memcpy(&other[0], &bits, 4);
    EXPECT_NE(scan_depth(other).fingerprint, fast.fingerprint) << trial;
    other = img;
    std::swap(other[0], other[other.size() - 1]);
    if (other[0] != img[0]) {
      EXPECT_NE(scan_depth(other).fingerprint, fast.fingerprint) << trial;
    }
  }
  Image<float> a(16, 2), b(32, 1);
  for (int64_t k = 0; k < a.size(); ++k) a[k] = b[k] = 0.0f;
  EXPECT_NE(scan_depth(a).fingerprint, scan_depth(Image<float>(8, 2)).fingerprint);
  EXPECT_FALSE(scan_depth(a).any_return);
  b[31] = INFINITY;
  EXPECT_TRUE(scan_depth(b).corrupt);
  b[31] = -0.0f;
  EXPECT_FALSE(scan_depth(b).corrupt);  // -0 >= 0: a "no return" written with its sign bit
}
