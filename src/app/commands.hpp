#pragma once
// Each subcommand lives in its own cmd_*.cpp and registers itself here (cli.cpp lists them).
// A command's callback returns the process exit code: 0 ok, 2 bad input, 1 internal error.
#include <CLI/CLI.hpp>

#include <functional>

namespace cellguard::app {

enum ExitCode { exit_ok = 0, exit_internal = 1, exit_bad_input = 2 };

// Set by a subcommand's callback; read by run_cli after parsing.
struct CommandResult {
  std::function<int()> action;
};

void register_validate(CLI::App& app, CommandResult& result);
void register_config(CLI::App& app, CommandResult& result);
void register_run(CLI::App& app, CommandResult& result);
void register_record(CLI::App& app, CommandResult& result);
void register_replay(CLI::App& app, CommandResult& result);
void register_bench(CLI::App& app, CommandResult& result);  // bench <stage>
void register_eval(CLI::App& app, CommandResult& result);   // eval sensors|fusion|detection|zones
void register_placement(CLI::App& app, CommandResult& result);  // placement [FILE] [--suggest N]
void register_robot(CLI::App& app, CommandResult& result);  // robot URDF [--q ...] [--qd ...] [--png F]

// Number validators that also refuse nan and inf (CLI::PositiveNumber and CLI::Range let
// nan through: every comparison with it is false).
CLI::Validator finite_positive();      // a number > 0
CLI::Validator finite_non_negative();  // a number >= 0 (0 often means "the default")

// Parses argv and runs the chosen command; never throws.
int run_cli(int argc, char** argv);

}  // namespace cellguard::app
