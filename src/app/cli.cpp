#include <spdlog/spdlog.h>

#include <cmath>
#include <iostream>
#include <new>
#include <string>

#include "app/commands.hpp"
#include "core/config_error.hpp"

#ifndef CELLGUARD_VERSION
#define CELLGUARD_VERSION "0.1.0"
#endif

namespace cellguard::app {

namespace {

CLI::Validator finite_number(bool allow_zero) {
  const char* what = allow_zero ? "a number >= 0" : "a number > 0";
  return CLI::Validator(
      [allow_zero, what](std::string& text) -> std::string {
        double v = 0;
        size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        const bool ok = used == text.size() && std::isfinite(v) && (allow_zero ? v >= 0 : v > 0);
        return ok ? std::string() : std::string("expected ") + what + ", got " + text;
      },
      allow_zero ? "NONNEGATIVE" : "POSITIVE");
}

}  // namespace

CLI::Validator finite_positive() { return finite_number(false); }
CLI::Validator finite_non_negative() { return finite_number(true); }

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
  } catch (const std::bad_alloc&) {
    // The grids scale with the volume over voxel_size_m cubed (and the sensor count):
    // `cellguard validate` prints the memory of one grid.
    std::cerr << "error: out of memory: the workcell's grid may be too fine for this machine (a larger voxel_size_m "
                 "or --voxel-size needs less; `cellguard validate` shows the grid size)\n";
    return exit_internal;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return exit_internal;
  }
}

}  // namespace cellguard::app
