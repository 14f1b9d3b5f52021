#pragma once
// A simulation scenario: which workcell, the static (and track-moving) scene objects, robot
// programs, people scripts, duration, seed and the sensor artifact switches. Loaded from
// strict YAML (core/yaml_reader.hpp: unknown keys are errors with a did-you-mean hint, every
// error names the file and key path); config/default_scenario.yaml is embedded.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/workcell_config.hpp"
#include "sim/artifacts.hpp"
#include "sim/material.hpp"
#include "sim/person_script.hpp"
#include "sim/robot_program.hpp"

namespace cellguard::sim {

enum class ObjectShape : uint8_t {
  box,       // closed box, size_m
  bin,       // open-top box, size_m, wall_m thick walls and floor
  cylinder,  // closed, radius_m x height_m
  table,     // top of size_m (x, y, top thickness wall_m) at height size_m.z, four legs
  mesh,      // a mesh file, mesh_scale
};
std::string_view to_string(ObjectShape s);

// A box moving along a polyline at constant speed (the paper's box on a cart, §IV-B).
struct Track {
  std::vector<Vec3d> path_m;  // positions of the object's origin
  double speed_m_s = 0.3;
  double start_s = 0.0;       // before: at the first point; after the end: at the last
};

struct SceneObject {
  std::string id;
  ObjectShape shape = ObjectShape::box;
  Vec3d size_m = Vec3d(0.5, 0.5, 0.5);
  double radius_m = 0.25;
  double height_m = 0.5;
  double wall_m = 0.02;
  std::filesystem::path mesh;
  double mesh_scale = 1.0;
  // Pose of the object's origin: the centre of its bottom face (mesh: the mesh origin).
  Pose3d T_world_object = Pose3d::Identity();
  std::string material = "matte_grey";
  std::optional<Track> track;  // moving: T_world_object's translation follows the track
};

struct Environment {
  bool floor = true;            // a slab under the whole cell (and 1 m beyond)
  bool frame = true;            // the aluminium sensor frame: corner posts and top bars
  std::string floor_material = "concrete";
  std::string frame_material = "metal";
};

struct Scenario {
  std::string name;
  std::string source_name;       // file name used in messages
  WorkcellConfig workcell;
  double duration_s = 30.0;
  uint64_t seed = 1;
  Artifacts artifacts;
  std::vector<SensorClock> clocks;   // one per workcell sensor
  Environment environment;
  std::vector<Material> materials;   // added to (or replacing) the presets
  std::vector<SceneObject> objects;
  std::vector<RobotProgram> programs;  // one per workcell robot at most (by id)
  std::vector<PersonScript> people;
  // Key paths of programs[i].waypoints for error messages ("file: robots[0]").
  std::vector<std::string> program_origins;
};

Scenario load_scenario_file(const std::filesystem::path& file);
Scenario load_scenario_text(std::string_view yaml_text, std::string_view source_name,
                            const std::filesystem::path& base_dir);
// The embedded default scenario (config/default_scenario.yaml) on the default workcell.
Scenario default_scenario();
std::string_view default_scenario_yaml();
// The embedded paper testbed scenario (config/testbed_scenario.yaml, workcell "testbed").
Scenario testbed_scenario();
std::string_view testbed_scenario_yaml();
// What the CLI's SCENARIO argument names: "" or "default" -> default_scenario(), "testbed" ->
// testbed_scenario(), anything else a scenario file.
Scenario scenario_by_name(const std::string& name_or_file);

// A scenario with the given workcell and nothing else (no objects, robots idle, nobody):
// a starting point for programmatic experiments.
Scenario empty_scenario(const WorkcellConfig& workcell, uint64_t seed = 1);

}  // namespace cellguard::sim
