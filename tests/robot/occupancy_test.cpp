// The counting operator new/delete below pair malloc with free; GCC cannot see that
// through its builtin new/delete and warns at every delete in this file.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#include <gtest/gtest.h>

#include <atomic>
#include <new>
#include <random>

#include "robot/danger_zone.hpp"
#include "robot/occupancy.hpp"
#include "robot_test_util.hpp"

// Counts heap allocations so that the cycle path can be checked to allocate nothing.
static std::atomic<int64_t> g_allocations{0};
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace cellguard {
namespace {

std::vector<Vec3d> surface_samples(const TriangleMesh& m, int n, std::mt19937& rng) {
  std::vector<Vec3d> out;
  std::uniform_real_distribution<double> u(0, 1);
  std::uniform_int_distribution<size_t> pick(0, m.triangles.size() - 1);
  for (int i = 0; i < n; ++i) {
    const auto& t = m.triangles[pick(rng)];
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Vec3d p0 = m.vertices_m[t[0]].cast<double>();
    out.push_back(p0 + a * (m.vertices_m[t[1]].cast<double>() - p0) + b * (m.vertices_m[t[2]].cast<double>() - p0));
  }
  return out;
}

// Conservative: every sampled point of every link's real surface at a random q lies in
// an occupied voxel, for all six robots.
TEST(PosedOccupancy, EverySurfacePointIsInAnOccupiedVoxel) {
  std::mt19937 rng(11);
  for (const auto& name : test::robot_names()) {
    const RobotModel& m = test::cached_model(name);
    RobotData d(m);
    BitGrid out(m.fused_grid());
    for (int c = 0; c < 10; ++c) {
      const auto q = test::random_q(m, rng);
      posed_occupancy(m, q, d, out);
      int64_t missed = 0, inside = 0;
      for (size_t k = 0; k < m.links().size(); ++k) {
        if (m.links()[k].mesh.empty()) continue;
        for (const Vec3d& p : surface_samples(m.links()[k].mesh, 200, rng)) {
          const Vec3i v = m.fused_grid().voxel_of(d.T_world_link[k] * p);
          if (!m.fused_grid().contains(v)) continue;
          ++inside;
          missed += !out.test(v);
        }
      }
      EXPECT_EQ(missed, 0) << name << " case " << c;
      EXPECT_GT(inside, 0);
    }
  }
}

TEST(PosedOccupancy, FastKernelContainsTheExactReferenceAndIsClose) {
  std::mt19937 rng(12);
  for (const char* name : {"ur10e", "franka_panda"}) {
    const RobotModel& m = test::cached_model(name);
    RobotData d(m);
    BitGrid fast(m.fused_grid()), ref(m.fused_grid());
    for (int c = 0; c < 10; ++c) {
      const auto q = test::random_q(m, rng);
      posed_occupancy(m, q, d, fast);
      reference_posed_occupancy(m, q, d, ref);
      EXPECT_EQ(ref.count_and(fast), ref.count());
      // The cube is a superset of the ball: a little larger, never much.
      EXPECT_LT(double(fast.count()), 1.3 * double(ref.count()));
    }
  }
}

TEST(PosedOccupancy, PandaFingersOpenWithTheMimic) {
  const RobotModel& m = test::cached_model("franka_panda", 0.02);
  RobotData d(m);
  BitGrid closed(m.fused_grid()), open(m.fused_grid());
  std::vector<double> q = {0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4, 0.0};
  posed_occupancy(m, q, d, closed);
  q[7] = 0.04;
  posed_occupancy(m, q, d, open);
  EXPECT_FALSE(open == closed);
}

TEST(CyclePath, PosingAndZonesAllocateNothing) {
  const RobotModel& m = test::cached_model("franka_panda");
  RobotData d(m);
  BitGrid out(m.fused_grid());
  const TimingConfig timing;
  std::vector<double> q = {0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4, 0.02};
  const std::vector<double> qd = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.1};
  // Buffers are sized at construction: even the first calls allocate nothing.
  const int64_t before = g_allocations.load();
  posed_occupancy(m, q, d, out);
  danger_zone(m, timing, q, qd, d, out);
  q[0] += 0.1;
  warning_zone(m, timing, q, qd, d, out);
  (void)stopping_distance(m, timing, q, qd, d);

  EXPECT_EQ(g_allocations.load() - before, 0);
}

TEST(CyclePath, FixedInputsGiveBitIdenticalZones) {
  const RobotModel& m = test::cached_model("ur5e");
  RobotData d1(m), d2(m);
  BitGrid a(m.fused_grid()), b(m.fused_grid());
  const std::vector<double> q = {0.3, -1.2, 1.3, -1.5, -1.57, 0.2}, qd = {1, -1, 1, -1, 1, -1};
  swept_zone(m, q, qd, 0.4, d1, a);
  swept_zone(m, std::vector<double>{0.0, -0.3, 0.3, -1.5, -1.57, 0.0}, qd, 0.7, d2, b);  // dirty the buffers
  swept_zone(m, q, qd, 0.4, d2, b);
  EXPECT_TRUE(a == b);
}

}  // namespace
}  // namespace cellguard
