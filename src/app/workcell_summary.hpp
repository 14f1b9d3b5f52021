#pragma once
#include <string>

#include "core/workcell_config.hpp"

namespace cellguard::app {

// Human summary of a validated workcell: volume, grid, memory, sensors, robots, Δt.
std::string workcell_summary(const WorkcellConfig& cfg);

}  // namespace cellguard::app
