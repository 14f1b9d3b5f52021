#pragma once
// Faults are values: a stage reports what went wrong, the decision stage turns it into
// HALT for the robots it concerns, and the sinks log it with its reason.
#include <string>
#include <string_view>

namespace cellguard {

enum class FaultKind {
  missing_frame,     // a sensor delivered no frame within its window
  stale_frame,       // the latest frame is older than the synchronisation window
  frozen_frame,      // the same frame repeated (identical timestamp or content)
  invalid_frame,     // wrong size, NaN, negative depth, ...
  robot_state,       // missing, stale or invalid joint state
  stage_exception,   // a stage threw
  overrun,           // the cycle missed its deadline
  fixture_missing,   // space inside a declared fixture is seen free: it is not where declared
};

std::string_view to_string(FaultKind kind);

struct Fault {
  FaultKind kind = FaultKind::stage_exception;
  std::string source;  // sensor id, robot id or stage name
  std::string reason;  // human-readable
};

}  // namespace cellguard
