#pragma once
#include <string>

#include "core/workcell_config.hpp"

namespace cellguard::app {

// Human summary of a validated workcell: volume, grid, memory, sensors, robots, Δt.
std::string workcell_summary(const WorkcellConfig& cfg);
// The summary's floor band line (sensors/floor_band.hpp), with a WARNING line when
// people.floor_clearance_m lies below the band.
std::string floor_band_line(const WorkcellConfig& cfg);

}  // namespace cellguard::app
