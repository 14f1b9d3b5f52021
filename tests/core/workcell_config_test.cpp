// The workcell loader: the default config is valid, and every kind of bad input gets an
// exact message naming the file, the key path, what was expected and what was found.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>

#include "core/config_error.hpp"
#include "config_test_util.hpp"
#include "core/workcell_config.hpp"
#include "core/yaml_reader.hpp"

using namespace cellguard;

namespace {

using config_test::replace;
const char* const kMinimal = config_test::kMinimalWorkcell;

// The minimal config with a `fixtures:` list of these entries (one per line).
std::string with_fixtures(std::initializer_list<const char*> entries) {
  std::string s = std::string(kMinimal) + "fixtures:\n";
  for (const char* e : entries) s += std::string("  - ") + e + "\n";
  return s;
}

std::string error_of(const std::string& yaml) { return config_test::workcell_error(yaml); }

}  // namespace

TEST(WorkcellConfig, DefaultWorkcellLoads) {
  const WorkcellConfig c = testbed_workcell();
  EXPECT_EQ(c.sensors.size(), 4u);
  EXPECT_EQ(c.robots.size(), 1u);
  EXPECT_EQ(c.grid().dims(), Vec3i(80, 80, 40));
  EXPECT_NEAR(c.timing.danger_horizon_s(), 0.4, 1e-12);
  EXPECT_TRUE(std::filesystem::exists(c.robots[0].urdf));
  EXPECT_EQ(c.people.max_speed_m_s, 1.6);
  EXPECT_EQ(c.people.min_blob_voxels, 10);
  // every sensor looks down towards the centre of the cell
  for (const auto& s : c.sensors) EXPECT_LT(s.T_world_sensor.linear().col(2).z(), -0.3);
}

TEST(WorkcellConfig, MinimalConfigGetsDocumentedDefaults) {
  const WorkcellConfig c = load_workcell_text(kMinimal, "workcell.yaml", ".");
  EXPECT_EQ(c.voxel_size_m, 0.05);
  EXPECT_EQ(c.people.max_speed_m_s, 1.6);
  EXPECT_EQ(c.sensors[0].max_range_m, 5.0);
  EXPECT_TRUE(c.robots.empty());
  EXPECT_NE(c.content_hash, 0u);
}

struct BadCase {
  const char* name;
  std::string yaml;
  std::string message;
};

class BadConfig : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadConfig, ExactMessage) { EXPECT_EQ(error_of(GetParam().yaml), GetParam().message); }

INSTANTIATE_TEST_SUITE_P(
    Workcell, BadConfig,
    ::testing::Values(
        BadCase{"zero_voxel", replace(kMinimal, "voxel_size_m: 0.05", "voxel_size_m: 0"),
                "workcell.yaml: voxel_size_m: expected a number > 0, got 0"},
        BadCase{"negative_voxel", replace(kMinimal, "voxel_size_m: 0.05", "voxel_size_m: -0.05"),
                "workcell.yaml: voxel_size_m: expected a number > 0, got -0.05"},
        BadCase{"voxel_larger_than_cell", replace(kMinimal, "voxel_size_m: 0.05", "voxel_size_m: 3"),
                "workcell.yaml: voxel_size_m: expected a voxel size no larger than the smallest bounds extent (2 m), got 3"},
        BadCase{"bounds_min_ge_max", replace(kMinimal, "max: [1, 1, 2]", "max: [1, -1, 2]"),
                "workcell.yaml: bounds_m.max: expected max > min on every axis, got y -1 <= min -1"},
        BadCase{"unknown_key_with_hint", replace(kMinimal, "voxel_size_m: 0.05", "voxel_size_m: 0.05\nvoxel_sise_m: 0.02"),
                "workcell.yaml: voxel_sise_m: unknown key (did you mean 'voxel_size_m'?)"},
        BadCase{"unknown_nested_key", replace(kMinimal, "fx: 220,", "fx: 220, fz: 3,"),
                "workcell.yaml: sensors[0].intrinsics.fz: unknown key (did you mean 'fx'?)"},
        BadCase{"unknown_key_no_hint", std::string(kMinimal) + "colour: blue\n", "workcell.yaml: colour: unknown key"},
        BadCase{"wrong_type_number", replace(kMinimal, "fx: 220", "fx: wide"),
                "workcell.yaml: sensors[0].intrinsics.fx: expected a number > 0, got wide"},
        BadCase{"negative_focal", replace(kMinimal, "fx: 220", "fx: -3"),
                "workcell.yaml: sensors[0].intrinsics.fx: expected a number > 0, got -3"},
        BadCase{"wrong_type_map", replace(kMinimal, "resolution: {width_px: 176, height_px: 144}", "resolution: 176"),
                "workcell.yaml: sensors[0].resolution: expected a map, got 176"},
        BadCase{"missing_required", replace(kMinimal, "    modality: range\n", ""),
                "workcell.yaml: sensors[0].modality: missing required key"},
        BadCase{"missing_version", replace(kMinimal, "version: 1\n", ""), "workcell.yaml: version: missing required key"},
        BadCase{"wrong_version", replace(kMinimal, "version: 1", "version: 2"),
                "workcell.yaml: version: expected 1 (the only supported version), got 2"},
        BadCase{"bad_modality", replace(kMinimal, "modality: range", "modality: lidar"),
                "workcell.yaml: sensors[0].modality: expected one of 'range' or 'stereo', got lidar"},
        BadCase{"non_rigid_pose",
                replace(kMinimal, "{translation_m: [0, 0, 2], rpy_rad: [3.14159, 0, 0]}",
                        "{matrix: [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 2], [0, 0, 0, 1]]}"),
                "workcell.yaml: sensors[0].T_world_sensor.matrix: expected a rigid transform (orthonormal rotation, "
                "det +1, last row 0 0 0 1), got a matrix that is not"},
        BadCase{"reflection_pose",
                replace(kMinimal, "{translation_m: [0, 0, 2], rpy_rad: [3.14159, 0, 0]}",
                        "{matrix: [[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 2], [0, 0, 0, 1]]}"),
                "workcell.yaml: sensors[0].T_world_sensor.matrix: expected a rigid transform (orthonormal rotation, "
                "det +1, last row 0 0 0 1), got a matrix that is not"},
        BadCase{"bad_quaternion", replace(kMinimal, "rpy_rad: [3.14159, 0, 0]", "quaternion_wxyz: [1, 1, 0, 0]"),
                "workcell.yaml: sensors[0].T_world_sensor.quaternion_wxyz: expected a unit quaternion, got norm 1.41421"},
        BadCase{"short_vector", replace(kMinimal, "translation_m: [0, 0, 2]", "translation_m: [0, 2]"),
                "workcell.yaml: sensors[0].T_world_sensor.translation_m: expected a list of 3 numbers, got a list of 2 items"},
        BadCase{"duplicate_sensor_id",
                std::string(kMinimal) +
                    "  - id: cam\n    modality: stereo\n    resolution: {width_px: 10, height_px: 10}\n"
                    "    intrinsics: {fx: 1, fy: 1, cx: 5, cy: 5}\n    T_world_sensor: {translation_m: [0, 0, 1]}\n",
                "workcell.yaml: sensors[1]: duplicate sensor id 'cam'"},
        BadCase{"nonexistent_urdf",
                std::string(kMinimal) + "robots:\n  - id: arm\n    urdf: /nonexistent/robot.urdf\n    max_accel_rad_s2: 5\n",
                "workcell.yaml: robots[0].urdf: file not found: /nonexistent/robot.urdf"},
        BadCase{"speed_not_positive", std::string(kMinimal) + "people: {max_speed_m_s: 0}\n",
                "workcell.yaml: people.max_speed_m_s: expected 1 to 5 m/s (a human approach speed; ISO 13855 uses "
                "1.6 m/s walking and 2.0 m/s reaching, other values are a units slip), got 0"},
        BadCase{"blob_not_integer", std::string(kMinimal) + "people: {min_blob_voxels: 2.5}\n",
                "workcell.yaml: people.min_blob_voxels: expected an integer >= 1, got 2.5"},
        BadCase{"bad_connectivity", std::string(kMinimal) + "people: {connectivity: 8}\n",
                "workcell.yaml: people.connectivity: expected one of '6', '18' or '26', got 8"},
        BadCase{"range_max_le_min", replace(kMinimal, "    T_world_sensor", "    range_m: {min: 2, max: 1}\n    T_world_sensor"),
                "workcell.yaml: sensors[0].range_m.max: expected a number > range_m.min (2), got 1"},
        BadCase{"stereo_params_on_range", replace(kMinimal, "    T_world_sensor", "    stereo: {baseline_m: 0.2}\n    T_world_sensor"),
                "workcell.yaml: sensors[0].stereo: stereo parameters given for a range sensor"},
        BadCase{"no_sensors", replace(kMinimal, kMinimal + std::string(kMinimal).find("sensors:"), "sensors: []\n"),
                "workcell.yaml: sensors: expected at least one sensor, got a list of 0 items"},
        BadCase{"bad_access_face", std::string(kMinimal) + "access_faces: [x_min, floor]\n",
                "workcell.yaml: access_faces[1]: expected one of 'x_min', 'x_max', 'y_min', 'y_max' or 'z_max', got floor"},
        BadCase{"yaml_syntax", "version: 1\nbounds_m: {min: [0, 0\n",
                "workcell.yaml:3:1: YAML syntax error: end of sequence flow not found"},
        // Plausibility bounds (session 7's fuzzing: each of these crashed or threw an internal error)
        BadCase{"huge_image", replace(kMinimal, "width_px: 176", "width_px: 123456789"),
                "workcell.yaml: sensors[0].resolution.width_px: expected an integer in [1, 16384], got 123456789"},
        BadCase{"focal_length_out_of_range", replace(kMinimal, "fx: 220", "fx: 1e308"),
                "workcell.yaml: sensors[0].intrinsics.fx: expected a focal length in [0.768, 1.008e+04] px (a field "
                "of view of 1 to 179 degrees across 176 px), got 1e308"},
        BadCase{"principal_point_far_off", replace(kMinimal, "cx: 87.5", "cx: 1000"),
                "workcell.yaml: sensors[0].intrinsics.cx: expected a number in [-176, 352], got 1000"},
        BadCase{"phase_beyond_period", replace(kMinimal, "    T_world_sensor", "    phase_s: 5\n    T_world_sensor"),
                "workcell.yaml: sensors[0].phase_s: expected a number in [0, 0.03333333333333333], got 5"},
        BadCase{"exposure_beyond_period",
                replace(kMinimal, "    T_world_sensor", "    frame_rate_hz: 10\n    range: {exposure_s: 0.2}\n    T_world_sensor"),
                "workcell.yaml: sensors[0].range.exposure_s: expected a number in [1e-06, 0.1], got 0.2"},
        BadCase{"range_beyond_100m", replace(kMinimal, "    T_world_sensor", "    range_m: {min: 0.1, max: 1e9}\n    T_world_sensor"),
                "workcell.yaml: sensors[0].range_m.max: expected a number in [0.001, 100], got 1e9"},
        BadCase{"position_far_away", replace(kMinimal, "translation_m: [0, 0, 2]", "translation_m: [0, 0, 2e6]"),
                "workcell.yaml: sensors[0].T_world_sensor.translation_m: expected three coordinates within +-1000 m, "
                "got [0, 0, 2000000]"},
        BadCase{"bad_bool", std::string(kMinimal) + "fusion: {mixed_pixel_filter: yes please}\n",
                "workcell.yaml: fusion.mixed_pixel_filter: expected true or false, got yes please"},
        // Declared fixtures (session 8)
        BadCase{"fixture_unknown_key",
                with_fixtures({"{id: stand, size_m: [0.3, 0.3, 0.5], at_m: [0, 0, 0], sise_m: 1}"}),
                "workcell.yaml: fixtures[0].sise_m: unknown key (did you mean 'size_m'?)"},
        BadCase{"fixture_zero_size",
                with_fixtures({"{id: stand, size_m: [0.3, 0, 0.5], at_m: [0, 0, 0]}"}),
                "workcell.yaml: fixtures[0].size_m: expected three sizes > 0 and <= 1000 m, got [0.3, 0, 0.5]"},
        BadCase{"fixture_huge_size",
                with_fixtures({"{id: stand, size_m: [1e308, 0.3, 0.5], at_m: [0, 0, 0]}"}),
                "workcell.yaml: fixtures[0].size_m: expected three sizes > 0 and <= 1000 m, got [1e+308, 0.3, 0.5]"},
        BadCase{"fixture_missing_position",
                with_fixtures({"{id: stand, size_m: [0.3, 0.3, 0.5]}"}),
                "workcell.yaml: fixtures[0].at_m: missing required key"},
        BadCase{"fixture_not_a_box",
                with_fixtures({"{id: s, shape: cone, size_m: [0.3, 0.3, 0.5], at_m: [0, 0, 0]}"}),
                "workcell.yaml: fixtures[0].shape: expected one of 'box', got cone"},
        BadCase{"fixture_outside_the_volume",
                with_fixtures({"{id: stand, size_m: [0.3, 0.3, 0.5], at_m: [5, 0, 0]}"}),
                "workcell.yaml: fixtures[0].at_m: expected a fixture that overlaps the monitored volume (bounds_m), "
                "got one wholly outside it"},
        BadCase{"fixture_duplicate_id",
                with_fixtures({"{id: s, size_m: [0.3, 0.3, 0.5], at_m: [0, 0, 0]}",
                               "{id: s, size_m: [0.3, 0.3, 0.5], at_m: [0.5, 0, 0]}"}),
                "workcell.yaml: fixtures[1]: duplicate fixture id 's'"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return std::string(info.param.name); });

TEST(WorkcellConfig, FixturesAreRead) {
  const WorkcellConfig c = load_workcell_text(
      with_fixtures({"{id: pedestal, shape: box, size_m: [0.4, 0.5, 0.6], at_m: [0.1, 0.2, 0], yaw_deg: 90}"}),
      "w.yaml", ".");
  ASSERT_EQ(c.fixtures.size(), 1u);
  EXPECT_EQ(c.fixtures[0].id, "pedestal");
  EXPECT_EQ(c.fixtures[0].size_m, Vec3d(0.4, 0.5, 0.6));
  EXPECT_EQ(c.fixtures[0].at_m, Vec3d(0.1, 0.2, 0.0));
  EXPECT_NEAR(c.fixtures[0].yaw_rad, 1.5707963, 1e-6);
  EXPECT_TRUE(load_workcell_text(kMinimal, "w.yaml", ".").fixtures.empty());
}

TEST(WorkcellConfig, PathsResolveRelativeToTheConfigFile) {
  const auto dir = std::filesystem::temp_directory_path() / ("cellguard_cfg_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "robots");
  { std::ofstream(dir / "robots" / "r.urdf") << "<robot name='r'/>"; }
  const std::string yaml =
      std::string(kMinimal) + "robots:\n  - id: arm\n    urdf: robots/r.urdf\n    max_accel_rad_s2: [1, 2]\n";
  { std::ofstream(dir / "cell.yaml") << yaml; }
  const WorkcellConfig c = load_workcell_file(dir / "cell.yaml");
  EXPECT_EQ(c.robots[0].urdf, (dir / "robots" / "r.urdf").lexically_normal());
  EXPECT_EQ(c.source_name, "cell.yaml");
  EXPECT_EQ(c.robots[0].max_accel_rad_s2.size(), 2u);
  std::filesystem::remove_all(dir);
}

TEST(WorkcellConfig, LookAtPoseAimsTheOpticalAxis) {
  const std::string yaml = replace(kMinimal, "{translation_m: [0, 0, 2], rpy_rad: [3.14159, 0, 0]}",
                                   "{position_m: [1, 1, 2], look_at_m: [0, 0, 0]}");
  const WorkcellConfig c = load_workcell_text(yaml, "w.yaml", ".");
  const Pose3d& T = c.sensors[0].T_world_sensor;
  const Vec3d axis = T.linear().col(2);
  EXPECT_NEAR((axis - Vec3d(-1, -1, -2).normalized()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);
  EXPECT_LT(T.linear().col(1).z(), 0.0);  // image down points down in the world
}

TEST(WorkcellConfig, VoxelOverrideChangesHash) {
  WorkcellConfig c = load_workcell_text(kMinimal, "w.yaml", ".");
  const uint64_t h = c.content_hash;
  set_voxel_size(c, 0.02);
  EXPECT_EQ(c.voxel_size_m, 0.02);
  EXPECT_NE(c.content_hash, h);
  EXPECT_THROW(set_voxel_size(c, -1), ConfigError);
}

TEST(YamlReader, EditDistance) {
  EXPECT_EQ(edit_distance("voxel_sise_m", "voxel_size_m"), 1u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
}
