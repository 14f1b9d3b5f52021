#include <iostream>

#include "app/commands.hpp"
#include "app/workcell_summary.hpp"

namespace cellguard::app {

void register_validate(CLI::App& app, CommandResult& result) {
  auto* cmd = app.add_subcommand("validate", "Load and validate a workcell config, print its summary");
  auto config = std::make_shared<std::string>();
  cmd->add_option("CONFIG", *config, "workcell YAML file")->required();
  cmd->callback([&result, config] {
    result.action = [config] {
      const WorkcellConfig cfg = load_workcell_file(*config);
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
