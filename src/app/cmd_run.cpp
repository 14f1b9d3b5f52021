#include <iostream>

#include "app/commands.hpp"
#include "app/workcell_summary.hpp"

namespace cellguard::app {

// Until the runtime lands, `run` loads and validates the default workcell and prints it.
void register_run(CLI::App& app, CommandResult& result) {
  auto* cmd = app.add_subcommand("run", "Run the safety cycle on a scenario (default: the embedded one)");
  auto scenario = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>("cellguard-out");
  cmd->add_option("SCENARIO", *scenario, "scenario YAML (default: embedded default scenario)");
  cmd->add_option("--out", *out, "output folder");
  cmd->callback([&result, scenario, out] {
    result.action = [scenario, out] {
      const WorkcellConfig cfg = default_workcell();
      std::cout << workcell_summary(cfg);
      return int(exit_ok);
    };
  });
}

}  // namespace cellguard::app
