// Scenario YAML: the embedded default loads; errors name the file and key path, unknown keys
// get a did-you-mean hint, waypoints outside the joint limits are rejected.
#include <gtest/gtest.h>

#include <string>

#include "core/config_error.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"

namespace cellguard::sim {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    const Scenario s = load_scenario_text(yaml, "test.yaml", ".");
    World w(s);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const char* kBase = "version: 1\nworkcell: testbed\n";

TEST(Scenario, DefaultLoads) {
  const Scenario s = default_scenario();
  EXPECT_EQ(s.name, "default");
  EXPECT_EQ(s.workcell.name, "default");
  EXPECT_EQ(s.workcell.sensors.size(), 18u);
  EXPECT_EQ(s.workcell.fixtures.size(), 4u);
  ASSERT_EQ(s.workcell.robots.size(), 1u);
  EXPECT_EQ(s.workcell.robots[0].id, "ur5e");
  EXPECT_EQ(s.programs.size(), 1u);
  EXPECT_EQ(s.people.size(), 1u);
  EXPECT_EQ(s.people[0].clothing.name, "navy_uniform");
  // The CLI's names: "" and "default" are this scenario, "testbed" the paper's.
  EXPECT_EQ(scenario_by_name("").name, "default");
  EXPECT_EQ(scenario_by_name("default").workcell.sensors.size(), 18u);
  EXPECT_EQ(scenario_by_name("testbed").name, "testbed");
}

TEST(Scenario, TestbedLoads) {
  const Scenario s = testbed_scenario();
  EXPECT_EQ(s.name, "testbed");
  EXPECT_EQ(s.workcell.robots[0].id, "ur10e");
  EXPECT_EQ(s.workcell.sensors.size(), 4u);
  EXPECT_EQ(s.programs.size(), 1u);
  EXPECT_EQ(s.people.size(), 1u);
  EXPECT_EQ(s.people[0].clothing.name, "navy_uniform");
  EXPECT_NEAR(s.duration_s, 30.0, 1e-12);
}

TEST(Scenario, UnknownKeysAndBadValuesNameFileAndPath) {
  EXPECT_NE(error_of(std::string(kBase) + "duraton_s: 3\n").find("did you mean"), std::string::npos);
  EXPECT_NE(error_of(std::string(kBase) + "duraton_s: 3\n").find("test.yaml"), std::string::npos);
  const std::string bad_material = error_of(std::string(kBase) +
      "objects:\n  - {id: a, shape: box, size_m: [1, 1, 1], material: unobtainium}\n");
  EXPECT_NE(bad_material.find("objects[0].material"), std::string::npos) << bad_material;
  const std::string bad_action = error_of(std::string(kBase) +
      "people:\n  - {id: p, start_m: [0, 0], script: [{action: dance, duration_s: 1}]}\n");
  EXPECT_NE(bad_action.find("people[0].script[0].action"), std::string::npos) << bad_action;
  const std::string bad_robot = error_of(std::string(kBase) +
      "robots:\n  - {robot: ur5, waypoints_deg: [[0, 0, 0, 0, 0, 0]]}\n");
  EXPECT_NE(bad_robot.find("robots[0].robot"), std::string::npos) << bad_robot;
  const std::string bad_clock = error_of(std::string(kBase) + "sensor_clocks: {range_nee: {jitter_s: 0.001}}\n");
  EXPECT_NE(bad_clock.find("range_ne"), std::string::npos) << bad_clock;
}

TEST(Scenario, WaypointsOutsideJointLimitsAreRejected) {
  const std::string e = error_of(std::string(kBase) +
      "robots:\n  - {robot: ur10e, waypoints_deg: [[0, -90, 0, 0, 0, 0], [0, 0, 200, 0, 0, 0]]}\n");
  EXPECT_NE(e.find("robots[0].waypoints[1][2]"), std::string::npos) << e;
  EXPECT_NE(e.find("elbow_joint"), std::string::npos) << e;
}

}  // namespace
}  // namespace cellguard::sim
