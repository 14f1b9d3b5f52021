#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "app/commands.hpp"
#include "app/workcell_summary.hpp"
#include "core/yaml_reader.hpp"
#include "robot/robot_model.hpp"

namespace cellguard::app {

namespace {

// A scenario given by mistake fails on its first missing workcell key ("bounds_m: missing
// required key"), which hides the real mistake; a top-level `workcell:` key gives it away.
WorkcellConfig load_workcell_to_validate(const std::string& file) {
  try {
    return load_workcell_file(file);
  } catch (const ConfigError& e) {
    if (!parse_yaml_file(file).node()["workcell"]) throw;
    throw ConfigError(fmt::format("{}: this looks like a scenario file (it has 'workcell:' at top level); validate "
                                  "takes a workcell file, `cellguard run {}` runs a scenario (read as a workcell: {})",
                                  std::filesystem::path(file).filename().string(), file, e.what()));
  }
}

// The robots as `run` loads them (URDF, meshes, limits, tools, accelerations): a workcell
// that validates must also load. Errors say which robot entry of which file.
void load_robots_to_validate(const std::string& file, const WorkcellConfig& cfg) {
  for (size_t i = 0; i < cfg.robots.size(); ++i) {
    try {
      (void)RobotModel::load(cfg.robots[i], cfg.grid());
    } catch (const ConfigError& e) {
      throw ConfigError(fmt::format("{}: robots[{}] ('{}'): {}", file, i, cfg.robots[i].id, e.what()));
    }
  }
}

}  // namespace

void register_validate(CLI::App& app, CommandResult& result) {
  auto* cmd = app.add_subcommand("validate", "Load and validate a workcell config, print its summary");
  auto config = std::make_shared<std::string>();
  cmd->add_option("CONFIG", *config, "workcell YAML file")->required();
  cmd->callback([&result, config] {
    result.action = [config] {
      const WorkcellConfig cfg = load_workcell_to_validate(*config);
      load_robots_to_validate(*config, cfg);
      std::cout << workcell_summary(cfg) << "ok\n";
      return int(exit_ok);
    };
  });
}

void register_config(CLI::App& app, CommandResult& result) {
  auto* cmd = app.add_subcommand("config", "Configuration helpers");
  cmd->require_subcommand(1);
  auto* dump = cmd->add_subcommand("dump", "Print the embedded default workcell YAML");
  dump->callback([&result] {
    result.action = [] {
      std::cout << default_workcell_yaml();
      return int(exit_ok);
    };
  });
}

}  // namespace cellguard::app
