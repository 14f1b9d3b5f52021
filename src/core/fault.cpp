#include "core/fault.hpp"

namespace cellguard {

std::string_view to_string(FaultKind kind) {
  switch (kind) {
    case FaultKind::missing_frame: return "missing_frame";
    case FaultKind::stale_frame: return "stale_frame";
    case FaultKind::frozen_frame: return "frozen_frame";
    case FaultKind::invalid_frame: return "invalid_frame";
    case FaultKind::robot_state: return "robot_state";
    case FaultKind::stage_exception: return "stage_exception";
    case FaultKind::overrun: return "overrun";
    case FaultKind::fixture_missing: return "fixture_missing";
  }
  return "unknown";
}

}  // namespace cellguard
