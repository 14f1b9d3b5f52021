#include <gtest/gtest.h>

#include <random>

#include "robot/danger_zone.hpp"
#include "robot/occupancy.hpp"
#include "robot/zone_property.hpp"
#include "robot_test_util.hpp"

namespace cellguard {
namespace {

using test::cached_model;

TEST(DangerZone, PropertyPosedOccupancyStaysInsideTheZoneForAllSixRobots) {
  int64_t cases = 0;
  for (const auto& name : test::robot_names()) {
    const RobotModel& m = cached_model(name);
    ZonePropertyOptions o;
    o.states = 25;
    o.profiles_per_state = 8;
    o.time_samples = 12;
    o.horizon_s = 0.4;
    o.seed = 1234;
    const ZonePropertyResult r = check_zone_property(m, o);
    EXPECT_EQ(r.escaped_voxels, 0) << name << ": " << r.escaping_cases << " escaping cases";
    EXPECT_GT(r.zone_voxels, 0);
    cases += r.cases;
    std::printf("%s: %lld cases, zone %lld voxels, covered by samples %lld (%.0f%%)\n", name.c_str(),
                (long long)r.cases, (long long)r.zone_voxels, (long long)r.covered_voxels,
                100.0 * double(r.covered_voxels) / double(r.zone_voxels));
  }
  EXPECT_GE(cases, 1000);
}

}  // namespace
}  // namespace cellguard
