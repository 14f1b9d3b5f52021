#include <spdlog/spdlog.h>

#include <iostream>

#include "app/commands.hpp"
#include "core/config_error.hpp"

#ifndef CELLGUARD_VERSION
#define CELLGUARD_VERSION "0.1.0"
#endif

namespace cellguard::app {

int run_cli(int argc, char** argv) {
  CLI::App app{"cellguard: sensor fusion for human safety in industrial robot workcells"};
  app.set_version_flag("--version", std::string("cellguard ") + CELLGUARD_VERSION);
  app.require_subcommand(1);
  CommandResult result;
  register_run(app, result);
  register_record(app, result);
  register_replay(app, result);
  register_validate(app, result);
  register_config(app, result);
  register_bench(app, result);
  register_eval(app, result);
  register_placement(app, result);
  register_robot(app, result);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? exit_ok : exit_bad_input;
  }
  if (!result.action) return exit_ok;
  try {
    return result.action();
  } catch (const ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return exit_internal;
  }
}

}  // namespace cellguard::app
