#include "placement/tool.hpp"

#include <yaml-cpp/yaml.h>

#include <fmt/format.h>

#include "core/config_error.hpp"

namespace cellguard::placement {

sim::Scenario load_placement_input(const std::filesystem::path& file, std::optional<double> voxel_size_m) {
  sim::Scenario sc;
  if (file.empty() || file == "default" || file == "testbed") {
    sc = sim::scenario_by_name(file.string());
  } else {
    bool is_scenario = false;
    try {
      const YAML::Node root = YAML::LoadFile(file.string());
      is_scenario = root.IsMap() && root["workcell"];
    } catch (const YAML::BadFile&) {
      throw ConfigError(fmt::format("{}: cannot read the file", file.string()));
    } catch (const YAML::Exception& e) {
      throw ConfigError(fmt::format("{}: not valid YAML: {}", file.string(), e.what()));
    }
    sc = is_scenario ? sim::load_scenario_file(file) : sim::empty_scenario(load_workcell_file(file));
    if (!is_scenario) sc.name = sc.workcell.name;
  }
  if (voxel_size_m) set_voxel_size(sc.workcell, *voxel_size_m);
  return sc;
}

PlacementReport report_for(const PlacementWorld& world, std::span<const SensorConfig> sensors,
                           const EvaluateOptions& options) {
  std::vector<SensorView> views;
  for (const SensorConfig& s : sensors.empty() ? std::span<const SensorConfig>(world.workcell().sensors) : sensors)
    views.push_back(sensor_view(s));
  return make_report(world.workcell().name, world.scene_at(), world.statics(), views, world.samples(),
                     world.sample_times_s(), options);
}

std::vector<Candidate> current_layout(const WorkcellConfig& workcell) {
  std::vector<int> model_of;
  sensor_models(workcell.sensors, model_of);
  std::vector<Candidate> out;
  for (size_t i = 0; i < workcell.sensors.size(); ++i) {
    Candidate c;
    c.sensor = workcell.sensors[i];
    c.model = model_of[i];
    c.eye_m = c.sensor.T_world_sensor.translation();
    // A target on the optical axis: where it meets the floor, or 2 m ahead.
    const Vec3d axis = c.sensor.T_world_sensor.linear().col(2);
    const double t = axis.z() < -1e-6 ? (c.eye_m.z() - workcell.bounds_min_m.z()) / -axis.z() : 2.0;
    c.target_m = c.eye_m + t * axis;
    out.push_back(c);
  }
  return out;
}

SuggestResult suggest_for(const PlacementWorld& world, const SuggestOptions& options) {
  const WorkcellConfig& wc = world.workcell();
  if (wc.sensors.empty()) throw ConfigError(fmt::format("{}: --suggest needs at least one sensor model in the workcell",
                                                        wc.source_name));
  if (options.sensors < 1) throw ConfigError(fmt::format("--suggest: expected N >= 1, got {}", options.sensors));
  std::vector<int> model_of;
  const std::vector<SensorConfig> models = sensor_models(wc.sensors, model_of);
  std::vector<int> slots;
  for (int i = 0; i < options.sensors; ++i) slots.push_back(model_of[size_t(i) % model_of.size()]);
  const Vec3d centre = workspace_centre(world.samples(), world.grid());
  std::vector<Candidate> candidates = candidate_mounts(wc, models, centre, options);
  const std::vector<Candidate> current = current_layout(wc);
  return suggest_layout(world.scene_at(), world.statics(), world.samples(), std::move(candidates), slots, current,
                        options);
}

std::vector<SensorConfig> sensors_of(std::span<const Candidate> layout) {
  std::vector<SensorConfig> out;
  for (const Candidate& c : layout) out.push_back(c.sensor);
  return out;
}

}  // namespace cellguard::placement
